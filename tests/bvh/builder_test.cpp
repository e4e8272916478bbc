#include "bvh/builder.h"
#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <cstring>
#include "bvh/stats.h"
#include "bvh/validate.h"
#include "bvh/test_meshes.h"
#include "core/error.h"

namespace rs {
namespace {

Bvh8 build_with_threads(const TriangleMesh& m, int threads, const BuildConfig& cfg = {}) {
  Bvh8 bvh;
  tbb::task_arena arena(threads);
  arena.execute([&] { bvh = build_bvh8(m, cfg); });
  return bvh;
}

bool identical(const Bvh8& a, const Bvh8& b) {
  return a.nodes.size() == b.nodes.size() && a.blocks.size() == b.blocks.size() &&
         std::memcmp(a.nodes.data(), b.nodes.data(), a.node_bytes()) == 0 &&
         std::memcmp(a.blocks.data(), b.blocks.data(), a.block_bytes()) == 0;
}

size_t max_leaf_triangles(const Bvh8& bvh) {
  size_t worst = 0;
  for (const Bvh8Node& n : bvh.nodes)
    for (NodeRef r : n.child) {
      if (!is_leaf(r)) continue;
      size_t t = 0;
      for (uint32_t b = 0; b < leaf_block_count(r); ++b)
        for (uint32_t p : bvh.blocks[leaf_first_block(r) + b].prim) t += p != invalid_prim;
      worst = std::max(worst, t);
    }
  return worst;
}

TEST(Bvh8Builder, RandomSoupIsValid) {
  TriangleMesh m = test::random_soup(20000);
  Bvh8 bvh = build_bvh8(m);
  EXPECT_EQ(validate(bvh, m), "");
  Bvh8Stats s = compute_stats(bvh);
  EXPECT_EQ(s.triangles_referenced, 20000u);
  EXPECT_LE(max_leaf_triangles(bvh), size_t(BuildConfig{}.max_leaf_size));
  EXPECT_GT(s.avg_leaf_fill, 0.5);
}

TEST(Bvh8Builder, SharedVertexGridIsValid) {
  TriangleMesh m = test::grid(100);
  Bvh8 bvh = build_bvh8(m);
  EXPECT_EQ(validate(bvh, m), "");
  EXPECT_EQ(compute_stats(bvh).triangles_referenced, 20000u);
}

TEST(Bvh8Builder, EmptyMeshGivesRootWithEmptySlots) {
  TriangleMesh m;
  Bvh8 bvh = build_bvh8(m);
  ASSERT_EQ(bvh.nodes.size(), 1u);
  EXPECT_TRUE(bvh.blocks.empty());
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(bvh.nodes[0].child[i], bvh8_empty);
    EXPECT_TRUE(bvh.nodes[0].child_bounds(i).empty());
  }
  EXPECT_EQ(validate(bvh, m), "");
}

TEST(Bvh8Builder, AllInvalidTrianglesGiveEmptyRoot) {
  TriangleMesh m = test::random_soup(10);
  std::fill(m.valid.begin(), m.valid.end(), 0);
  Bvh8 bvh = build_bvh8(m);
  ASSERT_EQ(bvh.nodes.size(), 1u);
  EXPECT_EQ(bvh.nodes[0].child[0], bvh8_empty);
  EXPECT_EQ(validate(bvh, m), "");
}

TEST(Bvh8Builder, SingleTriangleIsOneLeafUnderTheRoot) {
  TriangleMesh m;
  test::add_triangle(m, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  Bvh8 bvh = build_bvh8(m);
  ASSERT_EQ(bvh.nodes.size(), 1u);
  ASSERT_EQ(bvh.blocks.size(), 1u);
  EXPECT_TRUE(is_leaf(bvh.nodes[0].child[0]));
  EXPECT_EQ(bvh.nodes[0].child[1], bvh8_empty);
  EXPECT_EQ(bvh.blocks[0].prim[0], 0u);
  EXPECT_EQ(bvh.blocks[0].prim[1], invalid_prim);
  EXPECT_EQ(validate(bvh, m), "");
  Bvh8Stats s = compute_stats(bvh);
  EXPECT_EQ(s.nodes, 1u);
  EXPECT_EQ(s.leaves, 1u);
  EXPECT_EQ(s.max_depth, 1);
  EXPECT_DOUBLE_EQ(s.avg_leaf_fill, 0.25);
  EXPECT_DOUBLE_EQ(s.sah_cost, 2.0);  // root node + one leaf with the root's box and 1 triangle
}

TEST(Bvh8Builder, SkipsInvalidTrianglesAndKeepsOriginalIndices) {
  TriangleMesh m = test::random_soup(1000);
  for (size_t i = 0; i < 1000; i += 3) m.valid[i] = 0;
  Bvh8 bvh = build_bvh8(m);
  EXPECT_EQ(validate(bvh, m), "");
  EXPECT_EQ(compute_stats(bvh).triangles_referenced, 1000u - 334u);
}

TEST(Bvh8Builder, ZeroAreaTrianglesAreValid) {
  TriangleMesh m;
  for (int i = 0; i < 500; ++i) {
    float x = float(i);
    test::add_triangle(m, {x, 0, 0}, {x, 0, 0}, {x, 0, 0});        // point
    test::add_triangle(m, {x, 1, 0}, {x + 1, 1, 0}, {x + 2, 1, 0});  // collinear
  }
  Bvh8 bvh = build_bvh8(m);
  EXPECT_EQ(validate(bvh, m), "");
  EXPECT_EQ(compute_stats(bvh).triangles_referenced, 1000u);
}

TEST(Bvh8Builder, CoincidentCentroidsFallBackToIndexSplits) {
  TriangleMesh m;
  for (int i = 0; i < 3000; ++i) test::add_triangle(m, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  BuildConfig cfg;
  cfg.max_leaf_size = 4;  // no SAH split exists: leaves are cut to this size by index
  Bvh8 bvh = build_bvh8(m, cfg);
  EXPECT_EQ(validate(bvh, m), "");
  EXPECT_LE(max_leaf_triangles(bvh), 4u);
  EXPECT_LE(compute_stats(bvh).max_depth, 8);  // halving by index: log8(750) + slack
}

TEST(Bvh8Builder, HugeAndTinyCoordinates) {
  for (float scale : {1e30f, 1e-30f, 1e-36f}) {
    TriangleMesh m = test::random_soup(5000, 7);
    for (Vec3& p : m.positions) p = p * scale;
    Bvh8 bvh = build_bvh8(m);
    EXPECT_EQ(validate(bvh, m), "") << "scale " << scale;
    Bvh8Stats s = compute_stats(bvh);
    EXPECT_TRUE(std::isfinite(s.sah_cost)) << "scale " << scale;
    // the tree must be as good as at unit scale (SAH is scale invariant)
    Bvh8Stats unit = compute_stats(build_bvh8(test::random_soup(5000, 7)));
    EXPECT_LT(s.sah_cost, unit.sah_cost * 1.2) << "scale " << scale;
  }
}

TEST(Bvh8Builder, ExponentiallySpacedTrianglesKeepDepthBounded) {
  TriangleMesh m;
  for (int i = 0; i < 120; ++i) {
    float x = std::ldexp(1.0f, i - 60);
    test::add_triangle(m, {x, 0, 0}, {x, 1e-3f, 0}, {x, 0, 1e-3f});
  }
  Bvh8 bvh = build_bvh8(m);
  EXPECT_EQ(validate(bvh, m), "");
}

TEST(Bvh8Builder, IdenticalForOneAndTwoThreads) {
  // large enough for parallel binning, parallel partition and spawned subtrees
  TriangleMesh m = test::random_soup(80000, 3);
  Bvh8 a = build_with_threads(m, 1), b = build_with_threads(m, 2);
  EXPECT_EQ(validate(a, m), "");
  EXPECT_TRUE(identical(a, b));
}

TEST(Bvh8Builder, SahCostBelowMedianSplit) {
  TriangleMesh m = test::random_soup(20000, 5, 1.0f, 0.05f);
  BuildConfig median;
  median.median_split = true;
  Bvh8 sah = build_bvh8(m), med = build_bvh8(m, median);
  EXPECT_EQ(validate(med, m), "");
  // Uniform soups are the median split's best case; it wins on the per-triangle metric with
  // twice the nodes and 2-3 triangles per block, so compare the per-block cost the kernels pay.
  double c_sah = compute_stats(sah).sah_cost_blocks, c_med = compute_stats(med).sah_cost_blocks;
  EXPECT_LT(c_sah, 0.9 * c_med);
}

TEST(Bvh8Builder, SahCostBelowMedianSplitOnClusteredScene) {
  // a dense cluster next to a few large sparse triangles: where median splits do badly
  TriangleMesh m = test::random_soup(10000, 9, 0.1f, 0.05f);
  TriangleMesh sparse = test::random_soup(200, 11, 10.0f, 0.01f);
  for (size_t t = 0; t < sparse.indices.size() / 3; ++t)
    test::add_triangle(m, sparse.vertex(t, 0), sparse.vertex(t, 1), sparse.vertex(t, 2));
  BuildConfig median;
  median.median_split = true;
  Bvh8Stats sah = compute_stats(build_bvh8(m)), med = compute_stats(build_bvh8(m, median));
  EXPECT_LT(sah.sah_cost, 0.9 * med.sah_cost);
  EXPECT_LT(sah.sah_cost_blocks, 0.9 * med.sah_cost_blocks);
}

TEST(Bvh8Builder, LeafSizeLimitsAreRespected) {
  TriangleMesh m = test::random_soup(5000, 2);
  for (int max_leaf : {1, 8, 16, 32}) {
    BuildConfig cfg;
    cfg.max_leaf_size = max_leaf;
    cfg.min_leaf_size = max_leaf;  // force full leaves where possible
    Bvh8 bvh = build_bvh8(m, cfg);
    EXPECT_EQ(validate(bvh, m), "") << max_leaf;
    EXPECT_LE(max_leaf_triangles(bvh), size_t(max_leaf));
  }
}

TEST(Bvh8Builder, FullSweepIsValidAndNotWorse) {
  TriangleMesh m = test::random_soup(20000, 4, 1.0f, 0.05f);
  BuildConfig sweep;
  sweep.full_sweep_small = true;
  sweep.sweep_threshold = 1024;
  Bvh8 a = build_bvh8(m), b = build_bvh8(m, sweep);
  EXPECT_EQ(validate(b, m), "");
  EXPECT_LT(compute_stats(b).sah_cost_blocks, compute_stats(a).sah_cost_blocks * 1.01);
}

TEST(Bvh8Builder, ChildOrderIsNearToFarPerOctant) {
  TriangleMesh m = test::random_soup(3000, 8);
  Bvh8 bvh = build_bvh8(m);
  for (const Bvh8Node& n : bvh.nodes)
    for (int o = 0; o < 8; ++o) {
      Vec3 d{(o & 1) ? -1.0f : 1.0f, (o & 2) ? -1.0f : 1.0f, (o & 4) ? -1.0f : 1.0f};
      float prev = -inf;
      for (int k = 0; k < 8; ++k) {
        int slot = (n.order[o] >> (4 * k)) & 15;
        if (n.child[slot] == bvh8_empty) break;
        float key = dot(n.child_bounds(slot).center(), d);
        EXPECT_GE(key, prev - 1e-6f);
        prev = key;
      }
    }
}

TEST(Bvh8Builder, RejectsBadConfig) {
  TriangleMesh m = test::random_soup(10);
  BuildConfig cfg;
  cfg.max_leaf_size = 33;
  EXPECT_THROW((void)build_bvh8(m, cfg), InputError);
  cfg.max_leaf_size = 0;
  EXPECT_THROW((void)build_bvh8(m, cfg), InputError);
}

}  // namespace
}  // namespace rs

namespace rs {
namespace {

/// Long thin diagonal triangles crossing a grid of small ones: where spatial splits pay.
TriangleMesh sliver_scene() {
  TriangleMesh m = test::random_soup(4000, 13, 1.0f, 0.01f);
  for (int i = 0; i < 200; ++i) {
    float y = i / 200.0f;
    test::add_triangle(m, {0, y, 0}, {1, y + 0.01f, 1}, {1, y, 1});
  }
  return m;
}

TEST(Bvh8SpatialSplits, TreeIsValidAndCoversSplitTriangles) {
  TriangleMesh m = sliver_scene();
  BuildConfig cfg;
  cfg.spatial_splits = true;
  Bvh8 bvh = build_bvh8(m, cfg);
  EXPECT_EQ(validate(bvh, m), "");
  Bvh8Stats s = compute_stats(bvh);
  EXPECT_GT(s.triangles_referenced, m.triangle_count());                    // some were split
  EXPECT_LE(s.triangles_referenced, size_t(1.5 * double(m.triangle_count())));  // growth limit
}

TEST(Bvh8SpatialSplits, LowerSahCostOnSlivers) {
  TriangleMesh m = sliver_scene();
  BuildConfig cfg;
  cfg.spatial_splits = true;
  double with = compute_stats(build_bvh8(m, cfg)).sah_cost_blocks, without = compute_stats(build_bvh8(m)).sah_cost_blocks;
  EXPECT_LT(with, without);
}

TEST(Bvh8SpatialSplits, IdenticalForOneAndTwoThreads) {
  TriangleMesh m = test::random_soup(30000, 17, 1.0f, 0.05f);  // spawns tasks, bins in parallel
  BuildConfig cfg;
  cfg.spatial_splits = true;
  Bvh8 a = build_with_threads(m, 1, cfg), b = build_with_threads(m, 2, cfg);
  EXPECT_EQ(validate(a, m), "");
  EXPECT_TRUE(identical(a, b));
}

TEST(Bvh8SpatialSplits, NoGrowthBudgetMeansNoDuplicates) {
  TriangleMesh m = sliver_scene();
  BuildConfig cfg;
  cfg.spatial_splits = true;
  cfg.spatial_max_growth = 1.0f;
  Bvh8 bvh = build_bvh8(m, cfg);
  EXPECT_EQ(validate(bvh, m), "");
  EXPECT_EQ(compute_stats(bvh).triangles_referenced, m.triangle_count());
}

}  // namespace
}  // namespace rs
