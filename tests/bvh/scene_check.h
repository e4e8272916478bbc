// Shared checks of a BVH8 built over a loaded scene (unit and full scene tests).
#pragma once
#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <cstring>
#include <filesystem>
#include <string>
#include "bvh/builder.h"
#include "bvh/stats.h"
#include "bvh/validate.h"
#include "scenes/load_scene.h"
#include "support/shared_scenes.h"

namespace rs::test {

/// Path of a shared scene's .glb (check it with RS_NEED_SHARED_SCENE).
inline std::string shared_scene(const std::string& name) { return shared_scene_path(name); }

/// validate() passes, every valid triangle is referenced once, the SAH cost (per block) is
/// below a median-split build's, and 1 and 2 threads give byte-identical trees.
inline void check_scene_bvh(const Scene& scene, bool check_threads) {
  const TriangleMesh& m = scene.mesh;
  Bvh8 bvh;
  tbb::task_arena one(1);
  one.execute([&] { bvh = build_bvh8(m); });
  ASSERT_EQ(validate(bvh, m), "") << scene.name;
  size_t valid = 0;
  for (uint8_t v : m.valid) valid += v;
  Bvh8Stats s = compute_stats(bvh);
  EXPECT_EQ(s.triangles_referenced, valid) << scene.name;
  BuildConfig median;
  median.median_split = true;
  Bvh8Stats med = compute_stats(build_bvh8(m, median));
  EXPECT_LT(s.sah_cost_blocks, med.sah_cost_blocks) << scene.name;
  if (!check_threads) return;
  Bvh8 two;
  tbb::task_arena arena2(2);
  arena2.execute([&] { two = build_bvh8(m); });
  ASSERT_EQ(two.nodes.size(), bvh.nodes.size()) << scene.name;
  ASSERT_EQ(two.blocks.size(), bvh.blocks.size()) << scene.name;
  EXPECT_EQ(std::memcmp(two.nodes.data(), bvh.nodes.data(), bvh.node_bytes()), 0) << scene.name;
  EXPECT_EQ(std::memcmp(two.blocks.data(), bvh.blocks.data(), bvh.block_bytes()), 0) << scene.name;
}

}  // namespace rs::test
