// API behaviour of the traversal entry points on small hand-made scenes.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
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

/// The ISAs this CPU runs (the others are named by Traverse.VariantsThisCpuLacks, a skip).
std::vector<Isa> isas() {
  std::vector<Isa> out;
  for (Isa i : {Isa::scalar, Isa::avx2, Isa::avx512})
    if (cpu_supports(i)) out.push_back(i);
  return out;
}

/// (ISA, BVH) for every ISA and both triangle tests, with a printable name.
struct IsaBvh {
  Isa isa;
  const Bvh8& bvh;
  std::string name() const {
    return std::string(isa_name(isa)) + (bvh.triangle_test == TriangleTest::moller ? "-moller" : "");
  }
};
std::vector<IsaBvh> isa_bvhs(const test::TestBvhs& b) {
  std::vector<IsaBvh> out;
  for (const Bvh8* bvh : {&b.watertight, &b.moller})
    for (Isa isa : isas()) out.push_back({isa, *bvh});
  return out;
}

// Every variant this CPU lacks, by name: the tests below run the others only.
TEST(Traverse, VariantsThisCpuLacks) {
  const std::string missing = test::missing_variants();
  if (!missing.empty()) GTEST_SKIP() << "not run on this CPU: " << missing;
  EXPECT_EQ(test::kernel_variants().size(), test::all_kernel_variants().size());
}

TEST(Traverse, SingleTriangleHitGivesTAndEmbreeBarycentrics) {
  const test::TestBvhs bvhs(one_triangle());
  for (const IsaBvh& ib : isa_bvhs(bvhs)) {
    Ray r{{0.25f, 0.5f, 2.0f}, 0.0f, {0, 0, -1}, inf};
    Hit h = intersect1(ib.isa, ib.bvh, r);
    ASSERT_TRUE(h.hit()) << ib.name();
    EXPECT_EQ(h.prim, 0u);
    EXPECT_FLOAT_EQ(h.t, 2.0f) << ib.name();
    EXPECT_FLOAT_EQ(h.u, 0.25f) << ib.name();  // weight of vertex 1
    EXPECT_FLOAT_EQ(h.v, 0.5f) << ib.name();   // weight of vertex 2
    EXPECT_TRUE(occluded1(ib.isa, ib.bvh, r)) << ib.name();
  }
}

