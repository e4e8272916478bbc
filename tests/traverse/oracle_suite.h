// Test helper: the Embree oracle suite for one mesh (camera, diffuse, shadow and adversarial
// ray sets, every kernel variant, closest and any hit), and the closed-mesh leak check.
// Shared by the unit subset (tests/traverse) and the full sets (tests/oracle, label full).
#pragma once
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <numeric>
#include <string>
#include <utility>
#include <vector>
#include "bvh/builder.h"
#include "traverse/oracle_compare.h"

namespace rs::test {

/// Runs fn(begin, end) over [0, n) in parallel chunks.
template <class Fn>
void parallel_chunks(size_t n, Fn fn, size_t chunk = 4096) {
  tbb::parallel_for(size_t(0), (n + chunk - 1) / chunk, [&](size_t c) { fn(c * chunk, std::min(n, (c + 1) * chunk)); });
}

inline RaySoA offset(const RaySoA& s, size_t k) {
  return {s.org_x + k, s.org_y + k, s.org_z + k, s.dir_x + k, s.dir_y + k, s.dir_z + k, s.tnear + k, s.tfar + k};
}
inline HitSoA offset(const HitSoA& s, size_t k) { return {s.t + k, s.u + k, s.v + k, s.prim + k}; }

/// Rays per call of the single-ray and packet kernels.
constexpr size_t batch_call_rays = 4096;
/// Rays per call of the stream kernels (drst, orst), alternated across ray sets and variants:
/// a 2K stream (the middle of the intended 256..16K range) and a full 16K stream, the largest
/// chunk the kernels trace in one go (stream_max_chunk in traverse/stream_common.h).
constexpr size_t oracle_stream_sizes[] = {2048, 16384};

/// Rays per call for variant kv; `round` alternates the stream size.
inline size_t call_rays(const KernelVariant& kv, size_t round) {
  return kv.is_stream() ? oracle_stream_sizes[round % std::size(oracle_stream_sizes)] : batch_call_rays;
}

/// ids of one stream [b, e), reversed and rotated so results must land through the indirection.
inline std::vector<uint32_t> stream_ids(size_t b, size_t e) {
  std::vector<uint32_t> ids(e - b);
  std::iota(ids.rbegin(), ids.rend(), uint32_t(b));
  std::rotate(ids.begin(), ids.begin() + ptrdiff_t(ids.size() / 3), ids.end());
  return ids;
}

/// Traces a batch with one kernel variant, in parallel calls of `call` rays through the stream
/// API. Stream kernels get the whole arrays and a permuted id list per call (as the stream
/// integrator calls them), the others offset arrays without ids.
inline void trace_hits(const KernelVariant& kv, const Bvh8& bvh, const RayBatch& rb, HitBatch& hb,
                       size_t call = batch_call_rays) {
  const RaySoA rs = rb.soa();
  const HitSoA hs = hb.soa();
  parallel_chunks(rb.size(), [&](size_t b, size_t e) {
    if (kv.is_stream()) {
      const std::vector<uint32_t> ids = stream_ids(b, e);
      kv.intersect(bvh, rs, ids.data(), ids.size(), hs);
    } else {
      kv.intersect(bvh, offset(rs, b), nullptr, e - b, offset(hs, b));
    }
  }, call);
}
inline void trace_occluded(const KernelVariant& kv, const Bvh8& bvh, const RayBatch& rb, std::vector<uint8_t>& occ,
                           size_t call = batch_call_rays) {
  const RaySoA rs = rb.soa();
  occ.assign(rb.size(), 2);
  parallel_chunks(rb.size(), [&](size_t b, size_t e) {
    if (kv.is_stream()) {
      const std::vector<uint32_t> ids = stream_ids(b, e);
      kv.occluded(bvh, rs, ids.data(), ids.size(), occ.data());
    } else {
      kv.occluded(bvh, offset(rs, b), nullptr, e - b, occ.data() + b);
    }
  }, call);
}

/// Closest hit of one ray with the same kernel variant (for the occlusion tie analysis).
inline Hit closest_with(const KernelVariant& kv, const Bvh8& bvh, const Ray& r) {
  RayBatch rb;
  rb.rays = {r};
  rb.finish();
  HitBatch hb(1);
  kv.intersect(bvh, rb.soa(), nullptr, 1, hb.soa());
  return hb.at(0);
}

/// Wall-clock seconds since `t0`, for the suite's timing lines.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Checks every kernel variant (or those given) against Embree on every set. max_tie_fraction
/// bounds the boundary ties of the camera, diffuse and shadow sets for the watertight test;
/// closed: the mesh is closed, so no watertight variant may tie there at all. The Moller test
/// is not watertight (a ray may slip through an edge, which is why the other test exists): its
/// ties are bounded by 1e-3 of the rays on any mesh. spatial: the BVHs have spatial splits.
inline void run_oracle_suite(const std::string& label, const TriangleMesh& mesh, const Scene* scene, const Camera& cam,
                             size_t n, uint64_t seed, double max_tie_fraction = 1e-3, bool adversarial = true,
                             const std::vector<KernelVariant>& variants = kernel_variants(), bool closed = false,
                             bool spatial = false) {
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  const TestBvhs bvhs(mesh, spatial);
  const double t_bvh = seconds_since(t_start);
  auto t0 = clock::now();
  const EmbreeScene emb(mesh, /*robust=*/true);
  const std::vector<NamedRays> sets = make_ray_sets(mesh, scene, cam, emb, n, seed, adversarial);
  double t_setup = seconds_since(t0), t_ref = 0, t_trace = 0, t_compare = 0;
  ASSERT_FALSE(variants.empty());
  size_t rays_per_variant = 0;
  for (size_t si = 0; si < sets.size(); ++si) {
    const NamedRays& set = sets[si];
    if (set.rays.empty()) continue;
    t0 = clock::now();
    RayBatch rb;
    rb.rays = set.rays;
    rb.finish();
    rays_per_variant += rb.size();
    std::vector<Hit> ref(rb.size());
    std::vector<uint8_t> ref_occ(rb.size());
    parallel_chunks(rb.size(), [&](size_t b, size_t e) {
      for (size_t i = b; i < e; ++i) {
        ref[i] = emb.intersect(rb.rays[i]);
        ref_occ[i] = emb.occluded(rb.rays[i]);
      }
    });
    t_ref += seconds_since(t0);
    for (size_t vi = 0; vi < variants.size(); ++vi) {
      const KernelVariant& kv = variants[vi];
      const Bvh8& bvh = bvhs[kv];
      const size_t call = call_rays(kv, si + vi);
      t0 = clock::now();
      HitBatch hb(rb.size());
      trace_hits(kv, bvh, rb, hb, call);
      std::vector<uint8_t> occ;
      trace_occluded(kv, bvh, rb, occ, call);
      const double t_kv = seconds_since(t0);
      t_trace += t_kv;
      t0 = clock::now();
      const SetReport rh = compare_hits(rb.rays, hb, ref, mesh);
      const SetReport ro = compare_occluded(rb.rays, occ, ref_occ, mesh, emb,
                                            [&](const Ray& r) { return closest_with(kv, bvh, r); });
      t_compare += seconds_since(t0);
      std::printf("[oracle] %-16s %-12s %-22s S=%-5zu %7zu rays hits %7zu same-t %5zu ties %4zu mism %zu | occl %7zu ties %4zu mism %zu | %.2f s\n",
                  label.c_str(), set.name.c_str(), kv.name.c_str(), call, rh.rays, rh.hits, rh.prim_ties, rh.ties,
                  rh.mismatches, ro.hits, ro.ties, ro.mismatches, t_kv);
      if (rh.mismatches)
        std::printf("  intersect mismatches: %zu hit/miss, %zu triangle, %zu t, %zu barycentrics (max rel. t error vs double: kernel %.2g, embree %.2g)\n",
                    rh.mism_hit, rh.mism_prim, rh.mism_t, rh.mism_uv, rh.worst_t_kernel, rh.worst_t_embree);
      if (rh.embree_t_off)
        std::printf("  %zu rays where Embree is off the exact (double) hit and ours is not; first: %s\n",
                    rh.embree_t_off, rh.first_embree_t_off.c_str());
      if (std::getenv("RS_ORACLE_VERBOSE")) {
        if (!rh.first_tie.empty()) std::printf("  first intersect tie: %s\n", rh.first_tie.c_str());
        if (!ro.first_tie.empty()) std::printf("  first occluded tie: %s\n", ro.first_tie.c_str());
      }
      const std::string where = label + " / " + set.name + " / " + kv.name + " / " + std::to_string(call) + " rays per call";
      EXPECT_EQ(rh.mismatches, 0u) << where << " intersect: " << rh.first;
      EXPECT_EQ(ro.mismatches, 0u) << where << " occluded: " << ro.first;
      // Adversarial sets touch silhouette vertices/edges and run inside face planes on purpose:
      // there hit/miss is decided by rounding for every algorithm, so ties are only reported
      // (count_leaks checks rays that cross a closed mesh at its vertices and edges).
      const double tie_limit = kv.watertight() ? (closed ? 0.0 : max_tie_fraction) : std::max(max_tie_fraction, 1e-3);
      if (set.name == "camera" || set.name == "diffuse" || set.name == "shadow") {
        EXPECT_LE(double(rh.ties), tie_limit * double(rh.rays)) << where << ": " << rh.first_tie;
        EXPECT_LE(double(ro.ties), tie_limit * double(ro.rays)) << where << ": " << ro.first_tie;
      }
    }
  }
  std::printf("[oracle-time] %-16s %zu tris, %zu variants x %zu rays: bvh %.1f s, embree+sets %.1f s, reference %.1f s, "
              "kernels %.1f s, compare %.1f s, total %.1f s\n",
              label.c_str(), mesh.triangle_count(), variants.size(), rays_per_variant, t_bvh, t_setup, t_ref, t_trace,
              t_compare, seconds_since(t_start));
  std::fflush(stdout);
}

/// Closed-mesh leak check: rays from random points inside `inside` (a box strictly inside the
/// closed, convex mesh) in random directions, rays from outside aimed at such points, and rays
/// from outside aimed at them through a vertex or an edge point of the mesh, must all hit, for
/// every watertight kernel variant (or those given). No tie exemption: each ray's line goes
/// from outside to inside. Returns the number of leaks (and
/// reports the first).
inline size_t count_leaks(const std::string& label, const TriangleMesh& mesh, const Bbox3& inside, size_t n,
                          uint64_t seed, std::vector<KernelVariant> variants = {}) {
  const auto t_start = std::chrono::steady_clock::now();
  const Bvh8 bvh = TestBvhs::build(mesh, TriangleTest::watertight);
  const Bbox3 b = mesh_bounds(mesh);
  const float diag = length(b.extent());
  // the watertight test only: leaking through shared edges is what the Moller test may do
  if (variants.empty())
    for (const KernelVariant& kv : kernel_variants())
      if (kv.watertight()) variants.push_back(kv);
  std::vector<size_t> kv_leaks(variants.size(), 0);
  constexpr size_t batch = 1 << 20;
  // Batch-major: each batch of rays is made once and traced by every variant.
  for (size_t base = 0, round = 0; base < n; base += batch, ++round) {
    const size_t m = std::min(batch, n - base);
    RayBatch rb;
    rb.rays.resize(m);
    parallel_chunks(m, [&](size_t bgn, size_t end) {
      for (size_t i = bgn; i < end; ++i) {
        TestRng rng(seed * 0x100000000ull + base + i);
        const Vec3 e = inside.extent();
        const Vec3 p{inside.lo.x + rng.uniform() * e.x, inside.lo.y + rng.uniform() * e.y, inside.lo.z + rng.uniform() * e.z};
        if (i % 4 == 1) {
          rb.rays[i] = Ray{p, 0.0f, rng.unit_vector(), inf};
        } else if (i % 4 == 3) {
          const Vec3 o = b.center() + rng.unit_vector() * diag * 2.0f;
          rb.rays[i] = Ray{o, 0.0f, p - o, inf};
        } else {
          // from outside through a vertex (i % 4 == 0) or an edge point of the (convex) mesh
          // towards p: the line enters the interior there, so the ray cannot miss the surface
          const uint32_t t = rng.below(uint32_t(mesh.triangle_count()));
          const int k = int(rng.below(3));
          const Vec3 a = mesh.vertex(t, k), c = mesh.vertex(t, (k + 1) % 3);
          const Vec3 s = i % 4 == 0 ? a : a + (c - a) * rng.uniform();
          const Vec3 d = p - s;
          rb.rays[i] = Ray{s - d * (0.5f + rng.uniform()), 0.0f, d, inf};
        }
      }
    });
    rb.finish();
    for (size_t vi = 0; vi < variants.size(); ++vi) {
      const KernelVariant& kv = variants[vi];
      const size_t call = call_rays(kv, round + vi);
      HitBatch hb(m);
      trace_hits(kv, bvh, rb, hb, call);
      std::vector<uint8_t> occ;
      trace_occluded(kv, bvh, rb, occ, call);
      for (size_t i = 0; i < m; ++i) {
        if (hb.prim[i] != invalid_prim && occ[i] == 1) continue;
        if (kv_leaks[vi]++ == 0)
          ADD_FAILURE() << label << " / " << kv.name << " / " << call << " rays per call: leak, "
                        << describe_ray(base + i, rb.rays[i]) << " closest " << describe_hit(hb.at(i)) << " occluded "
                        << int(occ[i]);
      }
    }
  }
  size_t leaks = 0;
  for (size_t vi = 0; vi < variants.size(); ++vi) {
    std::printf("[leak] %-20s %-16s %zu rays, %zu leaks\n", label.c_str(), variants[vi].name.c_str(), n, kv_leaks[vi]);
    leaks += kv_leaks[vi];
  }
  std::printf("[leak-time] %-20s %zu tris, %zu variants x %zu rays: %.1f s\n", label.c_str(), mesh.triangle_count(),
              variants.size(), n, seconds_since(t_start));
  std::fflush(stdout);
  return leaks;
}

}  // namespace rs::test
