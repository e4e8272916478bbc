// `raystream render`: load, build, render with the chosen mode, write EXR / PNG / stats.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include "bvh/builder.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "core/error.h"
#include "core/timer.h"
#include "image/exr_io.h"
#include "image/png_io.h"
#include "scene/load_scene.h"
#include "simd/isa.h"

namespace rs::cli {

CLI::App* add_render(CLI::App& app, RenderArgs& a) {
  CLI::App* c = app.add_subcommand("render", "Render a scene to EXR and/or PNG");
  c->footer(
      "Examples:\n"
      "  raystream render -o default.exr --png default.png\n"
      "  raystream render builtin:cornell --spp 64 --res 512x512 --png cornell.png\n"
      "  raystream render scene.glb --mode packet --simd 8 -o out.exr --stats stats.json\n"
      "  raystream render builtin:materials-100 --mode stream --traversal orst --stream-size 4096 -o m.exr");
  c->add_option("scene", a.scene, "Scene file (.gltf, .glb, .obj) or builtin:NAME (cornell, default, materials-N)")
      ->capture_default_str();
  c->add_option("-o,--output", a.exr_out, "Output EXR file (a .png name writes PNG instead)");
  c->add_option("--png", a.png_out, "Also (or only) write an 8-bit sRGB PNG here");
  c->add_option("--spp", a.spp, "Samples per pixel")->check(CLI::Range(1, 1 << 20))->capture_default_str();
  c->add_option("--res", a.res, "Resolution WxH")->capture_default_str();
  c->add_option("--max-depth", a.max_depth, "Maximum bounces")->check(CLI::Range(1, 1024))->capture_default_str();
  c->add_option("--seed", a.seed, "Random seed")->capture_default_str();
  c->add_option("--threads", a.threads, "Threads (0 = all)")->check(CLI::Range(0, 1024));
  c->add_option("--camera", a.camera, "eye_x,eye_y,eye_z,target_x,target_y,target_z,up_x,up_y,up_z,vfov_deg");
  c->add_option("--mode", a.mode, "single | packet | stream")
      ->check(CLI::IsMember({"single", "packet", "stream"}))->capture_default_str();
  c->add_option("--traversal", a.traversal, "Stream-mode extension-ray traversal: single | drst | orst")
      ->check(CLI::IsMember({"single", "drst", "orst"}))->capture_default_str();
  c->add_option("--simd", a.simd, "Packet / stream SIMD width: 8 or 16 (default: widest available)")
      ->check(CLI::IsMember({0, 8, 16}));
  c->add_option("--stream-size", a.stream_size, "Rays per local stream (256..16384)")
      ->check(CLI::Range(256, 16384))->capture_default_str();
  c->add_flag("--regenerate", a.regenerate, "Stream mode: refill the stream with new camera paths as paths end");
  c->add_option("--env", a.env, "Equirectangular EXR environment light");
  c->add_option("--env-scale", a.env_scale, "Environment radiance scale")->capture_default_str();
  c->add_option("--tonemap", a.tonemap, "PNG tonemapping: aces | clamp")
      ->check(CLI::IsMember({"aces", "clamp"}))->capture_default_str();
  c->add_option("--exposure", a.exposure, "PNG exposure in stops")->capture_default_str();
  c->add_flag("--half", a.half, "Write the EXR as 16-bit half floats");
  c->add_option("--stats", a.stats_out, "Write render statistics as JSON here");
  c->add_flag("-q,--quiet", a.quiet, "No progress bar or summary");
  return c;
}

static RenderSettings make_settings(const RenderArgs& a) {
  RenderSettings s;
  parse_resolution(a.res, s.width, s.height);
  s.spp = a.spp;
  s.max_depth = a.max_depth;
  s.seed = a.seed;
  s.threads = a.threads;
  s.mode = a.mode == "single" ? RenderMode::single : a.mode == "packet" ? RenderMode::packet : RenderMode::stream;
  s.traversal = a.traversal == "drst" ? StreamTraversal::drst
                : a.traversal == "orst" ? StreamTraversal::orst : StreamTraversal::single;
  s.simd_width = a.simd;
  if (s.simd_width == 16 && !cpu_supports(Isa::avx512))
    throw InputError("--simd 16 needs AVX-512, which this CPU lacks");
  s.stream_size = a.stream_size;
  s.regenerate = a.regenerate;
  s.env_map = a.env;
  s.env_scale = a.env_scale;
  s.time_limit = a.time_limit;
  return s;
}

static void write_stats(const std::string& path, const RenderArgs& a, const RenderSettings& s, const RenderStats& st,
                        int threads) {
  nlohmann::json j;
  j["scene"] = a.scene;
  j["mode"] = mode_name(s.mode);
  j["traversal"] = s.mode == RenderMode::stream ? traversal_name(s.traversal) : (s.mode == RenderMode::packet ? "packet" : "single");
  j["simd_width"] = st.simd_width;
  j["width"] = s.width;
  j["height"] = s.height;
  j["spp"] = st.spp_done;
  j["threads"] = threads;
  j["stream_size"] = s.mode == RenderMode::stream ? nlohmann::json(s.stream_size) : nlohmann::json(nullptr);
  j["render_seconds"] = st.render_seconds;
  j["rays"] = {{"camera", st.camera_rays}, {"extension", st.extension_rays}, {"shadow", st.shadow_rays},
               {"total", st.total_rays()}};
  j["mrays_per_second"] = st.render_seconds > 0 ? double(st.total_rays()) / st.render_seconds * 1e-6 : 0.0;
  j["shading"] = {{"lanes_active", st.lanes_active}, {"lanes_executed", st.lanes_executed},
                  {"simd_utilization", st.lanes_executed ? double(st.lanes_active) / double(st.lanes_executed) : 0.0}};
  j["time_breakdown_seconds"] = {{"ray_generation", st.t_ray_generation}, {"intersection", st.t_intersection},
                                 {"sorting", st.t_sorting},               {"shading", st.t_shading},
                                 {"shadow_intersection", st.t_shadow},    {"accumulation", st.t_accumulation}};
  j["stream_bytes_per_thread"] =
      s.mode == RenderMode::stream ? nlohmann::json(st.stream_bytes_per_thread) : nlohmann::json(nullptr);
  j["samples_accumulated"] = st.samples_accumulated;
  j["dropped_samples"] = st.dropped_samples;
  j["extension_batches"] = st.trace_batches;
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open for writing");
  out << j.dump(2) << "\n";
}

int run_render(const RenderArgs& a) {
  std::string exr = a.exr_out, png = a.png_out;
  if (!exr.empty() && std::filesystem::path(exr).extension() == ".png" && png.empty()) std::swap(exr, png);
  if (exr.empty() && png.empty())
    throw InputError("render: no output named (use -o out.exr and/or --png out.png)");
  RenderSettings s = make_settings(a);
  const int threads = a.threads > 0 ? a.threads : tbb::this_task_arena::max_concurrency();
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(threads));

