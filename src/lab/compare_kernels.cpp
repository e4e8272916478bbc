#include "lab/compare_kernels.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include "core/error.h"
#include "lab/kernel_run.h"
#include "lab/raster.h"
#include "scene/ray_file.h"

namespace rs::lab {

bool hits_agree(const Hit& a, const Hit& b) {
  const bool ha = a.prim != invalid_prim, hb = b.prim != invalid_prim;
  if (ha != hb) return false;
  if (!ha) return true;
  return std::fabs(a.t - b.t) <= 1e-6f * std::max(1.0f, std::fabs(a.t));
}

std::vector<CompareRow> compare_kernels(const Bvh8& bvh, const std::vector<RayFileSpec>& files,
                                        const std::vector<Kernel>& kernels, int repeat) {
  if (kernels.empty()) throw InputError("compare-kernels: no kernels");
  std::vector<CompareRow> rows;
  for (const RayFileSpec& f : files) {
    const std::vector<Ray> rays = read_rays(f.rays);
    const RayArrays soa(rays);
    const size_t n = rays.size();
    std::vector<Hit> rec_hits;
    std::vector<uint8_t> rec_occ;
    if (!f.results.empty()) {
      if (f.occluded) rec_occ = read_occlusion(f.results);
      else rec_hits = read_hits(f.results);
      if ((f.occluded ? rec_occ.size() : rec_hits.size()) != n)
        throw InputError(f.results + ": holds a different number of results than " + f.rays);
    }
    std::vector<Hit> ref_hits;
    std::vector<uint8_t> ref_occ;
    double ref_mrays = 0;
    for (size_t ki = 0; ki < kernels.size(); ++ki) {
      const Kernel k = kernels[ki];
      TraceResults res(n);
      CompareRow row;
      row.file = f.name;
      row.occluded = f.occluded;
      row.kernel = kernel_name(k);
      row.rays = n;
      row.seconds = time_trace(k, bvh, soa, f.occluded, res, repeat);
      row.mrays = row.seconds > 0 ? double(n) / row.seconds * 1e-6 : 0.0;
      if (ki == 0) ref_mrays = row.mrays;
      row.ratio = ref_mrays > 0 ? row.mrays / ref_mrays : 0.0;
      // the counting run also gives the results that are compared
      std::vector<RayCost> cost(n);
      TraversalStats totals;
      TraceResults counted(n);
      trace_all(k, bvh, soa, f.occluded, counted, cost.data(), &totals);
      const double dn = n ? double(n) : 1.0;
      row.nodes = double(totals.node_visits) / dn;
      row.boxes = double(totals.box_tests) / dn;
      row.leaves = double(totals.leaf_visits) / dn;
      row.tris = double(totals.tri_tests) / dn;
      row.pushes = double(totals.stack_pushes) / dn;
      row.pops = double(totals.stack_pops) / dn;
      const std::vector<Hit> hits = f.occluded ? std::vector<Hit>{} : res.hit_records();
      const std::vector<Hit> chits = f.occluded ? std::vector<Hit>{} : counted.hit_records();
      if (ki == 0) {
        ref_hits = hits;
        ref_occ = res.occluded;
      }
      int64_t rec = f.results.empty() ? -1 : 0;
      for (size_t i = 0; i < n; ++i) {
        // the counting run must find what the production run found
        const bool same = f.occluded ? (res.occluded[i] == ref_occ[i] && counted.occluded[i] == res.occluded[i])
                                     : (hits_agree(ref_hits[i], hits[i]) && hits_agree(hits[i], chits[i]));
        row.disagreements += same ? 0 : 1;
        if (rec >= 0) rec += (f.occluded ? rec_occ[i] == res.occluded[i] : hits_agree(rec_hits[i], hits[i])) ? 0 : 1;
      }
      row.recorded_disagreements = rec;
      rows.push_back(row);
    }
  }
  return rows;
}

void print_table(const std::vector<CompareRow>& rows, std::FILE* out) {
  std::fprintf(out, "%-10s %-8s %-9s %9s %9s %7s %8s %8s %8s %8s %9s\n", "file", "query", "kernel", "rays", "Mrays/s",
               "ratio", "nodes/r", "boxes/r", "leaves/r", "tris/r", "disagree");
  uint64_t total = 0;
  for (const CompareRow& r : rows) {
    std::string dis = std::to_string(r.disagreements);
    if (r.recorded_disagreements >= 0) {
      dis += '/';
      dis += std::to_string(r.recorded_disagreements);
    }
    std::fprintf(out, "%-10s %-8s %-9s %9llu %9.2f %7.3f %8.2f %8.2f %8.2f %8.2f %9s\n", r.file.c_str(),
                 r.occluded ? "any" : "closest", r.kernel.c_str(), (unsigned long long)r.rays, r.mrays, r.ratio, r.nodes,
                 r.boxes, r.leaves, r.tris, dis.c_str());
    total += r.disagreements + uint64_t(std::max<int64_t>(0, r.recorded_disagreements));
  }
  std::fprintf(out,
               "disagreements: %llu (per row: vs the first kernel / vs the capture's recorded results; ratio: Mrays/s "
               "over the first kernel's)\n",
               (unsigned long long)total);
}

nlohmann::json rows_json(const std::vector<CompareRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const CompareRow& r : rows)
    a.push_back({{"file", r.file}, {"query", r.occluded ? "any" : "closest"}, {"kernel", r.kernel}, {"rays", r.rays},
                 {"seconds", r.seconds}, {"mrays_per_second", r.mrays}, {"ratio_to_first", r.ratio},
                 {"nodes_per_ray", r.nodes}, {"boxes_per_ray", r.boxes}, {"leaves_per_ray", r.leaves},
                 {"tris_per_ray", r.tris}, {"pushes_per_ray", r.pushes}, {"pops_per_ray", r.pops},
                 {"disagreements", r.disagreements},
                 {"recorded_disagreements", r.recorded_disagreements >= 0 ? nlohmann::json(r.recorded_disagreements)
                                                                         : nlohmann::json(nullptr)}});
  return a;
}

