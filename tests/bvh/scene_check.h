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

/// Number of triangles the mesh marks valid.
inline size_t valid_triangles(const TriangleMesh& m) {
  size_t valid = 0;
  for (uint8_t v : m.valid) valid += v;
  return valid;
}

/// The BVH built over m with cfg on `threads` worker threads.
inline Bvh8 build_on(int threads, const TriangleMesh& m, const BuildConfig& cfg = {}) {
  Bvh8 bvh;
  tbb::task_arena arena(threads);
  arena.execute([&] { bvh = build_bvh8(m, cfg); });
  return bvh;
}

/// a and b are byte-identical trees.
inline void expect_identical_trees(const Bvh8& a, const Bvh8& b, const std::string& name) {
  ASSERT_EQ(b.nodes.size(), a.nodes.size()) << name;
  ASSERT_EQ(b.blocks.size(), a.blocks.size()) << name;
  EXPECT_EQ(std::memcmp(b.nodes.data(), a.nodes.data(), a.node_bytes()), 0) << name;
  EXPECT_EQ(std::memcmp(b.blocks.data(), a.blocks.data(), a.block_bytes()), 0) << name;
}

/// validate() passes, every valid triangle is referenced once, the SAH cost (per block) is
/// below a median-split build's, and 1 and 2 threads give byte-identical trees.
inline void check_scene_bvh(const Scene& scene, bool check_threads) {
  const TriangleMesh& m = scene.mesh;
  const Bvh8 bvh = build_on(1, m);
  ASSERT_EQ(validate(bvh, m), "") << scene.name;
  Bvh8Stats s = compute_stats(bvh);
  EXPECT_EQ(s.triangles_referenced, valid_triangles(m)) << scene.name;
  BuildConfig median;
  median.median_split = true;
  Bvh8Stats med = compute_stats(build_bvh8(m, median));
  EXPECT_LT(s.sah_cost_blocks, med.sah_cost_blocks) << scene.name;
  if (!check_threads) return;
  expect_identical_trees(bvh, build_on(2, m), scene.name);
}

}  // namespace rs::test
