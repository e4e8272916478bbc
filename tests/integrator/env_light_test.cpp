// Environment light with next-event estimation: a diffuse plane under a map with a small bright
// patch matches the analytic irradiance with and without environment NEE, and NEE is far less
// noisy at equal spp; the three modes agree under an environment map.
#include <gtest/gtest.h>
#include "integrator/film_compare.h"
#include "integrator/mode_variants.h"
#include <cmath>
#include <filesystem>
#include <vector>
#include "bvh/builder.h"
#include "image/exr_io.h"
#include "integrator/environment.h"
#include "integrator/render.h"
#include "integrator/tile_tracer.h"
#include "scenes/load_scene.h"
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

TEST(EnvironmentNee, AreaLightAndEnvironmentTogetherStayUnbiased) {
  // The plane scene plus a square light of half-size a at height h facing the plane: the light
  // replaces the sky (0.2) inside its solid angle, so the expected radiance is the
  // environment's plus rho * (le - 0.2) * F, F the form factor to the square (Howell C-11).
  const float a = 0.25f, h = 2.0f, le = 200.0f;  // the light gives about 40% of the radiance
  Scene sc = plane_scene();
  Material light;
  light.base_color = Vec3(0.0f);
  light.emission = Vec3(le);
  sc.materials.push_back(light);
  MeshBuilder mb(sc.mesh);
  mb.set_material(1);
  mb.quad({-a, h, -a}, {2 * a, 0, 0}, {0, 0, 2 * a});  // normal -y
  sc.finalize();
  const Bvh8 bvh = build_bvh8(sc.mesh);
  const std::vector<float> rgb = patch_map();
  const Environment env = Environment::from_pixels(map_w, map_h, rgb);
  const double x = a / h;
  const double f = 4.0 / (2.0 * pi) * 2.0 * (x / std::sqrt(1 + x * x) * std::atan(x / std::sqrt(1 + x * x)));
  const double expected = analytic_plane_radiance(rgb) + rho * (le - 0.2) * f;
  const ShadingData shading(sc, env.light());
  EXPECT_GT(shading.context().env.select_prob, 0.0f);
  EXPECT_LT(shading.context().env.select_prob, 1.0f);
  EXPECT_NEAR(mean_of(trace(sc, bvh, env, true, 8, 8, 128, 4)), expected, 0.02 * expected);
  // area-light NEE only (the environment found by BSDF sampling): same mean
  EXPECT_NEAR(mean_of(trace(sc, bvh, env, false, 8, 8, 2048, 5)), expected, 0.05 * expected);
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

using test::mismatch_fraction;

/// The patch map written as an EXR file (tinted so channels differ).
std::string write_patch_exr(const std::string& name) {
  Film f(map_w, map_h);
  f.rgb = patch_map();
  for (size_t i = 0; i < f.rgb.size(); i += 3) f.rgb[i + 2] *= 0.5f;
  const std::string path = ::testing::TempDir() + name;
  write_exr(path, f);
  return path;
}

TEST(EnvironmentNee, RenderWithAnExrMapMatchesAnalyticIrradiance) {
  Scene sc = plane_scene();
  const Bvh8 bvh = build_bvh8(sc.mesh);
  RenderSettings s;
  s.width = s.height = 8;
  s.spp = 64;
  s.max_depth = 1;
  s.env_map = write_patch_exr("rs_env_plane.exr");
  s.env_scale = 2.0f;
  const RenderOutput out = render(sc, bvh, s);
  std::filesystem::remove(s.env_map);
  EXPECT_FALSE(out.stats.env_default_white);
  // the red channel is the untinted map
  double red = 0;
  for (size_t i = 0; i < out.film.pixel_count(); ++i) red += out.film.rgb[3 * i];
  red /= double(out.film.pixel_count());
  const double expected = 2.0 * analytic_plane_radiance(patch_map());
  EXPECT_NEAR(red, expected, 0.02 * expected);
}

class EnvironmentNeeModes : public ::testing::TestWithParam<const char*> {};

TEST_P(EnvironmentNeeModes, AgreeWithSingleModeUnderAnEnvironmentMap) {
  // materials-16 has area lights too: light selection mixes the environment and the lights.
  RenderSettings base;
  base.width = 48;
  base.height = 32;
  base.spp = 4;
  base.seed = 5;
  base.env_scale = 0.05f;
  const RenderSettings v = test::mode_variant(base, GetParam());
  if (const std::string why = test::why_unavailable(GetParam(), v); !why.empty()) GTEST_SKIP() << why;
  const Scene sc = load_scene("builtin:materials-16");
  const Bvh8 bvh = build_bvh8(sc.mesh);
  base.env_map = write_patch_exr(std::string("rs_env_modes_") + GetParam() + ".exr");
  RenderSettings single = base;
  single.mode = RenderMode::single;
  const RenderOutput ref = render(sc, bvh, single);
  EXPECT_GT(ref.film.mean(), 0.0);
  RenderSettings s = v;
  s.env_map = base.env_map;
  const RenderOutput out = render(sc, bvh, s);
  EXPECT_LT(mismatch_fraction(ref.film, out.film, 2e-3), 0.01);
  std::filesystem::remove(base.env_map);
}

INSTANTIATE_TEST_SUITE_P(Variants, EnvironmentNeeModes, ::testing::Values("packet", "stream_single", "stream_no_regenerate"));

class UniformSkyModes : public ::testing::TestWithParam<const char*> {};

TEST_P(UniformSkyModes, AgreeWithSingleModeWithAreaLights) {
  // Light selection picks the sky or an area light per lane: the lanes that pick the sky
  // must not index the light table with their (negative) rescaled selection number.
  RenderSettings base;
  base.width = 48;
  base.height = 32;
  base.spp = 4;
  base.seed = 9;
  base.sky = Vec3(1.0f, 0.5f, 0.25f);
  const RenderSettings s = test::mode_variant(base, GetParam());
  if (const std::string why = test::why_unavailable(GetParam(), s); !why.empty()) GTEST_SKIP() << why;
  const Scene sc = load_scene("builtin:cornell");
  const Bvh8 bvh = build_bvh8(sc.mesh);
  base.mode = RenderMode::single;
  const RenderOutput ref = render(sc, bvh, base);
  const RenderOutput out = render(sc, bvh, s);
  EXPECT_LT(mismatch_fraction(ref.film, out.film, 2e-3), 0.01);
}

INSTANTIATE_TEST_SUITE_P(Variants, UniformSkyModes, ::testing::Values("packet", "stream_single"));

}  // namespace
}  // namespace rs
