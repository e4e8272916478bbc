// `raystream compare-kernels`: every kernel on every ray file of a capture, one table.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include "bvh/builder.h"
#include "cli/commands.h"
#include "core/error.h"
#include "image/output_file.h"
#include "lab/capture_files.h"
#include "lab/compare_kernels.h"
#include "scenes/load_scene.h"

namespace rs::cli {

namespace fs = std::filesystem;

std::vector<Kernel> parse_kernel_list(const std::string& list) {
  std::vector<Kernel> out;
  if (list.empty()) {
    for (Kernel k : {Kernel::single, Kernel::packet8, Kernel::packet16, Kernel::drst, Kernel::orst})
      if (kernel_available(k, active_isa())) out.push_back(k);
    return out;
  }
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const Kernel k = parse_kernel(item.c_str());
    if (!kernel_available(k, active_isa())) throw InputError("--kernels: " + item + " is not available on this CPU");
    out.push_back(k);
  }
  if (out.empty()) throw InputError("--kernels: empty list");
  return out;
}

CLI::App* add_compare(CLI::App& app, CompareArgs& a) {
  CLI::App* c = app.add_subcommand("compare-kernels",
                                   "Run every traversal kernel on the ray files of a capture and compare speed, cost "
                                   "and results");
  c->footer(
      "Examples:\n"
      "  raystream render scene.glb --res 320x180 --spp 4 --capture-rays cap -o s.exr\n"
      "  raystream compare-kernels scene.glb --rays cap --repeat 5 --csv cmp.csv --plot cmp.png\n"
      "  raystream compare-kernels scene.glb --rays cap/camera.rays cap/shadow1.rays --kernels single,orst\n"
      "A folder is a capture (capture.json: every kind, with the render's results); a .rays file is a closest-hit\n"
      "query (any hit if its name starts with \"shadow\" or with --occluded), checked against NAME.hits / NAME.occl\n"
      "next to it when present. Results agree when both miss, or hit at the same t (an equal-t tie may pick\n"
      "another triangle). The Embree reference rows are in bench/ and tests/ only.\n"
      "Exit code 1 when any kernel disagrees.");
  c->add_option("scene", a.scene, "Scene file or builtin:NAME (as rendered)")->required();
  c->add_option("--rays", a.rays, "Capture folder(s) or .rays file(s)")->required();
  c->add_option("--kernels", a.kernels, "Comma list of single,packet8,packet16,drst,orst (default: all this CPU runs; "
                                        "the first is the reference)");
  add_triangle_option(c, a.triangle);
  c->add_flag("--occluded", a.occluded, "Given .rays files are any-hit queries");
  c->add_option("--repeat", a.repeat, "Timed runs per kernel and file (median)")->check(CLI::Range(1, 1000))->capture_default_str();
  c->add_option("--threads", a.threads, "Threads (0 = all)")->check(CLI::Range(0, 1024));
  c->add_option("--json", a.json, "Also write the rows as JSON here");
  c->add_option("--csv", a.csv, "Also write the rows as CSV here");
  c->add_option("--plot", a.plot, "Also draw a bar chart of Mrays/s (PNG) here");
  return c;
}

int run_compare(const CompareArgs& a) {
  const std::vector<Kernel> kernels = parse_kernel_list(a.kernels);
  const int threads = a.threads > 0 ? a.threads : tbb::this_task_arena::max_concurrency();
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(threads));
  std::vector<lab::RayFileSpec> files;
  for (const std::string& r : a.rays) {
    if (fs::is_directory(r)) {
      const lab::Capture cap = lab::read_capture(r);
      if (cap.info.value("triangle", std::string("watertight")) != a.triangle)
        std::fprintf(stderr, "raystream: note: %s was rendered with --triangle %s; results are compared only up to it\n",
                     r.c_str(), cap.info.value("triangle", std::string("?")).c_str());
      for (const lab::CaptureFile& f : cap.files) files.push_back({f.name, f.rays, f.results, f.shadow});
    } else {
      const fs::path p(r);
      const std::string stem = p.stem().string();
      const bool occ = a.occluded || stem.rfind("shadow", 0) == 0;
      fs::path res = p;
      res.replace_extension(occ ? ".occl" : ".hits");
      files.push_back({stem, r, fs::exists(res) ? res.string() : "", occ});
    }
  }
  const Scene scene = load_scene(a.scene);
  const Bvh8 bvh = build_bvh8(scene.mesh, build_config(a.triangle, "object"));
  const std::vector<lab::CompareRow> rows = lab::compare_kernels(bvh, files, kernels, a.repeat);
  lab::print_table(rows, stdout);
  std::printf("scene %s, triangle %s, ISA %s, %d threads, median of %d runs\n", a.scene.c_str(), a.triangle.c_str(),
              isa_name(active_isa()), threads, a.repeat);
  if (!a.json.empty()) {
    nlohmann::json j = {{"scene", a.scene}, {"triangle", a.triangle}, {"isa", isa_name(active_isa())},
                        {"threads", threads}, {"repeat", a.repeat}, {"rows", lab::rows_json(rows)}};
    write_output(a.json, [&](std::ostream& os, bool) { os << j.dump(2) << "\n"; });
  }
  if (!a.csv.empty()) write_output(a.csv, [&](std::ostream& os, bool) { os << lab::rows_csv(rows); });
  if (!a.plot.empty()) lab::plot_rows(a.plot, rows);
  for (const lab::CompareRow& r : rows)
    if (r.disagreements > 0 || r.recorded_disagreements > 0) return 1;
  return 0;
}

}  // namespace rs::cli
