// API behaviour of the traversal entry points on small hand-made scenes.
#include <gtest/gtest.h>
#include <cstdlib>
#include "bvh/builder.h"
#include "core/error.h"
#include "traverse/kernel_table.h"
#include "traverse/oracle_compare.h"
#include "traverse/ray_sets.h"
#include "traverse/traverse.h"

namespace rs {
namespace {

TriangleMesh one_triangle() {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2};
  m.material = {0};
  m.valid = {1};
  return m;
}

std::vector<Isa> isas() {
  std::vector<Isa> out;
  for (Isa i : {Isa::scalar, Isa::avx2, Isa::avx512})
    if (cpu_supports(i)) out.push_back(i);
  return out;
}

TEST(Traverse, SingleTriangleHitGivesTAndEmbreeBarycentrics) {
  const Bvh8 bvh = build_bvh8(one_triangle());
  for (Isa isa : isas()) {
    Ray r{{0.25f, 0.5f, 2.0f}, 0.0f, {0, 0, -1}, inf};
    Hit h = intersect1(isa, bvh, r);
    ASSERT_TRUE(h.hit()) << isa_name(isa);
    EXPECT_EQ(h.prim, 0u);
    EXPECT_FLOAT_EQ(h.t, 2.0f);
    EXPECT_FLOAT_EQ(h.u, 0.25f);  // weight of vertex 1
    EXPECT_FLOAT_EQ(h.v, 0.5f);   // weight of vertex 2
    EXPECT_TRUE(occluded1(isa, bvh, r));
  }
}

TEST(Traverse, HitCountsOnlyWithinTnearTfarInclusive) {
  const Bvh8 bvh = build_bvh8(one_triangle());
  for (Isa isa : isas()) {
    Ray r{{0.25f, 0.25f, 2.0f}, 0.0f, {0, 0, -1}, 2.0f};
    EXPECT_TRUE(intersect1(isa, bvh, r).hit()) << "t == tfar counts";
    r.tnear = 2.0f;
    r.tfar = inf;
    EXPECT_TRUE(intersect1(isa, bvh, r).hit()) << "t == tnear counts";
    r.tnear = 2.001f;
    EXPECT_FALSE(intersect1(isa, bvh, r).hit());
    EXPECT_FALSE(occluded1(isa, bvh, r));
    r.tnear = 0.0f;
    r.tfar = 1.999f;
    EXPECT_FALSE(intersect1(isa, bvh, r).hit());
    EXPECT_FALSE(occluded1(isa, bvh, r));
  }
}

TEST(Traverse, MissReportsInfAndInvalidPrim) {
  const Bvh8 bvh = build_bvh8(one_triangle());
  for (Isa isa : isas()) {
    Hit h = intersect1(isa, bvh, Ray{{2, 2, 2}, 0.0f, {0, 0, -1}, inf});
    EXPECT_EQ(h.prim, invalid_prim);
    EXPECT_EQ(h.t, inf);
    EXPECT_EQ(h.u, 0.0f);
    EXPECT_EQ(h.v, 0.0f);
  }
}

TEST(Traverse, AxisAlignedRayThroughSharedEdgeHitsOnce) {
  // two triangles sharing the diagonal of the unit square; the ray hits the diagonal exactly
  TriangleMesh m = test::closed_box(1, {0, 0, 0}, {1, 1, 1});
  const Bvh8 bvh = build_bvh8(m);
  for (Isa isa : isas()) {
    for (float s : {0.0f, 0.25f, 0.5f, 1.0f}) {
      Ray r{{s, s, -1.0f}, 0.0f, {0, 0, 1}, inf};
      Hit h = intersect1(isa, bvh, r);
      ASSERT_TRUE(h.hit()) << isa_name(isa) << " s=" << s;
      EXPECT_FLOAT_EQ(h.t, 1.0f);
    }
  }
}

TEST(Traverse, StreamWritesResultsAtRayIds) {
  const TriangleMesh m = test::closed_sphere(16, 8);
  const Bvh8 bvh = build_bvh8(m);
  test::RayBatch rb;
  for (int i = 0; i < 37; ++i)  // not a multiple of 8 or 16: tail lanes
    rb.rays.push_back(Ray{{0.03f * float(i) - 0.5f, 0.1f, 5.0f}, 0.0f, {0, 0, -1}, i % 5 == 0 ? 1.0f : inf});
  rb.finish();
  std::vector<uint32_t> ids;
  for (uint32_t i = 0; i < 37; i += 2) ids.push_back(36 - i);  // every other ray, reversed
  for (const test::KernelVariant& kv : test::kernel_variants()) {
    test::HitBatch hb(rb.size());
    std::fill(hb.prim.begin(), hb.prim.end(), 12345u);
    std::vector<uint8_t> occ(rb.size(), 7);
    intersect_stream(kv.kernel, kv.isa, bvh, rb.soa(), ids.data(), ids.size(), hb.soa());
    occluded_stream(kv.kernel, kv.isa, bvh, rb.soa(), ids.data(), ids.size(), occ.data());
    for (uint32_t i = 0; i < 37; ++i) {
      const bool traced = (36 - i) % 2 == 0;
      if (!traced) {
        EXPECT_EQ(hb.prim[i], 12345u) << kv.name << " ray " << i << " was not in ids";
        EXPECT_EQ(occ[i], 7) << kv.name;
        continue;
      }
      const Hit ref = intersect1(Isa::scalar, bvh, rb.rays[i]);
      EXPECT_EQ(hb.prim[i], ref.prim) << kv.name << " ray " << i;
      EXPECT_EQ(occ[i], ref.hit() ? 1 : 0) << kv.name << " ray " << i;
      if (ref.hit()) {
        EXPECT_NEAR(hb.t[i], ref.t, 1e-5f * ref.t) << kv.name;
      }
    }
  }
}

TEST(Traverse, StatsCountRaysNodesAndTriangles) {
  const Bvh8 bvh = build_bvh8(test::closed_sphere(64, 32));
  test::RayBatch rb;
  rb.rays = test::camera_rays(test::bounds_camera(test::mesh_bounds(test::closed_sphere(64, 32))), 256, 1);
  rb.finish();
  for (const test::KernelVariant& kv : test::kernel_variants()) {
    TraversalStats st;
    test::HitBatch hb(rb.size());
    intersect_stream(kv.kernel, kv.isa, bvh, rb.soa(), nullptr, rb.size(), hb.soa(), &st);
    EXPECT_EQ(st.rays, 256u) << kv.name;
    EXPECT_GE(st.nodes_per_ray(), 1.0) << kv.name;
    EXPECT_GT(st.tris_per_ray(), 0.0) << kv.name;
    EXPECT_GT(st.leaves_per_ray(), 0.0) << kv.name;
  }
}

TEST(Traverse, KernelsWithoutScalarVersionAreRefusedOnScalar) {
  const Bvh8 bvh = build_bvh8(one_triangle());
  test::RayBatch rb;
  rb.rays.push_back(Ray{{0.2f, 0.2f, 1}, 0, {0, 0, -1}, inf});
  rb.finish();
  test::HitBatch hb(1);
  EXPECT_THROW(intersect_stream(Kernel::drst, Isa::scalar, bvh, rb.soa(), nullptr, 1, hb.soa()), InputError);
  EXPECT_THROW(intersect_stream(Kernel::orst, Isa::scalar, bvh, rb.soa(), nullptr, 1, hb.soa()), InputError);
  uint8_t o = 0;
  EXPECT_THROW(occluded_stream(Kernel::drst, Isa::scalar, bvh, rb.soa(), nullptr, 1, &o), InputError);
  EXPECT_THROW(intersect_stream(Kernel::packet8, Isa::scalar, bvh, rb.soa(), nullptr, 1, hb.soa()), InputError);
}

TEST(Traverse, KernelNamesRoundTrip) {
  for (int k = 0; k < kernel_count; ++k) EXPECT_EQ(parse_kernel(kernel_name(Kernel(k))), Kernel(k));
  EXPECT_THROW(parse_kernel("packet4"), InputError);
}

TEST(Traverse, EmptyMeshAlwaysMisses) {
  TriangleMesh m = one_triangle();
  m.valid[0] = 0;
  const Bvh8 bvh = build_bvh8(m);
  for (Isa isa : isas()) {
    EXPECT_FALSE(intersect1(isa, bvh, Ray{{0.2f, 0.2f, 1}, 0, {0, 0, -1}, inf}).hit());
    EXPECT_FALSE(occluded1(isa, bvh, Ray{{0.2f, 0.2f, 1}, 0, {0, 0, -1}, inf}));
  }
}

// A direction component of 0 must still cull boxes on that axis (origin outside the slab):
// the fma slab form once ignored such an axis, so axis-aligned rays entered every box along
// their line (4548 nodes per ray here, against 8.4 for the scalar kernel).
TEST(Traverse, AxisAlignedRaysCullOnTheirZeroAxes) {
  const TriangleMesh m = test::closed_sphere(256, 128);
  const Bvh8 bvh = build_bvh8(m);
  test::RayBatch rb;
  test::TestRng rng(5);
  for (int i = 0; i < 512; ++i) {
    // from just inside the top, down through the whole sphere
    const Vec3 o{rng.uniform() * 0.1f - 0.05f, rng.uniform() * 0.1f - 0.05f, 0.99f};
    rb.rays.push_back(Ray{o, 1e-6f, Vec3{0.0f, 0.0f, -1.0f}, inf});
  }
  rb.finish();
  TraversalStats ref;
  for (const Ray& r : rb.rays) (void)intersect1(Isa::scalar, bvh, r, &ref);
  for (const test::KernelVariant& kv : test::kernel_variants()) {
    TraversalStats st;
    test::HitBatch hb(rb.size());
    intersect_stream(kv.kernel, kv.isa, bvh, rb.soa(), nullptr, rb.size(), hb.soa(), &st);
    EXPECT_LT(st.nodes_per_ray(), 3.0 * ref.nodes_per_ray() + 4.0) << kv.name;
    TraversalStats so;
    std::vector<uint8_t> occ(rb.size());
    occluded_stream(kv.kernel, kv.isa, bvh, rb.soa(), nullptr, rb.size(), occ.data(), &so);
    EXPECT_LT(so.nodes_per_ray(), 3.0 * ref.nodes_per_ray() + 4.0) << kv.name;
  }
}

// Nearly collinear ("cap") triangles: the angle at one corner is near 180 degrees, so no corner
// gives a well-conditioned float cross product, and t from a float normal was off by up to
// 2.3e-5 relative on macross-city-diorama (1e-5 allowed). Such lanes redo the plane in double.
TEST(Traverse, NearlyCollinearTrianglesGiveAccurateT) {
  TriangleMesh m;
  test::TestRng rng(11);
  test::RayBatch rb;
  std::vector<double> exact;
  for (int k = 0; k < 64; ++k) {
    // a, b along a random direction, c above the middle of ab at height h = 1e-4 .. 1e-3
    const Vec3 base{3.0f * float(k % 8) + 0.3f * rng.uniform(), 3.0f * float(k / 8) + 0.7f, 0.1f * rng.uniform()};
    const Vec3 e = rng.unit_vector(), up = normalize(cross(e, rng.unit_vector()));
    const float h = 1e-4f + 9e-4f * rng.uniform();
    const Vec3 a = base - e * 0.5f, b = base + e * 0.5f, c = base + e * (0.2f * rng.uniform()) + up * h;
    const uint32_t v0 = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {a, b, c});
    m.indices.insert(m.indices.end(), {v0, v0 + 1, v0 + 2});
    m.material.push_back(0);
    m.valid.push_back(1);
    // the plane of the float vertices, in double
    const double da[3] = {a.x, a.y, a.z}, ab[3] = {double(b.x) - a.x, double(b.y) - a.y, double(b.z) - a.z},
                 ac[3] = {double(c.x) - a.x, double(c.y) - a.y, double(c.z) - a.z};
    const double n[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
    for (int j = 0; j < 64; ++j) {
      // aim well inside the sliver, from 0.02 .. 0.1 away, at least 70 degrees from grazing
      const float u = 0.2f + 0.3f * rng.uniform(), v = 0.2f + 0.3f * rng.uniform();
      const Vec3 target = a + (b - a) * u + (c - a) * (v * (1.0f - u));
      const Vec3 side = rng.unit_vector();
      const Vec3 o = target + (normalize(cross(e, up)) + side * 0.3f) * (0.02f + 0.08f * rng.uniform());
      const Vec3 d = normalize(target - o);
      rb.rays.push_back(Ray{o, 0.0f, d, inf});
      const double num = n[0] * (da[0] - o.x) + n[1] * (da[1] - o.y) + n[2] * (da[2] - o.z);
      exact.push_back(num / (n[0] * d.x + n[1] * d.y + n[2] * d.z));
    }
  }
  rb.finish();
  const Bvh8 bvh = build_bvh8(m);
  for (const test::KernelVariant& kv : test::kernel_variants()) {
    test::HitBatch hb(rb.size());
    intersect_stream(kv.kernel, kv.isa, bvh, rb.soa(), nullptr, rb.size(), hb.soa(), nullptr);
    int bad = 0, missed = 0;
    double worst = 0.0;
    for (size_t i = 0; i < rb.size(); ++i) {
      // a sliver only 1e-5 .. 1e-4 high at the target: rounding may put a few rays beside it
      if (hb.prim[i] == invalid_prim) {
        ++missed;
        continue;
      }
      ASSERT_EQ(hb.prim[i], uint32_t(i / 64)) << kv.name << " ray " << i;
      const double rel = std::abs(hb.t[i] - exact[i]) / exact[i];
      worst = std::max(worst, rel);
      bad += rel > 1e-6;
    }
    EXPECT_EQ(bad, 0) << kv.name << ": worst relative t error " << worst;
    EXPECT_LT(missed, int(rb.size() / 100)) << kv.name;
  }
}

// Grazing rays (|cos(n, d)| 1e-5 .. 1e-3): the float dot products of the plane distance lose
// up to eps / cos relative (packet16 put a ray 1.2e-3 short, and so inside a tight tfar, on
// builtin:cornell at 1M rays); such lanes redo the plane in double from the exact inputs.
TEST(Traverse, GrazingRaysGiveAccurateT) {
  TriangleMesh m;
  test::TestRng rng(12);
  test::RayBatch rb;
  std::vector<double> exact;
  for (int k = 0; k < 32; ++k) {
    const Vec3 base{1000.0f * float(k) + 265.3f * rng.uniform(), 330.7f * rng.uniform(), 296.1f * rng.uniform()};
    const Vec3 a = base, b = base + rng.unit_vector() * 300.0f, c = base + rng.unit_vector() * 300.0f;
    const uint32_t v0 = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {a, b, c});
    m.indices.insert(m.indices.end(), {v0, v0 + 1, v0 + 2});
    m.material.push_back(0);
    m.valid.push_back(1);
    const double da[3] = {a.x, a.y, a.z}, ab[3] = {double(b.x) - a.x, double(b.y) - a.y, double(b.z) - a.z},
                 ac[3] = {double(c.x) - a.x, double(c.y) - a.y, double(c.z) - a.z};
    const double n[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
    const Vec3 nf = normalize(Vec3{float(n[0]), float(n[1]), float(n[2])});
    for (int j = 0; j < 64; ++j) {
      const float u = 0.2f + 0.3f * rng.uniform(), v = 0.2f + 0.3f * rng.uniform() * (1.0f - u);
      const Vec3 target = a + (b - a) * u + (c - a) * v;
      // an in-plane direction tilted by cos = 1e-5 .. 1e-3 towards the plane
      const Vec3 along = normalize(cross(nf, rng.unit_vector()));
      const float cosine = std::pow(10.0f, -5.0f + 2.0f * rng.uniform());
      const Vec3 d = (along - nf * cosine) * (1.0f + 300.0f * rng.uniform());
      const Vec3 o = target - d * (0.05f + 0.2f * rng.uniform());
      rb.rays.push_back(Ray{o, 0.0f, d, inf});
      const double num = n[0] * (da[0] - o.x) + n[1] * (da[1] - o.y) + n[2] * (da[2] - o.z);
      exact.push_back(num / (n[0] * d.x + n[1] * d.y + n[2] * d.z));
    }
  }
  rb.finish();
  const Bvh8 bvh = build_bvh8(m);
  for (const test::KernelVariant& kv : test::kernel_variants()) {
    test::HitBatch hb(rb.size());
    intersect_stream(kv.kernel, kv.isa, bvh, rb.soa(), nullptr, rb.size(), hb.soa(), nullptr);
    int bad = 0, hits = 0;
    double worst = 0.0;
    for (size_t i = 0; i < rb.size(); ++i) {
      // rounding moves a grazing ray's plane crossing far along the plane: score only the hits
      if (hb.prim[i] != uint32_t(i / 64)) continue;
      ++hits;
      const double rel = std::abs(hb.t[i] - exact[i]) / std::abs(exact[i]);
      worst = std::max(worst, rel);
      bad += rel > 1e-6;
    }
    EXPECT_EQ(bad, 0) << kv.name << ": worst relative t error " << worst;
    EXPECT_GT(hits, int(rb.size() / 2)) << kv.name;
  }
}

// The stream kernels' research switches: whole numbers only, named in the error otherwise
// (their non-default settings run the stream tests in tests/traverse/CMakeLists.txt).
TEST(Traverse, TuningSwitchesTakeWholeNumbersOnly) {
  const char* name = "RS_TEST_TUNING_SWITCH";
  ::unsetenv(name);
  EXPECT_EQ(tuning_switch(name, 7), 7u);
  ::setenv(name, "", 1);
  EXPECT_EQ(tuning_switch(name, 7), 7u);
  ::setenv(name, "16", 1);
  EXPECT_EQ(tuning_switch(name, 7), 16u);
  for (const char* bad : {"yes", "-1", "8x", " 8", "4294967296", "1e3"}) {
    ::setenv(name, bad, 1);
    try {
      (void)tuning_switch(name, 7);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  ::unsetenv(name);
}

}  // namespace
}  // namespace rs
