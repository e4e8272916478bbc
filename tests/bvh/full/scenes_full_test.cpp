// BVH invariants and thread-count independence on every shared scene and the large
// builtins (label full: several seconds).
#include <gtest/gtest.h>
#include "bvh/scene_check.h"

namespace rs {
namespace {

class Bvh8SharedScene : public testing::TestWithParam<const char*> {};

TEST_P(Bvh8SharedScene, IsValidAndThreadCountIndependent) {
  std::string path = test::shared_scene(GetParam());
  RS_NEED_SHARED_SCENE(path);
  test::check_scene_bvh(load_scene(path), true);
}

// Spatial splits on real scenes: validate() (every valid triangle referenced, every block's
// data its triangle's, clipped boxes containing their pieces), the growth limit, and 1 and 2
// threads byte-identical. (Their SAH cost counted in blocks is not always below the
// object-split tree's: modern-hall 5.41 vs 5.28.)
TEST_P(Bvh8SharedScene, SpatialSplitTreeIsValidAndThreadCountIndependent) {
  std::string path = test::shared_scene(GetParam());
  RS_NEED_SHARED_SCENE(path);
  const Scene scene = load_scene(path);
  const TriangleMesh& m = scene.mesh;
  BuildConfig cfg;
  cfg.spatial_splits = true;
  const Bvh8 one = test::build_on(1, m, cfg);
  ASSERT_EQ(validate(one, m), "");
  const size_t valid = test::valid_triangles(m);
  const Bvh8Stats s = compute_stats(one);
  EXPECT_GE(s.triangles_referenced, valid);
  EXPECT_LE(double(s.triangles_referenced), double(cfg.spatial_max_growth) * double(valid));
  test::expect_identical_trees(one, test::build_on(2, m, cfg), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Shared, Bvh8SharedScene,
                         testing::Values("breakfast-room", "cornell-box", "cylinder-engine", "living-room-grey-white",
                                         "macross-city-diorama", "modern-hall", "sponza-dabrovic", "stanford-bunny",
                                         "stanford-dragon", "wooden-staircase"),
                         [](const testing::TestParamInfo<const char*>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(Bvh8Builtins, DefaultAndMaterials100AreValid) {
  test::check_scene_bvh(load_scene("builtin:default"), true);
  test::check_scene_bvh(load_scene("builtin:materials-100"), true);
}

}  // namespace
}  // namespace rs
