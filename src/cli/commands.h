// The raystream subcommands: option structs, CLI11 registration, and their run functions.
#pragma once
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>
#include "bvh/builder.h"
#include "bvh/bvh8.h"
#include "integrator/render.h"
#include "traverse/traverse.h"

namespace rs::cli {

struct RenderArgs {
  std::string scene = "builtin:default";
  std::string capture_dir;           ///< --capture-rays DIR
  uint64_t capture_limit = 1000000;  ///< rays kept per kind: 640x360 16 spp stays under 1 GiB
  std::string exr_out, png_out, stats_out;
  std::string res = "640x360";
  std::string camera;
  std::string mode = "stream", traversal = "auto", tonemap = "aces";
  std::string triangle = "watertight", bvh = "object";
  std::string region, sample_range;
  int spp = 16, max_depth = 8, threads = 0, simd = 0, stream_size = 8192;
  uint32_t seed = 0;
  bool regenerate = true, no_tail_merge = false, no_tail_defer = false, quiet = false, half = false;
  float exposure = 0.0f, env_scale = 1.0f;
  std::string env, sky;
  double time_limit = 0.0;
  bool spp_given = false;  ///< --spp was on the command line (else --time-limit renders until the limit)
};

/// Upper bound of --spp and of a --sample-range slice.
constexpr int max_spp = 1 << 20;

struct MergeArgs {
  std::string out;
  std::vector<std::string> parts;
  bool half = false, quiet = false;
};

struct InfoArgs {
  std::string scene;
  std::string bvh = "object";
  bool json = false;
  int threads = 0;
};

struct TraceArgs {
  std::string scene, rays, out, stats, counters;
  std::string kernel = "single";
  std::string triangle = "watertight";
  std::string bvh = "object";
  bool occluded = false;
  int threads = 0, repeat = 1;
};

/// The `--triangle watertight|moller` option of render and trace: the ray/triangle test the
/// BVH's leaves are laid out for (bvh/bvh8.h).
void add_triangle_option(CLI::App* c, std::string& value);
TriangleTest parse_triangle_test(const std::string& name);

/// The `--bvh object|spatial` option of render, trace and info (heatmap's --builds): binned SAH object
/// splits, or SAH with spatial splits (SBVH). The tree changes the speed, not the hits.
void add_bvh_option(CLI::App* c, std::string& value);
/// A BuildConfig for the --triangle and --bvh option values.
BuildConfig build_config(const std::string& triangle, const std::string& bvh);

CLI::App* add_render(CLI::App& app, RenderArgs& a);
CLI::App* add_info(CLI::App& app, InfoArgs& a);
CLI::App* add_trace(CLI::App& app, TraceArgs& a);
CLI::App* add_merge(CLI::App& app, MergeArgs& a);

struct HeatmapArgs {
  std::string scene, capture, kind = "camera", out, exr;
  std::string kernels = "single", triangles = "watertight", builds = "object";
  float node_scale = 0.0f, tri_scale = 0.0f;
  int threads = 0;
};
CLI::App* add_heatmap(CLI::App& app, HeatmapArgs& a);
int run_heatmap(const HeatmapArgs& a);

struct CompareArgs {
  std::string scene, kernels, triangle = "watertight", json, csv, plot;
  std::vector<std::string> rays;
  bool occluded = false;
  int repeat = 3, threads = 0;
};
CLI::App* add_compare(CLI::App& app, CompareArgs& a);
int run_compare(const CompareArgs& a);
/// Kernels named in a comma list ("" = every kernel this CPU runs); InputError for others.
std::vector<Kernel> parse_kernel_list(const std::string& list);

/// Each returns the process exit code; bad input throws InputError (exit 2 in main).
int run_render(const RenderArgs& a);
int run_info(const InfoArgs& a);
int run_trace(const TraceArgs& a);
int run_merge(const MergeArgs& a);

/// The check of every floating-point option: a finite number of type T ("nan", "inf" and values
/// that overflow T are refused with a one-line usage error).
template <class T>
CLI::Validator finite_number() {
  static_assert(std::is_floating_point_v<T>);
  return CLI::Validator(
      [](std::string& s) -> std::string {
        T x{};
        if (!CLI::detail::lexical_cast(s, x) || !std::isfinite(x)) return "'" + s + "' is not a finite number";
        return {};
      },
      "FINITE");
}

/// Adds a floating-point option with the finite_number check.
template <class T>
CLI::Option* add_number(CLI::App* c, const std::string& name, T& value, const std::string& description) {
  return c->add_option(name, value, description)->check(finite_number<T>());
}

/// Parses "WxH" (both in 1..16384).
void parse_resolution(const std::string& s, int& w, int& h);
/// Parses the 10 comma-separated numbers of --camera into a Camera.
Camera parse_camera(const std::string& s);
/// "R,G,B" of --sky: three finite non-negative numbers; throws InputError otherwise.
Vec3 parse_sky(const std::string& s);

}  // namespace rs::cli
