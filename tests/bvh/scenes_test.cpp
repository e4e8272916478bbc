// BVH invariants on the builtins and the small shared scenes (the rest: full/).
#include <gtest/gtest.h>
#include "bvh/scene_check.h"

namespace rs {
namespace {

TEST(Bvh8Scenes, BuiltinCornellIsValid) { test::check_scene_bvh(load_scene("builtin:cornell"), true); }

TEST(Bvh8Scenes, SharedCornellBoxIsValid) {
  std::string path = test::shared_scene("cornell-box");
  RS_NEED_SHARED_SCENE(path);
  test::check_scene_bvh(load_scene(path), true);
}

TEST(Bvh8Scenes, SharedModernHallIsValid) {
  std::string path = test::shared_scene("modern-hall");
  RS_NEED_SHARED_SCENE(path);
  test::check_scene_bvh(load_scene(path), false);
}

}  // namespace
}  // namespace rs
