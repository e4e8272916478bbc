// `raystream info SCENE [--json]`: scene and BVH statistics.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <cstdio>
#include <nlohmann/json.hpp>
#include "bvh/builder.h"
#include "bvh/stats.h"
#include "cli/commands.h"
#include "core/timer.h"
#include "scenes/load_scene.h"
#include "shade/shading_data.h"
#include "simd/isa.h"

namespace rs::cli {

CLI::App* add_info(CLI::App& app, InfoArgs& a) {
  CLI::App* c = app.add_subcommand("info", "Print scene and BVH statistics");
  c->footer(
      "Examples:\n"
      "  raystream info builtin:cornell\n"
      "  raystream info ../shared/scenes/sponza-dabrovic/sponza-dabrovic.glb --json\n"
      "  raystream info scene.obj --bvh spatial   (the tree with spatial splits)");
  c->add_option("scene", a.scene, "Scene file (.gltf, .glb, .obj) or builtin:NAME")->required();
  c->add_flag("--json", a.json, "Print one JSON object instead of text");
  c->add_option("--threads", a.threads, "Threads for the BVH build (0 = all)")->check(CLI::Range(0, 1024));
  add_bvh_option(c, a.bvh);
  return c;
}

int run_info(const InfoArgs& a) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              a.threads > 0 ? size_t(a.threads) : tbb::this_task_arena::max_concurrency());
  Scene scene = load_scene(a.scene);
  for (const std::string& w : scene.warnings) std::fprintf(stderr, "raystream: warning: %s: %s\n", a.scene.c_str(), w.c_str());
  size_t valid = 0;
  for (uint8_t v : scene.mesh.valid) valid += v;

  Stopwatch sw;
  Bvh8 bvh = build_bvh8(scene.mesh, build_config("watertight", a.bvh));
  const double build_seconds = sw.seconds();
  const Bvh8Stats st = compute_stats(bvh);

  // Kinds of the material table (materials whose shaders run the same code: stream mode merges
  // their partial SIMD calls).
  const uint32_t shader_kinds = ShadingData(scene).context().kind_count;
  const Bbox3 b = scene.bounds();
  const Camera& cam = scene.camera;
  if (a.json) {
    nlohmann::json j;
    j["scene"] = a.scene;
    j["triangles"] = scene.mesh.triangle_count();
    j["valid_triangles"] = valid;
    j["materials"] = scene.used_material_count();
    j["material_table"] = scene.materials.size();
    j["shader_kinds"] = shader_kinds;
    j["lights"] = scene.lights.size();
    j["bounds"] = {{b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.hi.y, b.hi.z}};
    j["camera"] = {{"eye", {cam.eye.x, cam.eye.y, cam.eye.z}},
                   {"target", {cam.target.x, cam.target.y, cam.target.z}},
                   {"up", {cam.up.x, cam.up.y, cam.up.z}},
                   {"vfov", cam.vfov_deg},
                   {"from_file", scene.has_camera}};
    j["isa"] = isa_name(active_isa());
    j["warnings"] = scene.warnings;
    j["bvh"] = {{"build", a.bvh},                 {"triangles_referenced", st.triangles_referenced},
                {"build_seconds", build_seconds}, {"nodes", st.nodes},         {"leaves", st.leaves},
                {"max_depth", st.max_depth},      {"sah_cost", st.sah_cost},   {"bytes", st.bytes},
                {"node_bytes", st.node_bytes},    {"block_bytes", st.block_bytes},
                {"avg_leaf_fill", st.avg_leaf_fill}};
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("scene       %s\n", a.scene.c_str());
  std::printf("triangles   %zu (%zu valid)\n", scene.mesh.triangle_count(), valid);
  std::printf("materials   %zu used (%zu in the table, of %u shader kinds)\n", scene.used_material_count(),
              scene.materials.size(), shader_kinds);
  std::printf("lights      %zu emissive triangles\n", scene.lights.size());
  std::printf("bounds      (%g, %g, %g) - (%g, %g, %g)\n", b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z);
  std::printf("camera      eye (%g, %g, %g) target (%g, %g, %g) vfov %g%s\n", cam.eye.x, cam.eye.y, cam.eye.z,
              cam.target.x, cam.target.y, cam.target.z, cam.vfov_deg, scene.has_camera ? "" : " (from bounds)");
  std::printf("isa         %s\n", isa_name(active_isa()));
  std::printf("bvh build   %s splits, %.3f s, %.2f Mtris/s, %zu triangle references\n", a.bvh.c_str(), build_seconds,
              double(valid) / build_seconds * 1e-6, st.triangles_referenced);
  std::printf("bvh nodes   %zu inner, %zu leaves (avg fill %.2f triangles), max depth %d\n", st.nodes, st.leaves,
              st.avg_leaf_fill, st.max_depth);
  std::printf("bvh SAH     %.3f\n", st.sah_cost);
  std::printf("bvh memory  %zu bytes (nodes %zu, triangles %zu)\n", st.bytes, st.node_bytes, st.block_bytes);
  return 0;
}

}  // namespace rs::cli
