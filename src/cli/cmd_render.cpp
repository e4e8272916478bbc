// `raystream render`: load, build, render with the chosen mode, write EXR / PNG / stats.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>
#include "bvh/builder.h"
#include "cli/commands.h"
#include "cli/memory_limits.h"
#include "cli/part_header.h"
#include "cli/progress.h"
#include "cli/signals.h"
#include "core/error.h"
#include "core/timer.h"
#include "image/exr_io.h"
#include "image/output_file.h"
#include "image/png_io.h"
#include "lab/capture_files.h"
#include "scenes/load_scene.h"
#include "simd/isa.h"

namespace rs::cli {

CLI::App* add_render(CLI::App& app, RenderArgs& a) {
  CLI::App* c = app.add_subcommand("render", "Render a scene to EXR and/or PNG");
  c->footer(
      "Examples:\n"
      "  raystream render -o default.exr --png default.png\n"
      "  raystream render builtin:cornell --spp 64 --res 512x512 --png cornell.png\n"
      "  raystream render scene.glb --mode packet --simd 8 -o out.exr --stats stats.json\n"
      "  raystream render builtin:materials-100 --mode stream --traversal orst --stream-size 4096 -o m.exr\n"
      "  raystream render scene.glb --res 1920x1080 --region 0,0,960,540 -o part0.exr   (one crop; see merge)\n"
      "  raystream render scene.glb --sample-range 0,256 -o slice0.exr                  (one sample slice)\n"
      "  raystream render scene.glb --time-limit 60 -o out.exr   (as many spp as fit in a minute)\n"
      "Ctrl-C (SIGINT) or SIGTERM drops the pass in flight (after the first pass), writes the image of the\n"
      "passes done (rs.spp in the EXR header) and exits with code 130; a second Ctrl-C quits at once.");
  c->add_option("scene", a.scene, "Scene file (.gltf, .glb, .obj) or builtin:NAME (cornell, default, materials-N)")
      ->capture_default_str();
  c->add_option("-o,--output", a.exr_out, "Output EXR file (a .png name writes PNG instead; - is standard output)");
  c->add_option("--png", a.png_out, "Also (or only) write an 8-bit sRGB PNG here (- is standard output)");
  CLI::Option* spp = c->add_option("--spp", a.spp, "Samples per pixel")
                         ->check(CLI::Range(1, max_spp))
                         ->capture_default_str()
                         ->each([&a](const std::string&) { a.spp_given = true; });
  c->add_option("--res", a.res, "Resolution WxH")->capture_default_str();
  c->add_option("--max-depth", a.max_depth, "Maximum bounces")->check(CLI::Range(1, 1024))->capture_default_str();
  c->add_option("--seed", a.seed, "Random seed")->capture_default_str();
  c->add_option("--threads", a.threads, "Threads (0 = all)")->check(CLI::Range(0, 1024));
  c->add_option("--camera", a.camera, "eye_x,eye_y,eye_z,target_x,target_y,target_z,up_x,up_y,up_z,vfov_deg");
  c->add_option("--mode", a.mode, "single | packet | stream")
      ->check(CLI::IsMember({"single", "packet", "stream"}))->capture_default_str();
  c->add_option("--traversal", a.traversal,
                 "Stream-mode traversal: auto (orst, the fastest measured, where the ISA has stream kernels; "
                 "else single) | single | drst | orst")
      ->check(CLI::IsMember({"auto", "single", "drst", "orst"}))->capture_default_str();
  add_triangle_option(c, a.triangle);
  add_bvh_option(c, a.bvh);
  c->add_option("--simd", a.simd, "Packet / stream SIMD width: 8 or 16 (default: widest available)")
      ->check(CLI::IsMember({0, 8, 16}));
  c->add_option("--stream-size", a.stream_size, "Rays per local stream (256..16384)")
      ->check(CLI::Range(256, 16384))->capture_default_str();
  c->add_flag("--regenerate,!--no-regenerate", a.regenerate,
              "Stream mode: top the stream up with new camera paths after every bounce as paths end (the "
              "default); --no-regenerate starts a new wave of camera paths only when the stream has drained");
  c->add_flag("--no-tail-merge", a.no_tail_merge,
              "Stream mode: shade each material's last partial SIMD batch on its own instead of merging the "
              "remainders of materials that share a shader kind (the paper's scheme; lowers SIMD utilization)");
  c->add_flag("--no-tail-defer", a.no_tail_defer,
              "Stream mode: shade each partial SIMD batch in the stage it occurs instead of keeping it in the "
              "stream for the next stage's hits (with --no-tail-merge: the paper's scheme)");
  c->add_option("--env", a.env, "Equirectangular EXR environment light (+y up; importance-sampled)");
  add_number(c, "--env-scale", a.env_scale, "Environment radiance scale (also of the white default without lights)")
      ->capture_default_str();
  c->add_option("--sky", a.sky,
                "Uniform environment of radiance R,G,B, also where the scene has lights (instead of --env; like "
                "Embree's pathtracer --ambientlight)");
  c->add_option("--tonemap", a.tonemap, "PNG tonemapping: aces | clamp")
      ->check(CLI::IsMember({"aces", "clamp"}))->capture_default_str();
  add_number(c, "--exposure", a.exposure, "PNG exposure in stops")->capture_default_str();
  c->add_flag("--half", a.half, "Write the EXR as 16-bit half floats");
  c->add_option("--stats", a.stats_out, "Write render statistics as JSON here (- is standard output)");
  c->add_flag("-q,--quiet", a.quiet, "No progress bar or summary");
  c->add_option("--region", a.region,
                "Render only the crop x0,y0,x1,y1 of the full frame (pixels, x1 and y1 exclusive); the EXR keeps "
                "the full display window with the crop as data window");
  c->add_option("--sample-range", a.sample_range,
                "Render samples S0..S1-1 of every pixel (S0,S1; instead of --spp): slices merge into one render")
      ->excludes(spp);
  add_number(c, "--time-limit", a.time_limit,
                "Render passes until SECONDS have passed (and at most --spp, default unbounded), then write the "
                "passes done")
      ->check(CLI::PositiveNumber);
  c->add_option("--capture-rays", a.capture_dir,
                "Also write the rays the render traces, per kind and bounce (camera, bounce1.., shadow1..), with "
                "the results it found, into this folder (see README: Comparing traversal algorithms)");
  c->add_option("--capture-limit", a.capture_limit,
                "Rays kept per kind: a uniform subsample, deterministic by --seed, when there are more")
      ->check(CLI::Range(uint64_t(1), uint64_t(1) << 32))->capture_default_str();
  return c;
}

/// Parses comma-separated integers of flag; throws InputError naming flag and the expected form.
static std::vector<long> parse_ints(const std::string& s, const std::string& flag, size_t count, const char* form) {
  std::vector<long> v;
  size_t start = 0;
  while (start <= s.size()) {
    size_t end = s.find(',', start);
    if (end == std::string::npos) end = s.size();
    const std::string item = s.substr(start, end - start);
    size_t used = 0;
    long x = 0;
    try {
      x = std::stol(item, &used);
    } catch (const std::exception&) {
      used = std::string::npos;
    }
    if (item.empty() || used != item.size() || x < 0 || x > (1l << 30))
      throw InputError(flag + " '" + s + "': expected " + form + " (non-negative integers)");
    v.push_back(x);
    start = end + 1;
  }
  if (v.size() != count) throw InputError(flag + " '" + s + "': expected " + form);
  return v;
}

static RenderSettings make_settings(const RenderArgs& a) {
  RenderSettings s;
  parse_resolution(a.res, s.width, s.height);
  // With a time limit and no --spp, render until the limit.
  s.spp = a.time_limit > 0 && !a.spp_given ? max_spp : a.spp;
  if (!a.region.empty()) {
    const std::vector<long> r = parse_ints(a.region, "--region", 4, "x0,y0,x1,y1");
    const Region reg{int(r[0]), int(r[1]), int(r[2]), int(r[3])};
    if (reg.x0 >= reg.x1 || reg.y0 >= reg.y1 || reg.x1 > s.width || reg.y1 > s.height)
      throw InputError("--region '" + a.region + "': must lie inside the " + std::to_string(s.width) + "x" +
                       std::to_string(s.height) + " frame with x0 < x1 and y0 < y1");
    s.region = reg;
  }
  if (!a.sample_range.empty()) {
    const std::vector<long> r = parse_ints(a.sample_range, "--sample-range", 2, "S0,S1");
    if (r[0] >= r[1] || r[1] - r[0] > max_spp)
      throw InputError("--sample-range '" + a.sample_range + "': need S0 < S1 and at most " +
                       std::to_string(max_spp) + " samples");
    s.sample_begin = int(r[0]);
    s.spp = int(r[1] - r[0]);
  }
  s.max_depth = a.max_depth;
  s.seed = a.seed;
  s.threads = a.threads;
  s.mode = a.mode == "single" ? RenderMode::single : a.mode == "packet" ? RenderMode::packet : RenderMode::stream;
  s.traversal = a.traversal == "drst"     ? StreamTraversal::drst
                : a.traversal == "orst"   ? StreamTraversal::orst
                : a.traversal == "single" ? StreamTraversal::single
                                          : StreamTraversal::automatic;
  s.simd_width = a.simd;
  if (s.simd_width == 16 && !cpu_supports(Isa::avx512))
    throw InputError("--simd 16 needs AVX-512, which this CPU lacks");
  s.stream_size = a.stream_size;
  s.regenerate = a.regenerate;
  s.merge_tails = !a.no_tail_merge;
  s.defer_tails = !a.no_tail_defer;
  s.env_map = a.env;
  s.env_scale = a.env_scale;
  if (!a.sky.empty()) {
    if (!a.env.empty()) throw InputError("--sky and --env exclude each other");
    s.sky = parse_sky(a.sky);
  }
  s.time_limit = a.time_limit;
  return s;
}

static void write_stats(const std::string& path, const RenderArgs& a, const RenderSettings& s, const RenderStats& st,
                        int threads) {
  nlohmann::json j;
  j["scene"] = a.scene;
  j["mode"] = mode_name(s.mode);
  j["traversal"] = kernel_name(render_traversal_kernel(s));  // what ran (auto resolved)
  j["triangle"] = a.triangle;
  j["bvh"] = a.bvh;
  j["simd_width"] = st.simd_width;
  j["width"] = s.width;
  j["height"] = s.height;
  j["spp"] = st.spp_done;
  j["threads"] = threads;
  j["stream_size"] = s.mode == RenderMode::stream ? nlohmann::json(s.stream_size) : nlohmann::json(nullptr);
  j["regenerate"] = s.mode == RenderMode::stream ? nlohmann::json(s.regenerate) : nlohmann::json(nullptr);
  j["render_seconds"] = st.render_seconds;
  j["render_cpu_seconds"] = st.render_cpu_seconds;
  j["rays"] = {{"camera", st.camera_rays}, {"extension", st.extension_rays}, {"shadow", st.shadow_rays},
               {"total", st.total_rays()}};
  j["mrays_per_second"] = st.render_seconds > 0 ? double(st.total_rays()) / st.render_seconds * 1e-6 : 0.0;
  j["shading"] = {{"lanes_active", st.lanes_active}, {"lanes_executed", st.lanes_executed},
                  {"simd_utilization", st.lanes_executed ? double(st.lanes_active) / double(st.lanes_executed) : 0.0},
                  {"batches", st.shading_batches}, {"merged_batches", st.merged_batches},
                  {"deferred_hits", st.deferred_hits}, {"deferred_again", st.deferred_again}};
  j["time_breakdown_seconds"] = {{"ray_generation", st.t_ray_generation}, {"intersection", st.t_intersection},
                                 {"sorting", st.t_sorting},               {"shading", st.t_shading},
                                 {"shadow_intersection", st.t_shadow},    {"accumulation", st.t_accumulation}};
  j["stream_bytes_per_thread"] =
      s.mode == RenderMode::stream ? nlohmann::json(st.stream_bytes_per_thread) : nlohmann::json(nullptr);
  j["sample_buffer_bytes_per_thread"] = st.sample_buffer_bytes_per_thread;
  j["samples_accumulated"] = st.samples_accumulated;
  j["dropped_samples"] = st.dropped_samples;
  j["extension_batches"] = st.trace_batches;
  write_output(path, [&](std::ostream& os, bool) { os << j.dump(2) << "\n"; });
}

/// Bytes a render of `pixels` pixels holds at once: the float sum and film (12 B each), the half
/// copy for --half and the 8-bit PNG with its encoder buffer.
static size_t framebuffer_bytes(size_t pixels, bool half, bool png) {
  return pixels * (24 + (half ? 6 : 0) + (png ? 8 : 0));
}

// The BVH build holds references, bounds and nodes per triangle; measured near 100 B on the
// builtin scenes, this keeps a margin so a refusal comes before the allocation, not during it.
constexpr size_t bvh_bytes_per_triangle = 192;

int run_render(const RenderArgs& a) {
  std::string exr = a.exr_out, png = a.png_out;
  if (!exr.empty() && std::filesystem::path(exr).extension() == ".png" && png.empty()) std::swap(exr, png);
  if (exr.empty() && png.empty() && a.capture_dir.empty())
    throw InputError("render: no output named (use -o out.exr and/or --png out.png, or --capture-rays DIR)");
  if ((exr == "-") + (png == "-") + (a.stats_out == "-") > 1)
    throw InputError("render: only one of -o, --png and --stats can be - (standard output)");
  RenderSettings s = make_settings(a);
  const Region region = s.region.value_or(Region{0, 0, s.width, s.height});
  require_memory(framebuffer_bytes(size_t(region.width()) * size_t(region.height()), a.half, !png.empty()),
                 "render: a " + std::to_string(region.width()) + "x" + std::to_string(region.height()) +
                     " framebuffer");
  const int threads = a.threads > 0 ? a.threads : tbb::this_task_arena::max_concurrency();
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(threads));
  InterruptGuard interrupt;

