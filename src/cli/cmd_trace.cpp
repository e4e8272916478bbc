// `raystream trace`: closest-hit or occlusion queries for a ray file, timed.
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include "bvh/builder.h"
#include "cli/commands.h"
#include "core/aligned.h"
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
      "File formats: ../shared/formats/rays-and-hits.md (.rays in; .hits, or .occl with --occluded, out).");
  c->add_option("scene", a.scene, "Scene file or builtin:NAME")->required();
  c->add_option("--rays", a.rays, "Input ray file (.rays)")->required();
  c->add_option("--kernel", a.kernel, "single | packet8 | packet16 | drst | orst")
      ->check(CLI::IsMember({"single", "packet8", "packet16", "drst", "orst"}))->capture_default_str();
  add_triangle_option(c, a.triangle);
  c->add_flag("--occluded", a.occluded, "Any-hit (occlusion) query; writes a .occl file");
  c->add_option("-o,--output", a.out, "Output .hits (or .occl) file")->required();
  c->add_option("--threads", a.threads, "Threads (0 = all)")->check(CLI::Range(0, 1024));
  c->add_option("--repeat", a.repeat, "Time the tracing this many times and report the median")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  c->add_option("--stats", a.stats, "Write {kernel, rays, seconds, mrays_per_second} as JSON here");
  return c;
}

/// Owned SoA copy of a ray file.
struct RayArrays {
  aligned_vector<float> ox, oy, oz, dx, dy, dz, tn, tf;
  explicit RayArrays(const std::vector<Ray>& r)
      : ox(r.size()), oy(r.size()), oz(r.size()), dx(r.size()), dy(r.size()), dz(r.size()), tn(r.size()),
        tf(r.size()) {
    for (size_t i = 0; i < r.size(); ++i) {
      ox[i] = r[i].org.x; oy[i] = r[i].org.y; oz[i] = r[i].org.z;
      dx[i] = r[i].dir.x; dy[i] = r[i].dir.y; dz[i] = r[i].dir.z;
      tn[i] = r[i].tnear; tf[i] = r[i].tfar;
    }
  }
  RaySoA view() const { return {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tn.data(), tf.data()}; }
};

int run_trace(const TraceArgs& a) {
  const Kernel kernel = parse_kernel(a.kernel.c_str());
  const int threads = a.threads > 0 ? a.threads : tbb::this_task_arena::max_concurrency();
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(threads));
  std::vector<Ray> rays = read_rays(a.rays);
  Scene scene = load_scene(a.scene);
  BuildConfig build;
  build.triangle_test = parse_triangle_test(a.triangle);
  Bvh8 bvh = build_bvh8(scene.mesh, build);
  RayArrays soa(rays);
  const RaySoA view = soa.view();
  const size_t n = rays.size();

  aligned_vector<float> t(n), u(n), v(n);
  aligned_vector<uint32_t> prim(n);
  std::vector<uint8_t> occl(n);
  const HitSoA hits{t.data(), u.data(), v.data(), prim.data()};
  // Chunks of a stream's size: the unit the stream kernels are designed for.
  const size_t chunk = 4096;
  // Refuse an unavailable kernel before timing anything.
  if (!kernel_available(kernel, active_isa()))
    throw InputError(std::string("--kernel ") + a.kernel + ": not available on this CPU / in this build");
  std::vector<double> times;
  for (int r = 0; r < a.repeat; ++r) {
    Stopwatch sw;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, chunk), [&](const tbb::blocked_range<size_t>& range) {
      std::vector<uint32_t> ids(range.size());
      for (size_t i = 0; i < ids.size(); ++i) ids[i] = uint32_t(range.begin() + i);
      if (a.occluded)
        occluded_stream(kernel, bvh, view, ids.data(), ids.size(), occl.data());
      else
        intersect_stream(kernel, bvh, view, ids.data(), ids.size(), hits);
    });
    times.push_back(sw.seconds());
  }
  std::sort(times.begin(), times.end());
  const double seconds = times[times.size() / 2];
  const double mrays = seconds > 0 ? double(n) / seconds * 1e-6 : 0.0;

  if (a.occluded) {
    write_occlusion(a.out, occl);
  } else {
    std::vector<Hit> out(n);
    for (size_t i = 0; i < n; ++i) out[i] = {t[i], u[i], v[i], prim[i]};
    write_hits(a.out, out);
  }
  std::printf("kernel %s, rays %zu, seconds %.6f, Mrays/s %.3f\n", a.kernel.c_str(), n, seconds, mrays);
  if (!a.stats.empty()) {
    nlohmann::json j = {{"kernel", a.kernel}, {"triangle", a.triangle}, {"rays", n}, {"seconds", seconds}, {"mrays_per_second", mrays},
                        {"occluded", a.occluded}, {"threads", threads}, {"repeat", a.repeat}};
    std::ofstream f(a.stats);
    if (!f) throw InputError(a.stats + ": cannot open for writing");
    f << j.dump(2) << "\n";
  }
  return 0;
}

}  // namespace rs::cli
