// Per-ray cost counters (RayCost, TraversalStats::per_ray) of every kernel, checked exactly on a
// hand-built BVH whose visits are known by construction: a root over 8 inner nodes over 8
// leaves each, 64 unit cells along +x; rays down the x axis cross every box and, in the miss
// scene, no triangle (4 corner triangles per cell), so each ray visits everything.
#include <gtest/gtest.h>
#include <numeric>
#include <vector>
#include "bvh/node_order.h"
#include "bvh/tri_block.h"
#include "support/isa_variants.h"
#include "traverse/oracle_compare.h"

namespace rs {
namespace {

constexpr int cells = 64;
constexpr int tris_per_cell = 4;

Bbox3 cell_box(float x0, float x1) {
  Bbox3 b;
  b.lo = {x0, -1.0f, -1.0f};
  b.hi = {x1, 1.0f, 1.0f};
  return b;
}

/// The grid BVH. `hit_last`: the last cell's first triangle covers the axis (the only hit).
Bvh8 grid_bvh(TriangleTest test, bool hit_last) {
  Bvh8 bvh;
  bvh.triangle_test = test;
  bvh.nodes.resize(9);
  bvh.blocks.resize(cells);
  for (Bvh8Node& n : bvh.nodes) n = empty_bvh8_node();
  for (int g = 0; g < 8; ++g) {
    set_child(bvh.nodes[0], g, make_inner_ref(uint32_t(1 + g)), cell_box(8.0f * g, 8.0f * (g + 1)));
    for (int l = 0; l < 8; ++l) {
      const int i = 8 * g + l;
      const float x = float(i) + 0.5f;
      TriBlock4& b = bvh.blocks[size_t(i)];
      b = TriBlock4{};
      for (int j = 0; j < tris_per_cell; ++j) {
        const float sy = (j & 1) ? -1.0f : 1.0f, sz = (j & 2) ? -1.0f : 1.0f;
        if (hit_last && i == cells - 1 && j == 0)
          write_triangle(b, j, {x, -0.9f, -0.9f}, {x, 0.9f, -0.9f}, {x, 0.0f, 0.9f}, test);
        else
          write_triangle(b, j, {x, sy, sz}, {x, 0.5f * sy, sz}, {x, sy, 0.5f * sz}, test);
        b.prim[j] = uint32_t(i * tris_per_cell + j);
      }
      set_child(bvh.nodes[size_t(1 + g)], l, make_leaf_ref(uint32_t(i), 1), cell_box(float(i), float(i + 1)));
    }
  }
  for (Bvh8Node& n : bvh.nodes) compute_child_order(n);
  bvh.bounds = cell_box(0.0f, float(cells));
  bvh.reach = float(cells);
  return bvh;
}

/// n rays along +x (tiny y, z components: no exact slab form) near the axis.
struct AxisRays {
  std::vector<float> ox, oy, oz, dx, dy, dz, tn, tf;
  explicit AxisRays(size_t n) {
    for (size_t i = 0; i < n; ++i) {
      ox.push_back(-1.0f);
      oy.push_back(0.01f * float(i % 16) / 16.0f - 0.005f);
      oz.push_back(0.01f * float(i / 16 % 16) / 16.0f - 0.005f);
      dx.push_back(1.0f);
      dy.push_back(1e-6f);
      dz.push_back(2e-6f);
      tn.push_back(0.0f);
      tf.push_back(inf);
    }
  }
  RaySoA view() const { return {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tn.data(), tf.data()}; }
};

/// What a ray crossing every box costs with kernel k: 1 + 8 inner nodes of 8 boxes, 64 leaves of
/// 4 triangles. The single-ray kernel enters its nearest child without a push (7 pushes per
/// node); the scalar, packet and stream kernels push all 8 and pop each (and the start entry).
RayCost expected_cost(const test::KernelVariant& v) {
  const bool descends = v.kernel == Kernel::single && v.isa != Isa::scalar;
  const uint32_t pushes = descends ? 9 * 7 : 9 * 8;
  return RayCost{9, 72, cells, cells * tris_per_cell, pushes, pushes + 1};
}

class RayCostTest : public ::testing::TestWithParam<test::KernelVariant> {
 protected:
  void SetUp() override {
    const test::KernelVariant& v = GetParam();
    if (const std::string why = test::isa_skip_reason(v.isa); !why.empty()) GTEST_SKIP() << why;
    if (!kernel_available(v.kernel, v.isa)) GTEST_SKIP() << v.name << " not run: not available on this CPU";
  }
};

TEST_P(RayCostTest, ClosestHitCountsAreKnownByConstruction) {
  const test::KernelVariant& v = GetParam();
  for (const bool hit_last : {false, true}) {
    const Bvh8 bvh = grid_bvh(v.triangle, hit_last);
    const size_t n = 256;
    const AxisRays rays(n);
    std::vector<float> t(n), u(n), w(n);
    std::vector<uint32_t> prim(n);
    std::vector<RayCost> cost(n);
    TraversalStats st;
    st.per_ray = cost.data();
    v.intersect(bvh, rays.view(), nullptr, n, HitSoA{t.data(), u.data(), w.data(), prim.data()}, &st);
    const RayCost want = expected_cost(v);
    for (size_t i = 0; i < n; ++i) {
      ASSERT_EQ(prim[i], hit_last ? uint32_t((cells - 1) * tris_per_cell) : invalid_prim) << "ray " << i;
      ASSERT_EQ(cost[i], want) << v.name << " ray " << i << ": nodes " << cost[i].nodes << " boxes " << cost[i].boxes
                               << " leaves " << cost[i].leaves << " tris " << cost[i].tris << " pushes "
                               << cost[i].pushes << " pops " << cost[i].pops;
    }
    EXPECT_EQ(st.rays, n);
    EXPECT_EQ(st.node_visits, 9 * n);
    EXPECT_EQ(st.box_tests, 72 * n);
    EXPECT_EQ(st.leaf_visits, uint64_t(cells) * n);
    EXPECT_EQ(st.tri_tests, uint64_t(cells * tris_per_cell) * n);
    EXPECT_EQ(st.stack_pushes, uint64_t(want.pushes) * n);
    EXPECT_EQ(st.stack_pops, uint64_t(want.pops) * n);
  }
}

TEST_P(RayCostTest, AnyHitMissesVisitEverything) {
  const test::KernelVariant& v = GetParam();
  const Bvh8 bvh = grid_bvh(v.triangle, false);
  const size_t n = 256;
  const AxisRays rays(n);
  // every other ray through an id list: costs land at the caller's ids
  std::vector<uint32_t> ids;
  for (uint32_t i = 0; i < n; i += 2) ids.push_back(i);
  std::vector<uint8_t> occ(n, 7);
  std::vector<RayCost> cost(n);
  TraversalStats st;
  st.per_ray = cost.data();
  v.occluded(bvh, rays.view(), ids.data(), ids.size(), occ.data(), &st);
  for (size_t i = 0; i < n; ++i) {
    if (i % 2) {
      ASSERT_EQ(cost[i], RayCost{}) << "ray " << i << " was not traced";
      continue;
    }
    ASSERT_EQ(occ[i], 0) << "ray " << i;
    ASSERT_EQ(cost[i], expected_cost(v)) << v.name << " ray " << i << ": nodes " << cost[i].nodes << " boxes "
                                         << cost[i].boxes << " leaves " << cost[i].leaves << " tris " << cost[i].tris
                                         << " pushes " << cost[i].pushes << " pops " << cost[i].pops;
  }
}

// One ray alone: packet and stream kernels hand it to the single-ray kernel (their fallback for
// small groups), whose stack traffic is then added to theirs: packet and DRST pop the root entry
// and give the whole tree to the single-ray kernel; ORST visits the root itself and gives each
// of the 8 inner children (popped, then popped again as the single-ray kernel's start entry).
TEST_P(RayCostTest, LoneRayCountsTheSingleRayFallback) {
  const test::KernelVariant& v = GetParam();
  const Bvh8 bvh = grid_bvh(v.triangle, false);
  const AxisRays rays(1);
  std::vector<float> t(1), u(1), w(1);
  std::vector<uint32_t> prim(1);
  RayCost cost;
  TraversalStats st;
  st.per_ray = &cost;
  v.intersect(bvh, rays.view(), nullptr, 1, HitSoA{t.data(), u.data(), w.data(), prim.data()}, &st);
  uint32_t pushes = 63, pops = 64;  // the single-ray kernel alone
  if (v.isa == Isa::scalar) pushes = 72, pops = 73;
  else if (v.kernel == Kernel::packet8 || v.kernel == Kernel::packet16 || v.kernel == Kernel::drst) pops = 65;
  else if (v.kernel == Kernel::orst) pushes = 8 + 8 * 7, pops = 1 + 8 * (1 + 8);
  EXPECT_EQ(cost, (RayCost{9, 72, cells, cells * tris_per_cell, pushes, pops}))
      << v.name << ": nodes " << cost.nodes << " boxes " << cost.boxes << " leaves " << cost.leaves << " tris " << cost.tris
      << " pushes " << cost.pushes << " pops " << cost.pops;
}

INSTANTIATE_TEST_SUITE_P(AllKernels, RayCostTest, ::testing::ValuesIn(test::all_kernel_variants()),
                         [](const auto& info) {
                           std::string s = info.param.name;
                           for (char& c : s) if (c == '-') c = '_';
                           return s;
                         });

}  // namespace
}  // namespace rs