  Stopwatch total;
  Scene scene = load_scene(a.scene);
  for (const std::string& w : scene.warnings) std::fprintf(stderr, "raystream: warning: %s: %s\n", a.scene.c_str(), w.c_str());
  if (!a.camera.empty()) {
    scene.camera = parse_camera(a.camera);
    scene.has_camera = true;
  }
  require_memory(scene.mesh.triangle_count() * bvh_bytes_per_triangle,
                 "render: the BVH of " + std::to_string(scene.mesh.triangle_count()) + " triangles");
  if (interrupt.interrupted()) return interrupted_exit_code;  // nothing rendered yet: nothing to write
  const BuildConfig build = build_config(a.triangle, a.bvh);
  Bvh8 bvh = build_bvh8(scene.mesh, build);
  if (interrupt.interrupted()) return interrupted_exit_code;

  std::optional<RayCapture> capture;
  if (!a.capture_dir.empty()) {
    if (std::filesystem::exists(a.capture_dir) && !std::filesystem::is_directory(a.capture_dir))
      throw InputError("--capture-rays " + a.capture_dir + ": exists and is not a folder");
    capture.emplace(a.capture_limit, s.seed);
    s.capture = &*capture;
  }
  Progress progress(!a.quiet);
  RenderOutput out = render(scene, bvh, s, [&](double f, uint64_t rays) { progress.update(f, rays); }, &interrupt.flag());
  progress.finish();
  const RenderStats& st = out.stats;
  const bool interrupted = interrupt.interrupted();
  if (st.spp_done == 0) {
    std::fprintf(stderr, "raystream: interrupted before the first samples were done; nothing written\n");
    return interrupted_exit_code;
  }
  if (st.env_default_white && !a.quiet)
    std::fprintf(stderr, "raystream: note: the scene has no light; lit by a uniform white environment\n");

