// `raystream merge OUT.exr PART.exr...`: puts crops (--region) in place and combines sample
// slices (--sample-range) weighted by their spp, after checking the parts belong together.
#include <algorithm>
#include <cstdio>
#include <vector>
#include "cli/commands.h"
#include "cli/part_header.h"
#include "core/error.h"
#include "image/exr_io.h"

namespace rs::cli {

CLI::App* add_merge(CLI::App& app, MergeArgs& a) {
  CLI::App* c = app.add_subcommand("merge", "Combine render parts (crops and/or sample slices) into one EXR");
  c->footer(
      "Parts are EXRs written by `raystream render` with --region and/or --sample-range. Crops are placed in\n"
      "the full frame; where several parts cover a pixel, their values are averaged weighted by their spp.\n"
      "Parts must come from the same frame (same rs.scene_hash: scene bytes, camera, resolution, seed, depth,\n"
      "mode) and no two parts may hold the same sample of the same pixel.\n"
      "Examples:\n"
      "  raystream merge full.exr part0.exr part1.exr part2.exr part3.exr\n"
      "  raystream merge all.exr slice_*.exr");
  c->add_option("output", a.out, "Merged EXR to write")->required();
  c->add_option("parts", a.parts, "Render parts (EXR)")->required();
  c->add_flag("--half", a.half, "Write the EXR as 16-bit half floats");
  c->add_flag("-q,--quiet", a.quiet, "No summary line");
  return c;
}

namespace {

struct Part {
  std::string path;
  PartHeader head;
  Film film;
  ExrWindow window;
};

bool overlap(const Region& a, const Region& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

std::string range(int b, int e) { return "[" + std::to_string(b) + ", " + std::to_string(e) + ")"; }

Part read_part(const std::string& path) {
  Part p;
  p.path = path;
  ExrMetadata meta;
  p.film = read_exr(path, &meta, &p.window);
  p.head = PartHeader::from_meta(meta, path);
  const PartHeader& h = p.head;
  if (meta.numbers.count("nonuniform") && meta.numbers.at("nonuniform") != 0)
    throw InputError(path + ": its pixels hold different sample sets; merge the original parts instead");
  if (h.spp < 1) throw InputError(path + ": holds no samples (rs.spp " + std::to_string(h.spp) + ")");
  const Region& r = h.region;
  if (p.window.full_width != h.full_width || p.window.full_height != h.full_height || p.window.x0 != r.x0 ||
      p.window.y0 != r.y0 || p.film.width != r.width() || p.film.height != r.height())
    throw InputError(path + ": EXR windows disagree with the rs.full_* / rs.region_* header attributes");
  return p;
}

}  // namespace

int run_merge(const MergeArgs& a) {
  std::vector<Part> parts;
  for (const std::string& path : a.parts) parts.push_back(read_part(path));
  const PartHeader& first = parts[0].head;
  for (const Part& p : parts) {
    const PartHeader& h = p.head;
    if (h.full_width != first.full_width || h.full_height != first.full_height)
      throw InputError(p.path + ": resolution " + std::to_string(h.full_width) + "x" + std::to_string(h.full_height) +
                       " differs from " + parts[0].path + " (" + std::to_string(first.full_width) + "x" +
                       std::to_string(first.full_height) + ")");
    if (h.scene_hash != first.scene_hash)
      throw InputError(p.path + ": scene hash " + h.scene_hash + " differs from " + parts[0].path + " (" +
                       first.scene_hash + "): not the same scene, camera, seed, depth or mode");
  }
  for (size_t i = 0; i < parts.size(); ++i)
    for (size_t j = i + 1; j < parts.size(); ++j) {
      const PartHeader &x = parts[i].head, &y = parts[j].head;
      if (overlap(x.region, y.region) && x.sample_begin < y.sample_end() && y.sample_begin < x.sample_end())
        throw InputError(parts[j].path + ": overlaps " + parts[i].path + ": both hold samples " +
                         range(std::max(x.sample_begin, y.sample_begin), std::min(x.sample_end(), y.sample_end())) +
                         " of some pixels");
    }

  // Output data window: the bounding box of the parts.
  Region box = first.region;
  for (const Part& p : parts) {
    const Region& r = p.head.region;
    box = {std::min(box.x0, r.x0), std::min(box.y0, r.y0), std::max(box.x1, r.x1), std::max(box.y1, r.y1)};
  }
  const int bw = box.width(), bh = box.height();
  // Sums in double, weight = spp: a pixel held by one part comes back bit for bit (f * n / n
  // is exact in double for float f and n < 2^29).
  std::vector<double> sum(size_t(bw) * bh * 3, 0.0);
  std::vector<int> weight(size_t(bw) * bh, 0);
  std::vector<int> lo(size_t(bw) * bh, 0), hi(size_t(bw) * bh, 0);  // sample extent per pixel
  double seconds = 0;
  for (const Part& p : parts) {
    const PartHeader& h = p.head;
    seconds += h.render_seconds;
    for (int y = 0; y < p.film.height; ++y)
      for (int x = 0; x < p.film.width; ++x) {
        const size_t o = size_t(y + h.region.y0 - box.y0) * bw + size_t(x + h.region.x0 - box.x0);
        const float* c = &p.film.rgb[(size_t(y) * p.film.width + x) * 3];
        for (int k = 0; k < 3; ++k) sum[o * 3 + k] += double(c[k]) * h.spp;
        lo[o] = weight[o] ? std::min(lo[o], h.sample_begin) : h.sample_begin;
        hi[o] = weight[o] ? std::max(hi[o], h.sample_end()) : h.sample_end();
        weight[o] += h.spp;
      }
  }
  Film film(bw, bh);
  size_t uncovered = 0;
  int wmin = 0, wmax = 0, lo0 = 0, hi0 = 0;
  bool uniform = true, first_px = true;
  for (size_t o = 0; o < weight.size(); ++o) {
    if (weight[o] == 0) {
      ++uncovered;
      continue;
    }
    for (int k = 0; k < 3; ++k) film.rgb[o * 3 + k] = float(sum[o * 3 + k] / weight[o]);
    if (first_px) {
      wmin = wmax = weight[o];
      lo0 = lo[o];
      hi0 = hi[o];
      first_px = false;
    }
    wmin = std::min(wmin, weight[o]);
    wmax = std::max(wmax, weight[o]);
    // The merged pixels share one contiguous sample range, or the result is not a part.
    uniform = uniform && lo[o] == lo0 && hi[o] == hi0 && weight[o] == hi0 - lo0;
  }
  uniform = uniform && uncovered == 0;

  PartHeader out = first;
  out.region = box;
  out.spp = uniform ? hi0 - lo0 : wmin;
  out.sample_begin = uniform ? lo0 : 0;
  out.spp_requested = out.spp;
  out.interrupted = std::any_of(parts.begin(), parts.end(), [](const Part& p) { return p.head.interrupted; });
  out.render_seconds = seconds;
  out.merged_parts = int(parts.size());
  ExrMetadata meta = out.to_meta();
  if (!uniform) {
    meta.numbers["nonuniform"] = 1;
    meta.numbers["spp_max"] = wmax;
  }
  write_exr(a.out, film, meta, a.half, ExrWindow{first.full_width, first.full_height, box.x0, box.y0});
  if (uncovered)
    std::fprintf(stderr, "raystream: warning: %zu pixels of the %dx%d data window are in no part (written as 0)\n",
                 uncovered, bw, bh);
  if (!uniform && wmin != wmax)
    std::fprintf(stderr, "raystream: warning: pixels hold %d to %d spp (some parts were cut short or missing)\n", wmin,
                 wmax);
  if (!a.quiet)
    std::fprintf(stderr, "raystream: merged %zu parts -> %s: %dx%d at (%d, %d) of %dx%d, %d spp%s\n", parts.size(),
                 a.out.c_str(), bw, bh, box.x0, box.y0, first.full_width, first.full_height, out.spp,
                 uniform ? "" : " (least per pixel)");
  return 0;
}

}  // namespace rs::cli
