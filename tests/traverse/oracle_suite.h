// Test helper: the Embree oracle suite for one mesh (camera, diffuse, shadow and adversarial
// ray sets, every kernel variant, closest and any hit), and the closed-mesh leak check.
// Shared by the unit subset (tests/traverse) and the full sets (tests/oracle, label full).
#pragma once
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>
#include <cstdio>
#include <cstdlib>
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

/// Traces a batch with one kernel variant, in parallel chunks through the stream API.
inline void trace_hits(const KernelVariant& kv, const Bvh8& bvh, const RayBatch& rb, HitBatch& hb) {
  const RaySoA rs = rb.soa();
  const HitSoA hs = hb.soa();
  parallel_chunks(rb.size(), [&](size_t b, size_t e) {
    intersect_stream(kv.kernel, kv.isa, bvh, offset(rs, b), nullptr, e - b, offset(hs, b));
  });
}
inline void trace_occluded(const KernelVariant& kv, const Bvh8& bvh, const RayBatch& rb, std::vector<uint8_t>& occ) {
  const RaySoA rs = rb.soa();
  occ.assign(rb.size(), 2);
  parallel_chunks(rb.size(), [&](size_t b, size_t e) {
    occluded_stream(kv.kernel, kv.isa, bvh, offset(rs, b), nullptr, e - b, occ.data() + b);
  });
}

/// Closest hit of one ray with the same kernel variant (for the occlusion tie analysis).
inline Hit closest_with(const KernelVariant& kv, const Bvh8& bvh, const Ray& r) {
  RayBatch rb;
  rb.rays = {r};
  rb.finish();
  HitBatch hb(1);
  intersect_stream(kv.kernel, kv.isa, bvh, rb.soa(), nullptr, 1, hb.soa());
  return hb.at(0);
}

struct NamedRays {
  std::string name;
  std::vector<Ray> rays;
};

/// The standard ray sets for a mesh: camera, diffuse, shadow, then each adversarial set.
inline std::vector<NamedRays> make_ray_sets(const TriangleMesh& m, const Scene* scene, const Camera& cam,
                                            const EmbreeScene& emb, size_t n, uint64_t seed, bool adversarial = true) {
  const Bbox3 b = mesh_bounds(m);
  const float eps = 1e-4f * length(b.extent());
  std::vector<NamedRays> sets;
  sets.push_back({"camera", camera_rays(cam, n, seed)});
  const std::vector<SurfacePoint> pts = first_hits(emb, m, sets[0].rays);
  sets.push_back({"diffuse", diffuse_rays(pts, n, eps, seed + 1)});
  sets.push_back({"shadow", shadow_rays(pts, scene, b, n, eps, seed + 2)});
  if (adversarial)
    for (const std::string& a : adversarial_set_names()) sets.push_back({a, adversarial_rays(a, m, emb, n, seed + 3)});
  return sets;
}

