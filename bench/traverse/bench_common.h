// Shared by bench_traverse and bench_stream: the default scene list, the three ray sets, the
// calling thread's CPU clock, the options both take, and a main() that turns a bad scene into
// a one-line error.
#pragma once
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>
#include "scene/scene.h"
#include "traverse/embree_oracle.h"
#include "traverse/ray_sets.h"

namespace rs::bench {

/// Every <dir>/<name>/<name>.glb in RS_SCENES_DIR, sorted, then builtin:materials-100.
inline std::vector<std::string> default_scenes() {
  std::vector<std::string> out;
  if (std::filesystem::exists(RS_SCENES_DIR))
    for (const auto& d : std::filesystem::directory_iterator(RS_SCENES_DIR))
      if (d.is_directory()) {
        auto glb = d.path() / (d.path().filename().string() + ".glb");
        if (std::filesystem::exists(glb)) out.push_back(glb.string());
      }
  std::sort(out.begin(), out.end());
  out.push_back("builtin:materials-100");
  return out;
}

/// The benchmarks' ray sets, n rays each: "camera" (the scene's camera), "diffuse" (cosine
/// bounces from the camera rays' first hits, found with emb) and "shadow" (from those hits to
/// the scene's lights or points in its bounds). Not yet finish()ed.
inline std::vector<std::pair<std::string, test::RayBatch>> ray_sets(const Scene& scene, const test::EmbreeScene& emb, size_t n) {
  const Bbox3 bounds = test::mesh_bounds(scene.mesh);
  const float eps = 1e-4f * length(bounds.extent());
  std::vector<std::pair<std::string, test::RayBatch>> sets(3);
  sets[0].first = "camera";
  sets[0].second.rays = test::camera_rays(scene.camera, n, 1);
  const std::vector<test::SurfacePoint> pts = test::first_hits(emb, scene.mesh, sets[0].second.rays);
  sets[1].first = "diffuse";
  sets[1].second.rays = test::diffuse_rays(pts, n, eps, 2);
  sets[2].first = "shadow";
  sets[2].second.rays = test::shadow_rays(pts, &scene, bounds, n, eps, 3);
  return sets;
}

/// CPU time of the calling thread (the --cpu / --cpu-time modes: robust on a shared machine).
inline double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// The options of both benchmarks: --rays, --repeats, --threads, --set and the scenes.
inline void add_common_options(CLI::App& app, size_t& rays, int& repeats, int& threads, std::string& set_filter,
                               std::vector<std::string>& scenes) {
  app.add_option("--rays", rays, "rays per set")->check(CLI::PositiveNumber);
  app.add_option("--repeats", repeats, "repeats (the median is reported)")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "worker threads (0: all)")->check(CLI::NonNegativeNumber);
  app.add_option("--set", set_filter, "only this ray set")->check(CLI::IsMember({"camera", "diffuse", "shadow"}));
  app.add_option("scenes", scenes, "paths or builtin:NAME (default: every shared scene + builtin:materials-100)");
}

/// Runs body(argc, argv); an exception (a bad scene path or file) is one line on stderr, exit 2.
inline int guarded_main(const char* name, int (*body)(int, char**), int argc, char** argv) {
  try {
    return body(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  }
}

}  // namespace rs::bench
