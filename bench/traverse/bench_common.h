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

/// The benchmarks' ray sets, n rays each: the oracle's camera, diffuse and shadow sets
/// (test::make_ray_sets with seed 1, no adversarial sets), as batches not yet finish()ed.
inline std::vector<std::pair<std::string, test::RayBatch>> ray_sets(const Scene& scene, const test::EmbreeScene& emb, size_t n) {
  std::vector<std::pair<std::string, test::RayBatch>> out;
  for (test::NamedRays& s : test::make_ray_sets(scene.mesh, &scene, scene.camera, emb, n, 1, false)) {
    out.emplace_back(std::move(s.name), test::RayBatch{});
    out.back().second.rays = std::move(s.rays);
  }
  return out;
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
