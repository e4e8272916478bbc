// `raystream trace`: closest-hit or occlusion queries for a ray file, timed.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include "bvh/builder.h"
#include "cli/commands.h"
#include "image/output_file.h"
#include "lab/cost_summary.h"
#include "lab/kernel_run.h"
#include "core/error.h"
#include "core/timer.h"
#include "scenes/load_scene.h"
#include "scene/ray_file.h"
#include "traverse/traverse.h"

namespace rs::cli {

CLI::App* add_trace(CLI::App& app, TraceArgs& a) {
  CLI::App* c = app.add_subcommand("trace", "Trace a ray file (closest hit or occlusion) and time the kernel");
  c->footer(
      "Examples:\n"
      "  raystream trace builtin:cornell --rays camera.rays --kernel single -o camera.hits\n"
      "  raystream trace scene.glb --rays shadow.rays --kernel packet8 --occluded -o shadow.occl --repeat 5 --stats s.json\n"
      "  raystream trace scene.glb --rays cap/bounce1.rays --kernel orst -o b1.hits --counters b1-costs.json\n"
      "File formats: ../shared/formats/rays-and-hits.md (.rays in; .hits, or .occl with --occluded, out).");
  c->add_option("scene", a.scene, "Scene file or builtin:NAME")->required();
  c->add_option("--rays", a.rays, "Input ray file (.rays)")->required();
  c->add_option("--kernel", a.kernel, "single | packet8 | packet16 | drst | orst")
      ->check(CLI::IsMember({"single", "packet8", "packet16", "drst", "orst"}))->capture_default_str();
  add_triangle_option(c, a.triangle);
  add_bvh_option(c, a.bvh);
  c->add_flag("--occluded", a.occluded, "Any-hit (occlusion) query; writes a .occl file");
  c->add_option("-o,--output", a.out, "Output .hits (or .occl) file")->required();
  c->add_option("--threads", a.threads, "Threads (0 = all)")->check(CLI::Range(0, 1024));
  c->add_option("--repeat", a.repeat, "Time the tracing this many times and report the median")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  c->add_option("--stats", a.stats, "Write {kernel, rays, seconds, mrays_per_second} as JSON here");
  c->add_option("--counters", a.counters,
                "Write per-ray cost counters (nodes, boxes, leaves, tris, pushes, pops: mean, p50/p90/p99/max; "
                "histograms of nodes and tris) of the kernel's counting build as JSON here");
  return c;
}

int run_trace(const TraceArgs& a) {
  const Kernel kernel = parse_kernel(a.kernel.c_str());
  const int threads = a.threads > 0 ? a.threads : tbb::this_task_arena::max_concurrency();
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(threads));
  std::vector<Ray> rays = read_rays(a.rays);
  Scene scene = load_scene(a.scene);
  const BuildConfig build = build_config(a.triangle, a.bvh);
  Bvh8 bvh = build_bvh8(scene.mesh, build);
  const lab::RayArrays soa(rays);
  const size_t n = rays.size();
  lab::TraceResults res(n);
  // Refuse an unavailable kernel before timing anything.
  if (!kernel_available(kernel, active_isa()))
    throw InputError(std::string("--kernel ") + a.kernel + ": not available on this CPU / in this build");
  const double seconds = lab::time_trace(kernel, bvh, soa, a.occluded, res, a.repeat);
  const double mrays = seconds > 0 ? double(n) / seconds * 1e-6 : 0.0;

  if (a.occluded) write_occlusion(a.out, res.occluded);
  else write_hits(a.out, res.hit_records());
  if (!a.counters.empty()) {
    // a separate run of the kernel's counting instantiation (the timed runs count nothing)
    std::vector<RayCost> cost(n);
    lab::TraceResults counted(n);
    lab::trace_all(kernel, bvh, soa, a.occluded, counted, cost.data());
    nlohmann::json j = lab::cost_summary(cost);
    j["kernel"] = a.kernel;
    j["triangle"] = a.triangle;
    j["bvh"] = a.bvh;
    j["query"] = a.occluded ? "any" : "closest";
    j["rays_file"] = a.rays;
    write_output(a.counters, [&](std::ostream& os, bool) { os << j.dump(2) << "\n"; });
  }
  std::printf("kernel %s, rays %zu, seconds %.6f, Mrays/s %.3f\n", a.kernel.c_str(), n, seconds, mrays);
  if (!a.stats.empty()) {
    nlohmann::json j = {{"kernel", a.kernel}, {"triangle", a.triangle}, {"bvh", a.bvh}, {"rays", n}, {"seconds", seconds}, {"mrays_per_second", mrays},
                        {"occluded", a.occluded}, {"threads", threads}, {"repeat", a.repeat}};
    std::ofstream f(a.stats);
    if (!f) throw InputError(a.stats + ": cannot open for writing");
    f << j.dump(2) << "\n";
  }
  return 0;
}

}  // namespace rs::cli