std::string rows_csv(const std::vector<CompareRow>& rows) {
  std::ostringstream s;
  s << "file,query,kernel,rays,seconds,mrays_per_second,ratio_to_first,nodes_per_ray,boxes_per_ray,leaves_per_ray,"
       "tris_per_ray,pushes_per_ray,pops_per_ray,disagreements,recorded_disagreements\n";
  for (const CompareRow& r : rows)
    s << r.file << "," << (r.occluded ? "any" : "closest") << "," << r.kernel << "," << r.rays << "," << r.seconds << ","
      << r.mrays << "," << r.ratio << "," << r.nodes << "," << r.boxes << "," << r.leaves << "," << r.tris << ","
      << r.pushes << "," << r.pops << "," << r.disagreements << ","
      << (r.recorded_disagreements >= 0 ? std::to_string(r.recorded_disagreements) : "") << "\n";
  return s.str();
}

void plot_rows(const std::string& png_path, const std::vector<CompareRow>& rows) {
  std::vector<std::string> files, kernels;
  for (const CompareRow& r : rows) {
    if (std::find(files.begin(), files.end(), r.file) == files.end()) files.push_back(r.file);
    if (std::find(kernels.begin(), kernels.end(), r.kernel) == kernels.end()) kernels.push_back(r.kernel);
  }
  double mx = 0;
  for (const CompareRow& r : rows) mx = std::max(mx, r.mrays);
  const float top = std::max(1.0f, float(std::ceil(mx / 5.0) * 5.0));
  const int bar_w = 14, group_gap = 18, left = 60, plot_h = 240, top_m = 30, bottom = 60;
  const int group_w = int(kernels.size()) * bar_w;
  const int w = left + int(files.size()) * (group_w + group_gap) + 130, h = top_m + plot_h + bottom;
  Canvas c(w, h, {255, 255, 255});
  const Rgb ink = {0, 0, 0}, grid = {220, 220, 220};
  c.text(left, 8, "Mrays/s per kernel and ray file (higher is better)", ink, 1);
  for (int k = 0; k <= 5; ++k) {
    const int y = top_m + plot_h - k * plot_h / 5;
    c.fill_rect(left, y, w - 130, y + 1, grid);
    char b[32];
    std::snprintf(b, sizeof b, "%.0f", double(top) * k / 5.0);
    c.text(left - 8 - text_width(b), y - 3, b, ink);
  }
  for (size_t fi = 0; fi < files.size(); ++fi) {
    const int gx = left + group_gap / 2 + int(fi) * (group_w + group_gap);
    for (const CompareRow& r : rows) {
      if (r.file != files[fi]) continue;
      const int ki = int(std::find(kernels.begin(), kernels.end(), r.kernel) - kernels.begin());
      const int bh = int(std::lround(r.mrays / double(top) * plot_h));
      c.fill_rect(gx + ki * bar_w, top_m + plot_h - bh, gx + (ki + 1) * bar_w - 2, top_m + plot_h, series_colour(ki));
    }
    c.text(gx, top_m + plot_h + 6 + int(fi % 2) * 12, files[fi], ink);
  }
  c.fill_rect(left, top_m + plot_h, w - 130, top_m + plot_h + 1, ink);
  for (size_t ki = 0; ki < kernels.size(); ++ki) {
    const int y = top_m + 10 + int(ki) * 16;
    c.fill_rect(w - 120, y, w - 108, y + 10, series_colour(int(ki)));
    c.text(w - 102, y + 1, kernels[ki], ink);
  }
  write_png(png_path, c);
}

}  // namespace rs::lab
