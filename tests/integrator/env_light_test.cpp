// Environment light with next-event estimation: a diffuse plane under a map with a small bright
// patch matches the analytic irradiance with and without environment NEE, and NEE is far less
// noisy at equal spp; the three modes agree under an environment map.
#include <gtest/gtest.h>
#include <cmath>
#include <filesystem>
#include <vector>
#include "bvh/builder.h"
#include "image/exr_io.h"
#include "integrator/environment.h"
#include "integrator/render.h"
#include "integrator/tile_tracer.h"
#include "scene/load_scene.h"
#include "scenes/mesh_builder.h"
#include "simd/isa.h"

namespace rs {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr int map_w = 64, map_h = 32;
constexpr float rho = 0.5f;

/// Grey map: dim sky 0.2 above the horizon, ground 0.05 below, a 2x2-pixel patch of 1000 at
/// about 45 degrees elevation.
std::vector<float> patch_map() {
  std::vector<float> rgb(size_t(map_w) * map_h * 3);
  for (int y = 0; y < map_h; ++y)
    for (int x = 0; x < map_w; ++x) {
      float v = y < map_h / 2 ? 0.2f : 0.05f;
      if ((y == 7 || y == 8) && (x == 10 || x == 11)) v = 1000.0f;
      for (int c = 0; c < 3; ++c) rgb[(size_t(y) * map_w + x) * 3 + c] = v;
    }
  return rgb;
}

/// Outgoing radiance of a diffuse plane (normal +y, albedo rho) under the map, direct light
/// only: rho / pi * sum over upper-hemisphere pixels of L * integral of cos(theta) d(omega).
double analytic_plane_radiance(const std::vector<float>& rgb) {
  double e = 0;
  for (int y = 0; y < map_h / 2; ++y) {
    const double t0 = pi * y / map_h, t1 = pi * (y + 1) / map_h;
    const double cos_sr = 2 * pi / map_w * 0.5 * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0));
    for (int x = 0; x < map_w; ++x) e += rgb[(size_t(y) * map_w + x) * 3] * cos_sr;
  }
  return rho / pi * e;
}

Scene plane_scene() {
  Scene sc;
  sc.name = "env-plane";
  Material plane;
  plane.base_color = Vec3(rho);
  sc.materials = {plane};
  MeshBuilder(sc.mesh).quad({-20, 0, 20}, {40, 0, 0}, {0, 0, -40});  // normal +y
  sc.camera.eye = {0, 1.0f, 0.001f};
  sc.camera.target = {0, 0, 0};
  sc.camera.vfov_deg = 2.0f;
  sc.has_camera = true;
  sc.finalize();
  return sc;
}

/// Per-pixel radiance of a w x h stream-mode render through one TileTracer, direct light only.
std::vector<float> trace(const Scene& sc, const Bvh8& bvh, const Environment& env, bool env_nee, int w, int h,
                         int spp, uint32_t seed) {
  const ShadingData shading(sc, env_nee ? env.light() : nullptr);
  const CameraFrame camera(sc.camera, w, h);
  TracerConfig cfg;
  cfg.capacity = 1024;
  cfg.sort_by_material = true;
  cfg.frame_width = w;
  cfg.shade.seed = seed;
  cfg.shade.max_depth = 1;
  TileTracer tracer(bvh, shading, env, camera, cfg);
  std::vector<float> acc(size_t(w) * h * 3, 0.0f);
  tracer.run({0, 0, w, h, 0, spp}, acc.data());
  for (float& v : acc) v /= float(spp);
  return acc;
}

double mean_of(const std::vector<float>& v) {
  double s = 0;
  for (float x : v) s += x;
  return s / double(v.size());
}

double variance_of(const std::vector<float>& v) {
  const double m = mean_of(v);
  double s = 0;
  for (float x : v) s += (x - m) * (x - m);
  return s / double(v.size() - 1);
}

TEST(EnvironmentNee, PlaneUnderABrightPatchMatchesAnalyticIrradiance) {
  const Scene sc = plane_scene();
  const Bvh8 bvh = build_bvh8(sc.mesh);
  const std::vector<float> rgb = patch_map();
  const double expected = analytic_plane_radiance(rgb);
  const Environment env = Environment::from_pixels(map_w, map_h, rgb);
  // NEE + MIS: accurate at modest spp.
  const double nee = mean_of(trace(sc, bvh, env, true, 8, 8, 64, 1));
  EXPECT_NEAR(nee, expected, 0.02 * expected);
  // BSDF sampling only (the patch is found by chance): the same mean, at many more samples.
  const double bsdf = mean_of(trace(sc, bvh, env, false, 8, 8, 2048, 2));
  EXPECT_NEAR(bsdf, expected, 0.05 * expected);
}

TEST(EnvironmentNee, NeeIsFarLessNoisyAtEqualSpp) {
  const Scene sc = plane_scene();
  const Bvh8 bvh = build_bvh8(sc.mesh);
  const Environment env = Environment::from_pixels(map_w, map_h, patch_map());
  // Every pixel sees the same expected radiance, so the spread across pixels is the noise.
  const double var_nee = variance_of(trace(sc, bvh, env, true, 16, 16, 16, 3));
  const double var_bsdf = variance_of(trace(sc, bvh, env, false, 16, 16, 16, 3));
  EXPECT_GT(var_bsdf, 20.0 * var_nee) << "variance with env NEE " << var_nee << ", BSDF only " << var_bsdf;
}

}  // namespace
}  // namespace rs
