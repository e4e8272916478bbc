// A closed, lossless smooth glass sphere under the uniform white sky is invisible: every pixel
// is 1 once paths are long enough for the light trapped near the critical angle to leave.
// raystream scales radiance by 1/eta^2 entering glass and eta^2 leaving it, so this holds only
// if every path that enters also leaves through a refraction; a crack in the mesh or a
// mis-sided ray origin breaks the balance (README.md: the first reference spheres had open
// poles and came out 0.3 % dark here, while Cycles, which does not scale, stayed at 1).
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include "noise_compare.h"
#include "reference_util.h"
#include "scenes/mesh_builder.h"

namespace rs::test {
namespace {

class GlassFurnace : public ::testing::TestWithParam<RenderMode> {};

TEST_P(GlassFurnace, ClosedSmoothGlassIsInvisible) {
  const RenderMode mode = GetParam();
  if (!mode_runs_here(mode)) GTEST_SKIP() << mode_name(mode) << " mode needs AVX2; glass furnace not run";
  Scene sc;
  sc.name = "glass-furnace";
  Material glass;
  glass.name = "glass";
  glass.type = MaterialType::dielectric;
  glass.roughness = 0.0f;
  glass.ior = 1.5f;
  glass.base_color = Vec3(1.0f);
  sc.materials.push_back(glass);
  MeshBuilder(sc.mesh).sphere(Frame{}, 1.0f, 64, 32);
  sc.mesh.normals.clear();  // flat facets: interpolated normals would not conserve energy
  sc.camera.eye = {0, 0, 4};
  sc.camera.target = {0, 0, 0};
  sc.camera.vfov_deg = 35;
  sc.has_camera = true;
  sc.finalize();
  const LoadedScene l(std::move(sc));
  RenderSettings s;
  s.width = s.height = 256;  // 1024 blocks
  s.spp = 2 * spp_scale();
  s.max_depth = 512;  // the 64-bounce cut loses 0.3 % of this image (the same in Cycles), 512 about 1e-4
  s.mode = mode;
  const std::vector<Film> t = render_seeds(l, s);
  Film one(256, 256);
  for (float& v : one.rgb) v = 1.0f;
  const ImageComparison c = compare_within_noise(pointers(t), {&one});
  std::printf("glass furnace, %s mode, %d spp x %d seeds, depth %d\n%s\n", mode_name(mode), s.spp, test_seeds,
              s.max_depth, c.describe().c_str());
  EXPECT_LT(std::fabs(c.relative(0)), 0.001);
  EXPECT_LT(std::fabs(c.relative(0)) / c.relative_sigma(0), 4.0) << "the mean is off by more than its noise";
  EXPECT_LE(c.beyond_fraction(), 0.01);
}

INSTANTIATE_TEST_SUITE_P(Modes, GlassFurnace,
                         ::testing::Values(RenderMode::single, RenderMode::packet, RenderMode::stream),
                         [](const ::testing::TestParamInfo<RenderMode>& i) { return std::string(mode_name(i.param)); });

}  // namespace
}  // namespace rs::test