TEST(Traverse, HitCountsOnlyWithinTnearTfarInclusive) {
  const test::TestBvhs bvhs(one_triangle());
  for (const IsaBvh& ib : isa_bvhs(bvhs)) {
    const Isa isa = ib.isa;
    const Bvh8& bvh = ib.bvh;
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
  const test::TestBvhs bvhs(one_triangle());
  for (const IsaBvh& ib : isa_bvhs(bvhs)) {
    Hit h = intersect1(ib.isa, ib.bvh, Ray{{2, 2, 2}, 0.0f, {0, 0, -1}, inf});
    EXPECT_EQ(h.prim, invalid_prim);
    EXPECT_EQ(h.t, inf);
    EXPECT_EQ(h.u, 0.0f);
    EXPECT_EQ(h.v, 0.0f);
  }
}

TEST(Traverse, AxisAlignedRayThroughSharedEdgeHitsOnce) {
  // two triangles sharing the diagonal of the unit square; the ray hits the diagonal exactly
  TriangleMesh m = test::closed_box(1, {0, 0, 0}, {1, 1, 1});
  const Bvh8 bvh = build_bvh8(m);  // watertight: the property under test
  for (Isa isa : isas()) {
    for (float s : {0.0f, 0.25f, 0.5f, 1.0f}) {
      Ray r{{s, s, -1.0f}, 0.0f, {0, 0, 1}, inf};
      Hit h = intersect1(isa, bvh, r);
      ASSERT_TRUE(h.hit()) << isa_name(isa) << " s=" << s;
      EXPECT_FLOAT_EQ(h.t, 1.0f);
    }
  }
}

// Long thin triangles (a 6 m x 0.7 mm sliver of wooden-staircase, a 5 m x 1.5 mm one of
// living-room-grey-white) and the rays the full oracle caught: the edge functions cancel, and
// plain float products put the watertight test's barycentrics up to 7e-5 off the exact ones
// (Embree's were within 1e-6). Every kernel and both tests must be within 4e-6, plus what the
// float rounding of the inputs allows (a few ulps of the coordinates over the vertex's altitude),
// of the double-precision barycentrics computed here.
TEST(Traverse, SliverBarycentricsMatchDoublePrecision) {
  struct Case {
    Vec3 v[3];
    Ray ray;
  };
  const Case cases[] = {
      {{{-4.09826088f, 0.250279009f, -5.16951799f}, {-4.09826088f, 0.250279009f, 0.785570979f}, {-4.09788179f, 0.249704003f, -5.16913986f}},
       Ray{{-4.09993649f, 0.251165718f, -2.02237535f}, 0.00142892683f, {0.298387557f, -0.17472066f, 0.938316345f}, inf}},
      {{{5.11466599f, 0.162325993f, -3.6254611f}, {0.00794100016f, 0.160820007f, -3.6248579f}, {5.11406279f, 0.160820007f, -3.6248579f}},
       Ray{{2.77382398f, 0.193581104f, -3.59544992f}, 0.000761253294f, {-0.63865459f, -0.568203866f, -0.518907189f}, inf}},
  };
  for (const Case& c : cases) {
    TriangleMesh m;
    m.positions = {c.v[0], c.v[1], c.v[2]};
    m.indices = {0, 1, 2};
    m.material = {0};
    m.valid = {1};
    // exact barycentrics of the ray's line and the triangle's plane (Cramer's rule in double)
    double a[3], b[3], q[3], d[3];
    for (int i = 0; i < 3; ++i) {
      a[i] = double(c.v[1][i]) - c.v[0][i], b[i] = double(c.v[2][i]) - c.v[0][i];
      q[i] = double(c.ray.org[i]) - c.v[0][i], d[i] = c.ray.dir[i];
    }
    const auto det3 = [](const double* x, const double* y, const double* z) {
      return x[0] * (y[1] * z[2] - y[2] * z[1]) - x[1] * (y[0] * z[2] - y[2] * z[0]) + x[2] * (y[0] * z[1] - y[1] * z[0]);
    };
    const double nd[3] = {-d[0], -d[1], -d[2]};
    const double den = det3(a, b, nd), u = det3(q, b, nd) / den, v = det3(a, q, nd) / den;
    ASSERT_GT(u, 0.0);
    ASSERT_GT(v, 0.0);
    ASSERT_LT(u + v, 1.0);
    // altitude of vertex k over the opposite edge's line through v0
    const auto altitude = [&](const double* e, const double* f) {
      const double x[3] = {e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]};
      return std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) / std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    };
    double scale = 0.0;
    for (const Vec3& p : {c.v[0], c.v[1], c.v[2], c.ray.org})
      for (int i = 0; i < 3; ++i) scale = std::max(scale, double(std::fabs(p[i])));
    const double ulps = 4.0 * scale * 0x1p-23;
    const double tol_u = 4e-6 + ulps / altitude(a, b), tol_v = 4e-6 + ulps / altitude(b, a);
    const test::TestBvhs bvhs(m);
    test::RayBatch rb;
    rb.rays.push_back(c.ray);
    rb.finish();
    for (const test::KernelVariant& kv : test::kernel_variants()) {
      test::HitBatch hb(1);
      kv.intersect(bvhs[kv], rb.soa(), nullptr, 1, hb.soa());
      ASSERT_EQ(hb.prim[0], 0u) << kv.name;
      EXPECT_NEAR(hb.u[0], u, tol_u) << kv.name;
      EXPECT_NEAR(hb.v[0], v, tol_v) << kv.name;
    }
  }
}