  Stopwatch total;
  Scene scene = load_scene(a.scene);
  for (const std::string& w : scene.warnings) std::fprintf(stderr, "raystream: warning: %s: %s\n", a.scene.c_str(), w.c_str());
  if (!a.camera.empty()) {
    scene.camera = parse_camera(a.camera);
    scene.has_camera = true;
  }
  Bvh8 bvh = build_bvh8(scene.mesh);

  Progress progress(!a.quiet);
  RenderOutput out = render(scene, bvh, s, [&](double f, uint64_t rays) { progress.update(f, rays); });
  progress.finish();
  const RenderStats& st = out.stats;
  if (st.env_default_white && !a.quiet)
    std::fprintf(stderr, "raystream: note: the scene has no light; lit by a uniform white environment\n");

  ExrMetadata meta;
  meta.strings["scene"] = a.scene;
  meta.strings["mode"] = mode_name(s.mode);
  meta.numbers["spp"] = st.spp_done;
  meta.numbers["render_seconds"] = st.render_seconds;
  meta.numbers["seed"] = s.seed;
  if (!exr.empty()) write_exr(exr, out.film, meta, a.half);
  if (!png.empty()) write_png(png, out.film, a.tonemap == "clamp" ? Tonemap::clamp : Tonemap::aces, a.exposure);
  if (!a.stats_out.empty()) write_stats(a.stats_out, a, s, st, threads);
  if (!a.quiet) {
    const double mrays = st.render_seconds > 0 ? double(st.total_rays()) / st.render_seconds * 1e-6 : 0.0;
    std::fprintf(stderr, "raystream: %s %dx%d %d spp, mode %s: render %.2f s, %.2f Mray/s, total %.2f s -> %s%s%s\n",
                 a.scene.c_str(), s.width, s.height, st.spp_done, mode_name(s.mode), st.render_seconds, mrays,
                 total.seconds(), exr.c_str(), (!exr.empty() && !png.empty()) ? ", " : "", png.c_str());
  }
  return 0;
}

}  // namespace rs::cli
