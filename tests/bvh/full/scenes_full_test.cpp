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