  PartHeader part;
  part.scene = a.scene;
  part.mode = mode_name(s.mode);
  part.scene_hash = frame_hash(a.scene, a.camera, s, build.triangle_test);
  part.seed = s.seed;
  part.full_width = s.width;
  part.full_height = s.height;
  part.region = region;
  part.sample_begin = s.sample_begin;
  part.spp = st.spp_done;
  part.spp_requested = s.spp;
  part.interrupted = interrupted;
  part.render_seconds = st.render_seconds;
  if (!exr.empty()) write_exr(exr, out.film, part.to_meta(), a.half, ExrWindow{s.width, s.height, region.x0, region.y0});
  if (!png.empty()) write_png(png, out.film, a.tonemap == "clamp" ? Tonemap::clamp : Tonemap::aces, a.exposure);
  if (!a.stats_out.empty()) write_stats(a.stats_out, a, s, st, threads);
  if (capture) {
    nlohmann::json info = {{"scene", a.scene}, {"camera", a.camera}, {"width", s.width}, {"height", s.height},
                           {"spp", st.spp_done}, {"sample_begin", s.sample_begin}, {"max_depth", s.max_depth},
                           {"seed", s.seed}, {"mode", mode_name(s.mode)}, {"traversal", a.traversal},
                           {"kernel", kernel_name(render_traversal_kernel(s))}, {"triangle", a.triangle}, {"bvh", a.bvh},
                           {"isa", isa_name(active_isa())}, {"capture_limit", a.capture_limit}};
    if (s.region) info["region"] = {s.region->x0, s.region->y0, s.region->x1, s.region->y1};
    const uint64_t bytes = lab::write_capture(a.capture_dir, capture->finish(), info);
    if (!a.quiet) std::fprintf(stderr, "raystream: captured rays -> %s (%.1f MiB)\n", a.capture_dir.c_str(), double(bytes) / 1048576.0);
  }
  if (interrupted)
    std::fprintf(stderr, "raystream: interrupted: wrote %d of %d spp%s%s%s%s\n", st.spp_done, s.spp,
                 exr.empty() ? "" : " to ", exr.c_str(), png.empty() ? "" : (exr.empty() ? " to " : ", "), png.c_str());
  else if (!a.quiet) {
    const double mrays = st.render_seconds > 0 ? double(st.total_rays()) / st.render_seconds * 1e-6 : 0.0;
    std::fprintf(stderr, "raystream: %s %dx%d %d spp, mode %s: render %.2f s, %.2f Mray/s, total %.2f s -> %s%s%s\n",
                 a.scene.c_str(), region.width(), region.height(), st.spp_done, mode_name(s.mode), st.render_seconds,
                 mrays, total.seconds(), exr.c_str(), (!exr.empty() && !png.empty()) ? ", " : "", png.c_str());
  }
  return interrupted ? interrupted_exit_code : 0;
}

}  // namespace rs::cli
