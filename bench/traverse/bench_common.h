// Shared by bench_traverse and bench_stream: the default scene list, the calling thread's CPU
// clock, the options both take, and a main() that turns a bad scene into a one-line error.
#pragma once
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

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