/// Checks every kernel variant against Embree on every set. max_tie_fraction bounds the
/// boundary ties of the camera, diffuse and shadow sets (0 for closed meshes).
inline void run_oracle_suite(const std::string& label, const TriangleMesh& mesh, const Scene* scene, const Camera& cam,
                             size_t n, uint64_t seed, double max_tie_fraction = 1e-3, bool adversarial = true) {
  const Bvh8 bvh = build_bvh8(mesh);
  const EmbreeScene emb(mesh, /*robust=*/true);
  const std::vector<KernelVariant> variants = kernel_variants();
  ASSERT_FALSE(variants.empty());
  for (const NamedRays& set : make_ray_sets(mesh, scene, cam, emb, n, seed, adversarial)) {
    if (set.rays.empty()) continue;
    RayBatch rb;
    rb.rays = set.rays;
    rb.finish();
    std::vector<Hit> ref(rb.size());
    std::vector<uint8_t> ref_occ(rb.size());
    parallel_chunks(rb.size(), [&](size_t b, size_t e) {
      for (size_t i = b; i < e; ++i) {
        ref[i] = emb.intersect(rb.rays[i]);
        ref_occ[i] = emb.occluded(rb.rays[i]);
      }
    });
    for (const KernelVariant& kv : variants) {
      HitBatch hb(rb.size());
      trace_hits(kv, bvh, rb, hb);
      const SetReport rh = compare_hits(rb.rays, hb, ref, mesh);
      std::vector<uint8_t> occ;
      trace_occluded(kv, bvh, rb, occ);
      const SetReport ro = compare_occluded(rb.rays, occ, ref_occ, mesh, emb,
                                            [&](const Ray& r) { return closest_with(kv, bvh, r); });
      std::printf("[oracle] %-16s %-12s %-15s %7zu rays hits %7zu same-t %5zu ties %4zu mism %zu | occl %7zu ties %4zu mism %zu\n",
                  label.c_str(), set.name.c_str(), kv.name.c_str(), rh.rays, rh.hits, rh.prim_ties, rh.ties,
                  rh.mismatches, ro.hits, ro.ties, ro.mismatches);
      if (std::getenv("RS_ORACLE_VERBOSE")) {
        if (!rh.first_tie.empty()) std::printf("  first intersect tie: %s\n", rh.first_tie.c_str());
        if (!ro.first_tie.empty()) std::printf("  first occluded tie: %s\n", ro.first_tie.c_str());
      }
      EXPECT_EQ(rh.mismatches, 0u) << label << " / " << set.name << " / " << kv.name << " intersect: " << rh.first;
      EXPECT_EQ(ro.mismatches, 0u) << label << " / " << set.name << " / " << kv.name << " occluded: " << ro.first;
      // Adversarial sets touch silhouette vertices/edges and run inside face planes on purpose:
      // there hit/miss is decided by rounding for every algorithm, so ties are only reported.
      if (set.name == "camera" || set.name == "diffuse" || set.name == "shadow") {
        EXPECT_LE(double(rh.ties), max_tie_fraction * double(rh.rays)) << label << " / " << set.name << " / " << kv.name << ": " << rh.first_tie;
        EXPECT_LE(double(ro.ties), max_tie_fraction * double(ro.rays)) << label << " / " << set.name << " / " << kv.name << ": " << ro.first_tie;
      }
    }
  }
}

/// Closed-mesh leak check: rays from random points inside `inside` (a box strictly inside the
/// closed mesh) in random directions, and rays from outside aimed at such points, must all
/// hit, for every kernel variant. Returns the number of leaks (and reports the first).
inline size_t count_leaks(const std::string& label, const TriangleMesh& mesh, const Bbox3& inside, size_t n,
                          uint64_t seed) {
  const Bvh8 bvh = build_bvh8(mesh);
  const Bbox3 b = mesh_bounds(mesh);
  const float diag = length(b.extent());
  size_t leaks = 0;
  constexpr size_t batch = 1 << 20;
  for (const KernelVariant& kv : kernel_variants()) {
    size_t kv_leaks = 0;
    for (size_t base = 0; base < n; base += batch) {
      const size_t m = std::min(batch, n - base);
      RayBatch rb;
      rb.rays.resize(m);
      parallel_chunks(m, [&](size_t bgn, size_t end) {
        for (size_t i = bgn; i < end; ++i) {
          TestRng rng(seed * 0x100000000ull + base + i);
          const Vec3 e = inside.extent();
          const Vec3 p{inside.lo.x + rng.uniform() * e.x, inside.lo.y + rng.uniform() * e.y, inside.lo.z + rng.uniform() * e.z};
          if (i & 1) {
            rb.rays[i] = Ray{p, 0.0f, rng.unit_vector(), inf};
          } else {
            const Vec3 o = b.center() + rng.unit_vector() * diag * 2.0f;
            rb.rays[i] = Ray{o, 0.0f, p - o, inf};
          }
        }
      });
      rb.finish();
      HitBatch hb(m);
      trace_hits(kv, bvh, rb, hb);
      std::vector<uint8_t> occ;
      trace_occluded(kv, bvh, rb, occ);
      for (size_t i = 0; i < m; ++i) {
        if (hb.prim[i] != invalid_prim && occ[i]) continue;
        if (kv_leaks++ == 0)
          ADD_FAILURE() << label << " / " << kv.name << ": leak, " << describe_ray(base + i, rb.rays[i])
                        << " closest " << describe_hit(hb.at(i)) << " occluded " << int(occ[i]);
      }
    }
    std::printf("[leak] %-20s %-16s %zu rays, %zu leaks\n", label.c_str(), kv.name.c_str(), n, kv_leaks);
    leaks += kv_leaks;
  }
  return leaks;
}

}  // namespace rs::test