TEST(Traverse, StreamWritesResultsAtRayIds) {
  const TriangleMesh m = test::closed_sphere(16, 8);
  const test::TestBvhs bvhs(m);
  test::RayBatch rb;
  for (int i = 0; i < 37; ++i)  // not a multiple of 8 or 16: tail lanes
    rb.rays.push_back(Ray{{0.03f * float(i) - 0.5f, 0.1f, 5.0f}, 0.0f, {0, 0, -1}, i % 5 == 0 ? 1.0f : inf});
  rb.finish();
  std::vector<uint32_t> ids;
  for (uint32_t i = 0; i < 37; i += 2) ids.push_back(36 - i);  // every other ray, reversed
  for (const test::KernelVariant& kv : test::kernel_variants()) {
    const Bvh8& bvh = bvhs[kv];
    test::HitBatch hb(rb.size());
    std::fill(hb.prim.begin(), hb.prim.end(), 12345u);
    std::vector<uint8_t> occ(rb.size(), 7);
    kv.intersect(bvh, rb.soa(), ids.data(), ids.size(), hb.soa());
    kv.occluded(bvh, rb.soa(), ids.data(), ids.size(), occ.data());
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

// Counts known by construction: 8 clusters of 3 triangles, far apart, so the root's 8 children
// are one-block leaves. A ray down onto one cluster visits the root, that leaf and its 3
// triangles; a ray between the clusters visits the root only. Every kernel must count exactly
// that per ray (stream kernels too: their rays take the same visits).
TEST(Traverse, StatsCountRaysNodesAndTriangles) {
  TriangleMesh m;
  for (int c = 0; c < 8; ++c) {
    const Vec3 base{10.0f * float(c), 0.0f, 0.0f};
    for (int t = 0; t < 3; ++t) {
      const uint32_t v = uint32_t(m.positions.size());
      const float z = 0.1f * float(t);  // stacked, so a ray through the cluster meets all three
      m.positions.insert(m.positions.end(), {base + Vec3{-1, -1, z}, base + Vec3{1, -1, z}, base + Vec3{0, 1, z}});
      m.indices.insert(m.indices.end(), {v, v + 1, v + 2});
      m.material.push_back(0);
      m.valid.push_back(1);
    }
  }
  const test::TestBvhs bvhs(m);
  for (const Bvh8* b : {&bvhs.watertight, &bvhs.moller}) {
    ASSERT_EQ(b->nodes.size(), 1u);  // the construction this test relies on
    for (NodeRef r : b->nodes[0].child) ASSERT_TRUE(is_leaf(r) && leaf_block_count(r) == 1);
  }
  test::RayBatch hit_rays, miss_rays;
  for (int i = 0; i < 64; ++i) {
    hit_rays.rays.push_back(Ray{{10.0f * float(i % 8) + 0.04f * float(i / 8), 0.0f, 5.0f}, 0.0f, {0, 0, -1}, inf});
    miss_rays.rays.push_back(Ray{{10.0f * float(i % 7) + 5.0f, 0.0f, 5.0f}, 0.0f, {0, 0, -1}, inf});
  }
  hit_rays.finish();
  miss_rays.finish();
  for (const test::KernelVariant& kv : test::kernel_variants()) {
    for (const auto* rb : {&hit_rays, &miss_rays}) {
      const bool hits = rb == &hit_rays;
      TraversalStats st, so;
      test::HitBatch hb(rb->size());
      std::vector<uint8_t> occ(rb->size());
      kv.intersect(bvhs[kv], rb->soa(), nullptr, rb->size(), hb.soa(), &st);
      kv.occluded(bvhs[kv], rb->soa(), nullptr, rb->size(), occ.data(), &so);
      EXPECT_EQ(st.rays, 64u) << kv.name;
      EXPECT_EQ(so.rays, 64u) << kv.name;
      EXPECT_EQ(st.node_visits, 64u) << kv.name << (hits ? " hit" : " miss");
      EXPECT_EQ(st.leaf_visits, hits ? 64u : 0u) << kv.name;
      EXPECT_EQ(st.tri_tests, hits ? 3u * 64u : 0u) << kv.name;
      // any hit stops at the first hit: one to three of the cluster's triangles
      EXPECT_EQ(so.node_visits, 64u) << kv.name;
      EXPECT_EQ(so.leaf_visits, hits ? 64u : 0u) << kv.name;
      EXPECT_GE(so.tri_tests, hits ? 64u : 0u) << kv.name;
      EXPECT_LE(so.tri_tests, hits ? 3u * 64u : 0u) << kv.name;
      for (size_t i = 0; i < rb->size(); ++i) EXPECT_EQ(occ[i], hits ? 1 : 0) << kv.name;
    }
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
  const test::TestBvhs bvhs(m);
  for (const IsaBvh& ib : isa_bvhs(bvhs)) {
    EXPECT_FALSE(intersect1(ib.isa, ib.bvh, Ray{{0.2f, 0.2f, 1}, 0, {0, 0, -1}, inf}).hit()) << ib.name();
    EXPECT_FALSE(occluded1(ib.isa, ib.bvh, Ray{{0.2f, 0.2f, 1}, 0, {0, 0, -1}, inf})) << ib.name();
  }
}

// A direction component of 0 must still cull boxes on that axis (origin outside the slab):
// the fma slab form once ignored such an axis, so axis-aligned rays entered every box along
// their line (4548 nodes per ray here, against 8.4 for the scalar kernel).
TEST(Traverse, AxisAlignedRaysCullOnTheirZeroAxes) {
  const TriangleMesh m = test::closed_sphere(256, 128);
  const test::TestBvhs bvhs(m);
  test::RayBatch rb;
  test::TestRng rng(5);
  for (int i = 0; i < 512; ++i) {
    // from just inside the top, down through the whole sphere
    const Vec3 o{rng.uniform() * 0.1f - 0.05f, rng.uniform() * 0.1f - 0.05f, 0.99f};
    rb.rays.push_back(Ray{o, 1e-6f, Vec3{0.0f, 0.0f, -1.0f}, inf});
  }
  rb.finish();
  for (const test::KernelVariant& kv : test::kernel_variants()) {
    const Bvh8& bvh = bvhs[kv];
    TraversalStats ref;
    for (const Ray& r : rb.rays) (void)intersect1(Isa::scalar, bvh, r, &ref);
    TraversalStats st;
    test::HitBatch hb(rb.size());
    kv.intersect(bvh, rb.soa(), nullptr, rb.size(), hb.soa(), &st);
    EXPECT_LT(st.nodes_per_ray(), 3.0 * ref.nodes_per_ray() + 4.0) << kv.name;
    TraversalStats so;
    std::vector<uint8_t> occ(rb.size());
    kv.occluded(bvh, rb.soa(), nullptr, rb.size(), occ.data(), &so);
    EXPECT_LT(so.nodes_per_ray(), 3.0 * ref.nodes_per_ray() + 4.0) << kv.name;
  }
}

/// One-triangle-at-a-time test scene for the t-accuracy tests: each ray aims at the triangle
/// added last, and its exact t is the distance to that triangle's plane in double, from the
/// float vertices and the float ray.
struct ExactTScene {
  TriangleMesh mesh;
  test::RayBatch rays;
  std::vector<double> exact;
  double a[3] = {}, n[3] = {};  ///< the last triangle's first vertex and normal

  void add_triangle(Vec3 p0, Vec3 p1, Vec3 p2) {
    const uint32_t v0 = uint32_t(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), {p0, p1, p2});
    mesh.indices.insert(mesh.indices.end(), {v0, v0 + 1, v0 + 2});
    mesh.material.push_back(0);
    mesh.valid.push_back(1);
    const double ab[3] = {double(p1.x) - p0.x, double(p1.y) - p0.y, double(p1.z) - p0.z},
                 ac[3] = {double(p2.x) - p0.x, double(p2.y) - p0.y, double(p2.z) - p0.z};
    a[0] = p0.x, a[1] = p0.y, a[2] = p0.z;
    n[0] = ab[1] * ac[2] - ab[2] * ac[1], n[1] = ab[2] * ac[0] - ab[0] * ac[2], n[2] = ab[0] * ac[1] - ab[1] * ac[0];
  }
  Vec3 unit_normal() const { return normalize(Vec3{float(n[0]), float(n[1]), float(n[2])}); }
  void add_ray(Vec3 o, Vec3 d) {
    rays.rays.push_back(Ray{o, 0.0f, d, inf});
    const double num = n[0] * (a[0] - o.x) + n[1] * (a[1] - o.y) + n[2] * (a[2] - o.z);
    exact.push_back(num / (n[0] * d.x + n[1] * d.y + n[2] * d.z));
  }
};

/// Closest hits of one kernel variant on an ExactTScene with rays_per_tri rays per triangle:
/// hits on the aimed triangle are scored against the exact t.
struct TAccuracy {
  int missed = 0, other_prim = 0, scored = 0, bad = 0;  ///< bad: relative t error > 1e-6
  double worst = 0.0;
};
TAccuracy t_accuracy(const test::KernelVariant& kv, const Bvh8& bvh, const ExactTScene& sc, uint32_t rays_per_tri) {
  test::HitBatch hb(sc.rays.size());
  kv.intersect(bvh, sc.rays.soa(), nullptr, sc.rays.size(), hb.soa());
  TAccuracy acc;
  for (size_t i = 0; i < sc.rays.size(); ++i) {
    if (hb.prim[i] == invalid_prim) ++acc.missed;
    else if (hb.prim[i] != uint32_t(i / rays_per_tri)) ++acc.other_prim;
    if (hb.prim[i] != uint32_t(i / rays_per_tri)) continue;
    ++acc.scored;
    const double rel = std::abs(hb.t[i] - sc.exact[i]) / std::abs(sc.exact[i]);
    acc.worst = std::max(acc.worst, rel);
    acc.bad += rel > 1e-6;
  }
  return acc;
}

// Nearly collinear ("cap") triangles: the angle at one corner is near 180 degrees, so no corner
// gives a well-conditioned float cross product, and t from a float normal was off by up to
// 2.3e-5 relative on macross-city-diorama (1e-5 allowed). Such lanes redo the plane in double.
TEST(Traverse, NearlyCollinearTrianglesGiveAccurateT) {
  ExactTScene sc;
  test::TestRng rng(11);
  for (int k = 0; k < 64; ++k) {
    // a, b along a random direction, c above the middle of ab at height h = 1e-4 .. 1e-3
    const Vec3 base{3.0f * float(k % 8) + 0.3f * rng.uniform(), 3.0f * float(k / 8) + 0.7f, 0.1f * rng.uniform()};
    const Vec3 e = rng.unit_vector(), up = normalize(cross(e, rng.unit_vector()));
    const float h = 1e-4f + 9e-4f * rng.uniform();
    const Vec3 a = base - e * 0.5f, b = base + e * 0.5f, c = base + e * (0.2f * rng.uniform()) + up * h;
    sc.add_triangle(a, b, c);
    for (int j = 0; j < 64; ++j) {
      // aim well inside the sliver, from 0.02 .. 0.1 away, at least 70 degrees from grazing
      const float u = 0.2f + 0.3f * rng.uniform(), v = 0.2f + 0.3f * rng.uniform();
      const Vec3 target = a + (b - a) * u + (c - a) * (v * (1.0f - u));
      const Vec3 side = rng.unit_vector();
      const Vec3 o = target + (normalize(cross(e, up)) + side * 0.3f) * (0.02f + 0.08f * rng.uniform());
      sc.add_ray(o, normalize(target - o));
    }
  }
  sc.rays.finish();
  // The watertight test's exact-t paths; the Moller test makes no such promise (its t comes
  // from float edges and normal, as Embree's).
  const Bvh8 bvh = build_bvh8(sc.mesh);
  for (const test::KernelVariant& kv : test::kernel_variants()) {
    if (!kv.watertight()) continue;
    const TAccuracy acc = t_accuracy(kv, bvh, sc, 64);
    EXPECT_EQ(acc.other_prim, 0) << kv.name;
    EXPECT_EQ(acc.bad, 0) << kv.name << ": worst relative t error " << acc.worst;
    // a sliver only 1e-5 .. 1e-4 high at the target: rounding may put a few rays beside it
    EXPECT_LT(acc.missed, int(sc.rays.size() / 100)) << kv.name;
  }
}

// Grazing rays (|cos(n, d)| 1e-5 .. 1e-3): the float dot products of the plane distance lose
// up to eps / cos relative (packet16 put a ray 1.2e-3 short, and so inside a tight tfar, on
// builtin:cornell at 1M rays); such lanes redo the plane in double from the exact inputs.
TEST(Traverse, GrazingRaysGiveAccurateT) {
  ExactTScene sc;
  test::TestRng rng(12);
  for (int k = 0; k < 32; ++k) {
    const Vec3 base{1000.0f * float(k) + 265.3f * rng.uniform(), 330.7f * rng.uniform(), 296.1f * rng.uniform()};
    const Vec3 a = base, b = base + rng.unit_vector() * 300.0f, c = base + rng.unit_vector() * 300.0f;
    sc.add_triangle(a, b, c);
    const Vec3 nf = sc.unit_normal();
    for (int j = 0; j < 64; ++j) {
      const float u = 0.2f + 0.3f * rng.uniform(), v = 0.2f + 0.3f * rng.uniform() * (1.0f - u);
      const Vec3 target = a + (b - a) * u + (c - a) * v;
      // an in-plane direction tilted by cos = 1e-5 .. 1e-3 towards the plane
      const Vec3 along = normalize(cross(nf, rng.unit_vector()));
      const float cosine = std::pow(10.0f, -5.0f + 2.0f * rng.uniform());
      const Vec3 d = (along - nf * cosine) * (1.0f + 300.0f * rng.uniform());
      sc.add_ray(target - d * (0.05f + 0.2f * rng.uniform()), d);
    }
  }
  sc.rays.finish();
  const Bvh8 bvh = build_bvh8(sc.mesh);  // watertight, as above
  for (const test::KernelVariant& kv : test::kernel_variants()) {
    if (!kv.watertight()) continue;
    // rounding moves a grazing ray's plane crossing far along the plane: score only the hits
    const TAccuracy acc = t_accuracy(kv, bvh, sc, 64);
    EXPECT_EQ(acc.bad, 0) << kv.name << ": worst relative t error " << acc.worst;
    EXPECT_GT(acc.scored, int(sc.rays.size() / 2)) << kv.name;
  }
}

}  // namespace
}  // namespace rs
