// The ray-stream kernels (drst, orst; AVX2 and AVX-512) against Embree (rtcIntersect1 /
// rtcOccluded1, robust) and against the single-ray kernel of the same ISA, on the oracle ray
// sets of tests/traverse (camera, diffuse, shadow, adversarial), traced as streams of 256 to
// 16K rays with a permuted id list; plus closed-mesh leaks, chunking and statistics.
#include <gtest/gtest.h>
#include <algorithm>
#include <filesystem>
#include <numeric>
#include "core/error.h"
#include "scenes/load_scene.h"
#include "traverse/oracle_suite.h"

namespace rs {
namespace {

using test::HitBatch;
using test::KernelVariant;
using test::RayBatch;

constexpr size_t stream_sizes[] = {256, 1024, 2048, 4096, 8192, 16384};

/// The production stream kernels (both triangle tests) and the research tunings' extremes.
std::vector<KernelVariant> stream_variants() {
  std::vector<KernelVariant> out;
  for (const KernelVariant& kv : test::kernel_variants(false))
    if (kv.is_stream()) out.push_back(kv);
  for (const KernelVariant& kv : test::research_kernel_variants(true)) out.push_back(kv);
  return out;
}

/// The single-ray kernel of kv's ISA, the reference kv must match.
KernelVariant single_of(const KernelVariant& kv) { return {"single", Kernel::single, kv.isa, kv.triangle}; }

using test::stream_ids;

using test::trace_hits;
using test::trace_occluded;

/// trace_hits on one thread in calls of `stream` rays, summing the statistics.
void trace_hits_stats(const KernelVariant& kv, const Bvh8& bvh, const RayBatch& rb, HitBatch& hb, size_t stream,
                      TraversalStats& stats) {
  for (size_t b = 0; b < rb.size(); b += stream) {
    const std::vector<uint32_t> ids = stream_ids(b, std::min(rb.size(), b + stream));
    kv.intersect(bvh, rb.soa(), ids.data(), ids.size(), hb.soa(), &stats);
  }
}

/// Rays where the stream kernel disagrees with the single-ray kernel: hit/miss or occlusion
/// differ, or (compare_hits' rule) t beyond 1e-5 relative or another triangle that is not a
/// tie at that t (shared edges and vertices give t one or two ulps apart per triangle, and
/// which one wins depends on the order the leaves are visited in). Reports the first one.
size_t count_vs_single(const std::vector<Ray>& rays, const HitBatch& got, const HitBatch& ref,
                       const std::vector<uint8_t>& occ, const std::vector<uint8_t>& ref_occ, const TriangleMesh& mesh,
                       std::string& first) {
  size_t bad = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    if (got.at(i).hit() == ref.at(i).hit() && occ[i] == ref_occ[i]) continue;
    if (bad++ == 0)
      first = test::describe_ray(i, rays[i]) + ": stream " + test::describe_hit(got.at(i)) + " occl " +
              std::to_string(occ[i]) + ", single " + test::describe_hit(ref.at(i)) + " occl " + std::to_string(ref_occ[i]);
  }
  std::vector<Hit> ref_hits(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) ref_hits[i] = ref.at(i);
  const test::SetReport r = test::compare_hits(rays, got, ref_hits, mesh);
  if (bad == 0 && r.mismatches > 0) first = r.first;
  return bad + r.mismatches;
}

/// Every stream variant on every oracle ray set of the mesh, against Embree and single-ray;
/// the stream size rotates over stream_sizes across sets and variants.
void run_stream_suite(const std::string& label, const TriangleMesh& mesh, const Scene* scene, const Camera& cam,
                      size_t n, uint64_t seed, double max_tie_fraction = 1e-3, bool adversarial = true,
                      bool closed = false) {
  const test::TestBvhs bvhs(mesh);
  const test::EmbreeScene emb(mesh, /*robust=*/true);
  const std::vector<KernelVariant> variants = stream_variants();
  ASSERT_FALSE(variants.empty()) << "no AVX2 on this CPU";
  size_t round = 0;
  for (const test::NamedRays& set : test::make_ray_sets(mesh, scene, cam, emb, n, seed, adversarial)) {
    if (set.rays.empty()) continue;
    RayBatch rb;
    rb.rays = set.rays;
    rb.finish();
    std::vector<Hit> ref(rb.size());
    std::vector<uint8_t> ref_occ(rb.size());
    test::parallel_chunks(rb.size(), [&](size_t b, size_t e) {
      for (size_t i = b; i < e; ++i) {
        ref[i] = emb.intersect(rb.rays[i]);
        ref_occ[i] = emb.occluded(rb.rays[i]);
      }
    });
    for (const KernelVariant& kv : variants) {
      const Bvh8& bvh = bvhs[kv];
      const size_t stream = stream_sizes[round++ % std::size(stream_sizes)];
      HitBatch hb(rb.size()), single(rb.size());
      std::vector<uint8_t> occ, single_occ;
      trace_hits(kv, bvh, rb, hb, stream);
      trace_occluded(kv, bvh, rb, occ, stream);
      trace_hits(single_of(kv), bvh, rb, single, 4096);
      trace_occluded(single_of(kv), bvh, rb, single_occ, 4096);
      const test::SetReport rh = test::compare_hits(rb.rays, hb, ref, mesh);
      const test::SetReport ro = test::compare_occluded(rb.rays, occ, ref_occ, mesh, emb,
                                                        [&](const Ray& r) { return intersect1(kv.isa, bvh, r); });
      std::string first_single;
      const size_t vs_single = count_vs_single(rb.rays, hb, single, occ, single_occ, mesh, first_single);
      std::printf("[stream] %-14s %-12s %-12s S=%-5zu %6zu rays hits %6zu ties %3zu mism %zu | occl ties %3zu mism %zu | vs single %zu\n",
                  label.c_str(), set.name.c_str(), kv.name.c_str(), stream, rh.rays, rh.hits, rh.ties, rh.mismatches,
                  ro.ties, ro.mismatches, vs_single);
      const std::string where = label + " / " + set.name + " / " + kv.name + " / stream " + std::to_string(stream);
      EXPECT_EQ(rh.mismatches, 0u) << where << " intersect: " << rh.first;
      EXPECT_EQ(ro.mismatches, 0u) << where << " occluded: " << ro.first;
      EXPECT_EQ(vs_single, 0u) << where << " vs single-ray: " << first_single;
      // as run_oracle_suite: no watertight ties on closed meshes
      const double tie_limit = kv.watertight() ? (closed ? 0.0 : max_tie_fraction) : std::max(max_tie_fraction, 1e-3);
      if (set.name == "camera" || set.name == "diffuse" || set.name == "shadow") {
        EXPECT_LE(double(rh.ties), tie_limit * double(rh.rays)) << where << ": " << rh.first_tie;
        EXPECT_LE(double(ro.ties), tie_limit * double(ro.rays)) << where << ": " << ro.first_tie;
      }
    }
  }
}

/// Random triangles of random sizes in the unit cube (overlapping, intersecting, slivers).
TriangleMesh random_soup(size_t count, uint64_t seed) {
  TriangleMesh m;
  test::TestRng rng(seed);
  for (size_t i = 0; i < count; ++i) {
    const Vec3 c{rng.uniform(), rng.uniform(), rng.uniform()};
    const float s = 0.01f + 0.2f * rng.uniform() * rng.uniform();
    for (int k = 0; k < 3; ++k) m.positions.push_back(c + rng.unit_vector() * s);
    m.indices.insert(m.indices.end(), {uint32_t(3 * i), uint32_t(3 * i + 1), uint32_t(3 * i + 2)});
    m.material.push_back(0);
    m.valid.push_back(1);
  }
  return m;
}

constexpr size_t unit_rays = 4096;

// The research tunings take part in every suite below; a build without them says so.
TEST(StreamVsEmbree, ResearchTuningsAreIncluded) {
  if (!research::kernels_built()) GTEST_SKIP() << "research tunings not built (-DRS_RESEARCH_KERNELS=OFF)";
  size_t drst = 0, orst = 0;
  for (const KernelVariant& kv : test::research_kernel_variants(true)) (kv.kernel == Kernel::orst ? orst : drst) += 1;
  EXPECT_GT(drst, 0u);
  EXPECT_GT(orst, 0u);
}

TEST(StreamVsEmbree, ClosedSphere) {
  const TriangleMesh m = test::closed_sphere(48, 24);
  run_stream_suite("sphere", m, nullptr, test::bounds_camera(test::mesh_bounds(m)), unit_rays, 31, 0.0, true, true);
}

TEST(StreamVsEmbree, ClosedBox) {
  const TriangleMesh m = test::closed_box(4, {-1, -2, -0.5f}, {2, 1, 0.5f});
  run_stream_suite("box", m, nullptr, test::bounds_camera(test::mesh_bounds(m)), unit_rays, 32, 0.0, true, true);
}

TEST(StreamVsEmbree, RandomSoup) {
  const TriangleMesh m = random_soup(3000, 33);
  run_stream_suite("soup", m, nullptr, test::bounds_camera(test::mesh_bounds(m)), unit_rays, 33);
}

TEST(StreamVsEmbree, BuiltinCornell) {
  Scene s = load_scene("builtin:cornell");
  run_stream_suite("builtin:cornell", s.mesh, &s, s.camera, unit_rays, 34);
}

TEST(StreamVsEmbree, SharedCornellBox) {
  if (!std::filesystem::exists(RS_SCENES_DIR)) GTEST_SKIP() << "no shared scenes at " << RS_SCENES_DIR;
  Scene s = load_scene(std::string(RS_SCENES_DIR) + "/cornell-box/cornell-box.glb");
  run_stream_suite("cornell-box.glb", s.mesh, &s, s.camera, unit_rays, 35);
}

TEST(StreamTraversal, MatchesSingleRayAtEveryStreamSize) {
  // Long streams (up to 16K, and 20000 = a 16K chunk plus a tail) on a soup, camera + diffuse.
  const TriangleMesh m = random_soup(20000, 36);
  const test::TestBvhs bvhs(m);
  const test::EmbreeScene emb(m, true);
  const std::vector<test::NamedRays> sets =
      test::make_ray_sets(m, nullptr, test::bounds_camera(test::mesh_bounds(m)), emb, 20000, 36, false);
  for (size_t si = 0; si < 2; ++si) {
    RayBatch rb;
    rb.rays = sets[si].rays;
    rb.finish();
    for (const KernelVariant& kv : stream_variants()) {
      const Bvh8& bvh = bvhs[kv];
      HitBatch single(rb.size());
      std::vector<uint8_t> single_occ;
      trace_hits(single_of(kv), bvh, rb, single, 4096);
      trace_occluded(single_of(kv), bvh, rb, single_occ, 4096);
      for (size_t stream : {size_t(8192), size_t(16384), rb.size()}) {
        HitBatch hb(rb.size());
        std::vector<uint8_t> occ;
        trace_hits(kv, bvh, rb, hb, stream);
        trace_occluded(kv, bvh, rb, occ, stream);
        std::string first;
        EXPECT_EQ(count_vs_single(rb.rays, hb, single, occ, single_occ, m, first), 0u)
            << sets[si].name << " / " << kv.name << " / stream " << stream << ": " << first;
      }
    }
  }
}

TEST(StreamTraversal, LeavesNoRayThroughClosedSphere) {
  std::vector<KernelVariant> watertight;  // leaking through shared edges is what the Moller test may do
  for (const KernelVariant& kv : stream_variants())
    if (kv.watertight()) watertight.push_back(kv);
  EXPECT_EQ(test::count_leaks("sphere", test::closed_sphere(96, 48), Bbox3{{-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}},
                              20000, 37, watertight), 0u);
}

TEST(StreamTraversal, EmptyTinyAndInactiveStreams) {
  const TriangleMesh m = test::closed_box(2, {-1, -1, -1}, {1, 1, 1});
  const test::TestBvhs bvhs(m);
  RayBatch rb;
  rb.rays.push_back(Ray{{0, 0, 5}, 0.0f, {0, 0, -1}, inf});     // hits z = 1 at t = 4
  rb.rays.push_back(Ray{{0, 0, 5}, 4.5f, {0, 0, -1}, inf});     // tnear past the front face: t = 6
  rb.rays.push_back(Ray{{0, 0, 5}, 0.0f, {0, 0, -1}, 3.9f});    // tfar short of it: miss
  rb.rays.push_back(Ray{{0, 0, 5}, 7.0f, {0, 0, -1}, 6.5f});    // tnear > tfar: inactive
  rb.rays.push_back(Ray{{0.5f, 0.5f, 0}, 0.0f, {1, 0, 0}, inf});  // zero components, inside: t = 0.5
  rb.finish();
  for (const KernelVariant& kv : stream_variants()) {
    const Bvh8& bvh = bvhs[kv];
    HitBatch hb(rb.size());
    kv.intersect(bvh, rb.soa(), nullptr, 0, hb.soa());  // nothing to do
    kv.intersect(bvh, rb.soa(), nullptr, rb.size(), hb.soa());
    std::vector<uint8_t> occ(rb.size(), 2);
    kv.occluded(bvh, rb.soa(), nullptr, rb.size(), occ.data());
    EXPECT_FLOAT_EQ(hb.t[0], 4.0f) << kv.name;
    EXPECT_FLOAT_EQ(hb.t[1], 6.0f) << kv.name;
    EXPECT_EQ(hb.prim[2], invalid_prim) << kv.name;
    EXPECT_EQ(hb.t[2], inf) << kv.name;
    EXPECT_EQ(hb.prim[3], invalid_prim) << kv.name;
    EXPECT_FLOAT_EQ(hb.t[4], 0.5f) << kv.name;
    EXPECT_EQ(std::vector<uint8_t>(occ), (std::vector<uint8_t>{1, 1, 0, 0, 1})) << kv.name;
  }
}

TEST(StreamTraversal, StatsCountRaysPerNodeVisit) {
  const TriangleMesh m = test::closed_sphere(96, 48);
  const test::TestBvhs bvhs(m);
  RayBatch rb;
  rb.rays = test::camera_rays(test::bounds_camera(test::mesh_bounds(m)), 4096, 38);
  rb.finish();
  for (const KernelVariant& kv : stream_variants()) {
    const Bvh8& bvh = bvhs[kv];
    TraversalStats single;
    HitBatch hs(rb.size());
    trace_hits_stats(single_of(kv), bvh, rb, hs, 4096, single);
    // a single-ray visit is a fetch of its own
    EXPECT_EQ(single.node_groups, single.node_visits) << kv.name;
    EXPECT_EQ(single.rays_per_node_visit(), 1.0) << kv.name;
    TraversalStats st;
    HitBatch hb(rb.size());
    trace_hits_stats(kv, bvh, rb, hb, 4096, st);
    EXPECT_EQ(st.rays, rb.size()) << kv.name;
    // a coherent 4K stream shares node fetches among many rays (the fallback-only tuning, with
    // 64 rays needed to stay in the stream, still shares the top levels) ...
    EXPECT_GT(st.rays_per_node_visit(), kv.research_intersect ? 1.5 : 8.0) << kv.name;
    // ... and does about the per-ray work of single-ray traversal
    EXPECT_LT(st.nodes_per_ray(), 1.5 * single.nodes_per_ray()) << kv.name;
    EXPECT_GT(st.tris_per_ray(), 0.5 * single.tris_per_ray()) << kv.name;
    EXPECT_LT(st.tris_per_ray(), 1.5 * single.tris_per_ray()) << kv.name;
  }
}

TEST(StreamTraversal, RefusedWithoutAvx2) {
  EXPECT_FALSE(kernel_available(Kernel::drst, Isa::scalar));
  EXPECT_FALSE(kernel_available(Kernel::orst, Isa::scalar));
}

}  // namespace
}  // namespace rs
