// Test helper: runs every traversal kernel variant on a ray set and compares it ray by ray with
// Embree (robust mode). Agreement: same hit/miss, t within 1e-5 relative, the same triangle
// unless two triangles tie at that t (re-intersected in double), and on the same triangle the
// same barycentrics (u, v) within what rounding of the hit point allows (uv_tolerance). The only tolerated hit/miss
// differences are exact boundary ties (hit point on a triangle's outer boundary within
// rounding, or t on tnear/tfar within 1e-5); they are counted and reported. Exceptions where
// Embree is the one off the exact (double-precision) intersection and ours is on it: its t on
// the same triangle is outside the tolerance, or it returned a farther triangle than the one we
// hit inside (compare_hits). Both are counted and printed.
#pragma once
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <tbb/parallel_for.h>
#include "bvh/builder.h"
#include "bvh/bvh8.h"
#include "traverse/research.h"
#include "traverse/embree_oracle.h"
#include "traverse/ray_sets.h"
#include "traverse/traverse.h"

namespace rs::test {

/// One kernel to check: a production kernel (traverse.h) on one ISA with the triangle test its
/// BVH is built for, or a research tuning of a stream kernel (traverse/research.h).
struct KernelVariant {
  std::string name;
  Kernel kernel;
  Isa isa;
  TriangleTest triangle = TriangleTest::watertight;
  IntersectStreamFn research_intersect = nullptr;  ///< set for research tunings only
  OccludedStreamFn research_occluded = nullptr;
  /// The ray-stream kernels (drst, orst): traced in streams of 256..16K rays with an id list.
  bool is_stream() const { return kernel == Kernel::drst || kernel == Kernel::orst; }
  bool watertight() const { return triangle == TriangleTest::watertight; }
  void intersect(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, const HitSoA& hits,
                 TraversalStats* stats = nullptr) const {
    if (research_intersect) research_intersect(bvh, rays, ids, count, hits, stats);
    else intersect_stream(kernel, isa, bvh, rays, ids, count, hits, stats);
  }
  void occluded(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, uint8_t* occ,
                TraversalStats* stats = nullptr) const {
    if (research_occluded) research_occluded(bvh, rays, ids, count, occ, stats);
    else occluded_stream(kernel, isa, bvh, rays, ids, count, occ, stats);
  }
};

/// A mesh's BVH for each triangle test: a variant runs on the one laid out for its test.
struct TestBvhs {
  Bvh8 watertight, moller;
  /// spatial: both trees with spatial splits (SBVH), whose clipped boxes must not lose a hit
  explicit TestBvhs(const TriangleMesh& m, bool spatial = false)
      : watertight(build(m, TriangleTest::watertight, spatial)), moller(build(m, TriangleTest::moller, spatial)) {}
  const Bvh8& operator[](const KernelVariant& kv) const { return kv.watertight() ? watertight : moller; }
  static Bvh8 build(const TriangleMesh& m, TriangleTest t, bool spatial = false) {
    BuildConfig c;
    c.triangle_test = t;
    c.spatial_splits = spatial;
    return build_bvh8(m, c);
  }
};

/// Every production kernel x ISA (scalar single, avx2 single/packet8/drst/orst, avx512
/// single/packet8/packet16/drst/orst) x triangle test this CPU runs, watertight first. Names:
/// "single-avx2", "single-avx2-moller". Variants the CPU lacks are left out here and named by
/// missing_variants() (a visible GTEST_SKIP in traverse_test.cpp).
inline std::vector<KernelVariant> all_kernel_variants(bool with_scalar = true, bool with_stream = true) {
  const std::pair<const char*, Kernel> kernels[] = {{"single", Kernel::single}, {"packet8", Kernel::packet8},
                                                    {"packet16", Kernel::packet16}, {"drst", Kernel::drst},
                                                    {"orst", Kernel::orst}};
  std::vector<KernelVariant> out;
  for (TriangleTest t : {TriangleTest::watertight, TriangleTest::moller})
    for (Isa isa : {Isa::scalar, Isa::avx2, Isa::avx512})
      for (const auto& [kname, k] : kernels) {
        if (isa == Isa::scalar && (k != Kernel::single || !with_scalar)) continue;
        if (isa != Isa::avx512 && k == Kernel::packet16) continue;
        KernelVariant v{std::string(kname) + "-" + isa_name(isa) + (t == TriangleTest::moller ? "-moller" : ""), k, isa, t};
        if (!with_stream && v.is_stream()) continue;
        out.push_back(v);
      }
  return out;
}
inline std::vector<KernelVariant> kernel_variants(bool with_scalar = true, bool with_stream = true) {
  std::vector<KernelVariant> out;
  for (const KernelVariant& v : all_kernel_variants(with_scalar, with_stream))
    if (kernel_available(v.kernel, v.isa)) out.push_back(v);
  return out;
}
/// Names of the variants kernel_variants() leaves out on this CPU ("" if none).
inline std::string missing_variants() {
  std::string s;
  for (const KernelVariant& v : all_kernel_variants())
    if (!kernel_available(v.kernel, v.isa)) s += (s.empty() ? "" : ", ") + v.name;
  return s;
}

/// The research tunings of DRST and ORST (traverse/research.h) on this CPU's ISAs; `extremes`:
/// only each kernel's first two, which take every path (no stream fallback at all; nothing but
/// the fallback, no prefetch, scalar partition).
inline std::vector<KernelVariant> research_kernel_variants(bool extremes, TriangleTest t = TriangleTest::watertight) {
  std::vector<KernelVariant> out;
  int seen[2][3] = {};
  for (const research::StreamVariant& r : research::stream_variants()) {
    int& n = seen[r.kernel == Kernel::orst][int(r.isa)];
    if (extremes && n >= 2) continue;
    ++n;
    out.push_back({r.name + (t == TriangleTest::moller ? " moller" : ""), r.kernel, r.isa, t, r.intersect, r.occluded});
  }
  return out;
}

/// Ray vs one triangle in double: t of the plane hit and the signed distance of that point to
/// the triangle's boundary (> 0 inside).
struct TriCheck {
  bool parallel = true;
  double t = 0, edge_dist = -1e300, scale = 0;
  double cos_dir = 0;  ///< |cos| between the ray direction (in t units) and the plane normal, times |dir|
  double alt1 = 0, alt2 = 0;  ///< altitudes onto v1 and v2 (barycentric u, v = distance / altitude)
  double u = 0, v = 0;        ///< barycentrics of v1 and v2 at the exact hit point
};

inline TriCheck check_triangle(const TriangleMesh& m, uint32_t prim, const Ray& r) {
  struct D3 { double x, y, z; };
  auto d3 = [](Vec3 v) { return D3{v.x, v.y, v.z}; };
  auto sub = [](D3 a, D3 b) { return D3{a.x - b.x, a.y - b.y, a.z - b.z}; };
  auto crs = [](D3 a, D3 b) { return D3{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; };
  auto dt = [](D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; };
  auto len = [&](D3 a) { return std::sqrt(dt(a, a)); };
  const D3 p0 = d3(m.vertex(prim, 0)), p1 = d3(m.vertex(prim, 1)), p2 = d3(m.vertex(prim, 2));
  const D3 o = d3(r.org), d = d3(r.dir);
  const D3 n = crs(sub(p1, p0), sub(p2, p0));
  TriCheck c;
  const double den = dt(n, d);
  const double area2 = len(n);
  if (den == 0.0 || area2 == 0.0) return c;
  c.parallel = false;
  c.cos_dir = std::fabs(den) / area2;
  c.t = dt(n, sub(p0, o)) / den;
  const D3 x{o.x + d.x * c.t, o.y + d.y * c.t, o.z + d.z * c.t};
  // signed distance to each edge line within the plane: barycentric * height
  const D3 pts[3] = {p0, p1, p2};
  c.edge_dist = 1e300;
  for (int i = 0; i < 3; ++i) {
    const D3 a = pts[(i + 1) % 3], b = pts[(i + 2) % 3];
    const double bary = dt(crs(sub(b, a), sub(x, a)), n) / (area2 * area2);
    c.edge_dist = std::min(c.edge_dist, bary * area2 / len(sub(b, a)));
    if (i == 1) c.u = bary;
    if (i == 2) c.v = bary;
  }
  c.alt1 = area2 / len(sub(p2, p0));
  c.alt2 = area2 / len(sub(p1, p0));
  double s = std::max({std::fabs(o.x), std::fabs(o.y), std::fabs(o.z), std::fabs(x.x), std::fabs(x.y), std::fabs(x.z)});
  for (const D3& p : pts) s = std::max({s, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  c.scale = s;
  return c;
}

/// Outcome of one comparison of a kernel with the oracle on one ray set.
struct SetReport {
  size_t rays = 0, hits = 0;
  size_t ties = 0;       ///< hit/miss (or occluded) differences that are exact boundary ties
  size_t prim_ties = 0;  ///< both hit at the same t, different triangles (shared edges/vertices)
  size_t mismatches = 0;
  /// Kinds of closest-hit mismatch: hit/miss, another triangle, t out of tolerance on the same
  /// triangle; for the last, the largest relative error of kernel and Embree t against the
  /// double-precision plane intersection.
  size_t mism_hit = 0, mism_prim = 0, mism_t = 0, mism_uv = 0;
  double worst_t_kernel = 0, worst_t_embree = 0;
  /// Embree off the exact (double) result where ours is on it: its t on the same triangle, or
  /// a nearer triangle it missed (compare_hits).
  size_t embree_t_off = 0;
  std::string first_embree_t_off;
  std::string first;      ///< the first mismatch, printable
  std::string first_tie;  ///< the first boundary tie, printable
};

inline std::string describe_ray(size_t i, const Ray& r) {
  char buf[320];
  std::snprintf(buf, sizeof buf, "ray %zu org (%.9g, %.9g, %.9g) dir (%.9g, %.9g, %.9g) tnear %.9g tfar %.9g", i,
                r.org.x, r.org.y, r.org.z, r.dir.x, r.dir.y, r.dir.z, r.tnear, r.tfar);
  return buf;
}
inline std::string describe_hit(const Hit& h) {
  if (!h.hit()) return "miss";
  char buf[128];
  std::snprintf(buf, sizeof buf, "hit t %.9g u %.6g v %.6g prim %u", h.t, h.u, h.v, h.prim);
  return buf;
}

/// Tolerances. t: 1e-5 relative, plus the float resolution of the coordinates (4 ulps of
/// the coordinate scale) divided by the cosine between ray and triangle plane, which is how
/// far t moves when the plane moves by that much (grazing rays are ill-conditioned).
/// Points within 1e-5 of the coordinate scale of a triangle's boundary, plus the distance the
/// hit point moves along the ray within the t tolerance, are boundary ties.
inline double t_tolerance(double t, const Ray&, const TriCheck& c) {
  return 1e-5 * std::fabs(t) + 4.8e-7 * c.scale / std::max(1e-30, c.cos_dir);
}
inline double edge_tolerance(const Ray& r, const TriCheck& c) {
  return 1e-5 * c.scale + t_tolerance(c.t, r, c) * double(length(r.dir));
}
/// Barycentric tolerance: 1e-5, plus how far u (or v) moves when the hit point moves by twice
/// the edge tolerance across an altitude (tiny or thin triangles far from the origin).
inline double uv_tolerance(const Ray& r, const TriCheck& c, double altitude) {
  return 1e-5 + 2.0 * edge_tolerance(r, c) / std::max(1e-300, altitude);
}
inline bool boundary_tie(const TriCheck& c, const Ray& r) {
  return !c.parallel && std::fabs(c.edge_dist) <= edge_tolerance(r, c);
}
inline bool near_bounds(double t, const Ray& r, const TriCheck& c) {
  return std::fabs(t - r.tnear) <= t_tolerance(t, r, c) || std::fabs(t - r.tfar) <= t_tolerance(t, r, c);
}
inline std::string describe_check(const TriCheck& c) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "[double: t %.9g u %.6g v %.6g edge_dist %.3g scale %.3g cos %.3g]", c.t, c.u, c.v,
                c.edge_dist, c.scale, c.cos_dir);
  return buf;
}

/// Adds chunk report b (of rays after a's) to a; first/first_tie stay the lowest ray's.
inline void merge_report(SetReport& a, const SetReport& b) {
  a.hits += b.hits;
  a.ties += b.ties;
  a.prim_ties += b.prim_ties;
  a.mismatches += b.mismatches;
  a.mism_hit += b.mism_hit;
  a.mism_prim += b.mism_prim;
  a.mism_t += b.mism_t;
  a.mism_uv += b.mism_uv;
  a.embree_t_off += b.embree_t_off;
  if (a.first_embree_t_off.empty()) a.first_embree_t_off = b.first_embree_t_off;
  a.worst_t_kernel = std::max(a.worst_t_kernel, b.worst_t_kernel);
  a.worst_t_embree = std::max(a.worst_t_embree, b.worst_t_embree);
  if (a.first.empty()) a.first = b.first;
  if (a.first_tie.empty()) a.first_tie = b.first_tie;
}

/// Compares closest hits; `ours` and `ref` are per ray. Parallel over chunks of rays, the
/// chunk reports merged in ray order, so the report is the same as a serial loop's.
inline SetReport compare_hits(const std::vector<Ray>& rays, const HitBatch& ours, const std::vector<Hit>& ref,
                              const TriangleMesh& m) {
  constexpr size_t chunk = 16384;
  std::vector<SetReport> parts((rays.size() + chunk - 1) / chunk);
  tbb::parallel_for(size_t(0), parts.size(), [&](size_t c) {
    SetReport& rep = parts[c];
    for (size_t i = c * chunk; i < std::min(rays.size(), (c + 1) * chunk); ++i) {
      const Ray& r = rays[i];
      const Hit o = ours.at(i), e = ref[i];
      rep.hits += e.hit();
      // Fast path for the common agreement (both miss, or the same triangle with t within
      // 1e-5 relative): t_tolerance below is never smaller, so this decides nothing differently.
      if (o.hit() == e.hit() &&
          (!o.hit() || (o.prim == e.prim && std::fabs(double(o.t) - double(e.t)) <= 1e-5 * std::fabs(double(e.t)) &&
                        std::fabs(double(o.u) - double(e.u)) <= 1e-5 && std::fabs(double(o.v) - double(e.v)) <= 1e-5)))
        continue;
      bool ok = true, tie = false;
      std::string detail;
      // counts an Embree-off exception (see SetReport::embree_t_off), printing the first
      const auto embree_off = [&](const std::string& check) {
        ++rep.embree_t_off;
        if (rep.first_embree_t_off.empty())
          rep.first_embree_t_off = describe_ray(i, r) + ": kernel " + describe_hit(o) + ", embree " + describe_hit(e) + check;
      };
      if (o.hit() != e.hit()) {
        const Hit& h = o.hit() ? o : e;
        const TriCheck c = check_triangle(m, h.prim, r);
        tie = boundary_tie(c, r) || near_bounds(h.t, r, c);
        ok = tie;
        rep.mism_hit += !ok;
        detail = describe_check(c);
      } else if (o.hit()) {
        const TriCheck co = check_triangle(m, o.prim, r), ce = check_triangle(m, e.prim, r);
        const double dt = std::fabs(double(o.t) - double(e.t));
        if (o.prim != e.prim) {
          // two triangles: each float t is uncertain by its own triangle's tolerance (a grazing
          // one's by much more: seen with cos 3e-4 on macross-city-diorama, where the Moller t
          // of the grazing triangle came out 4e-4 in front of the other's, behind it exactly)
          tie = dt <= t_tolerance(e.t, r, ce) + t_tolerance(o.t, r, co) && !co.parallel && !ce.parallel &&
                std::fabs(co.t - ce.t) <= t_tolerance(ce.t, r, ce) + t_tolerance(co.t, r, co) &&
                co.edge_dist >= -edge_tolerance(r, co) && ce.edge_dist >= -edge_tolerance(r, ce);
          // a triangle behind the other one, reached only through a boundary tie of the nearer
          rep.prim_ties += tie;
          if (tie) tie = false;  // a same-t tie is agreement, not a boundary tie
          else ok = tie = o.t < e.t ? boundary_tie(co, r) || near_bounds(o.t, r, co)
                                    : boundary_tie(ce, r) || near_bounds(e.t, r, ce);
          // Ours is nearer and exact: inside its triangle, t within tolerance of the exact one
          // and in [tnear, tfar], and nearer than Embree's triangle in exact arithmetic. Embree
          // missed that hit (seen with a grazing triangle, cos 2.5e-4, on macross-city-diorama),
          // so agreeing with it is no criterion; counted with the t exception below.
          if (!ok && o.t < e.t && !co.parallel && !ce.parallel && co.edge_dist > 0.0 && co.t < ce.t &&
              co.t >= r.tnear && co.t <= r.tfar && std::fabs(double(o.t) - co.t) <= t_tolerance(co.t, r, co)) {
            ok = true;
            tie = false;
            embree_off(" kernel " + describe_check(co) + " embree " + describe_check(ce));
          }
        } else {
          ok = dt <= t_tolerance(e.t, r, ce);
          // Same triangle, but Embree's own t is outside the tolerance of the exact (double)
          // plane intersection while ours is inside it: Embree is the one off (grazing rays,
          // cos ~1e-5, where its t moves by tenths), so agreeing with it is no criterion.
          // Counted and reported, never applied when our t is off the exact value too.
          if (!ok && std::fabs(double(e.t) - ce.t) > t_tolerance(ce.t, r, ce) &&
              std::fabs(double(o.t) - ce.t) <= t_tolerance(ce.t, r, ce)) {
            ok = true;
            embree_off(" " + describe_check(ce));
          }
          // the barycentrics of the same triangle, within what the hit point's rounding allows;
          // as for t, Embree off the exact ones where ours are on them is an exception (its
          // Plucker products underflow to 0 on triangles of 1e-5 size)
          const auto uv_near = [&](const Hit& h) {
            return std::fabs(double(h.u) - ce.u) <= uv_tolerance(r, ce, ce.alt1) &&
                   std::fabs(double(h.v) - ce.v) <= uv_tolerance(r, ce, ce.alt2);
          };
          const bool uv_ok = std::fabs(double(o.u) - double(e.u)) <= uv_tolerance(r, ce, ce.alt1) &&
                             std::fabs(double(o.v) - double(e.v)) <= uv_tolerance(r, ce, ce.alt2);
          if (ok && !uv_ok && uv_near(o) && !uv_near(e)) {
            embree_off(" barycentrics " + describe_check(ce));
          } else if (ok && !uv_ok) {
            ok = false;
            ++rep.mism_uv;
          } else if (!ok) {
            ++rep.mism_t;
            rep.worst_t_kernel = std::max(rep.worst_t_kernel, std::fabs(double(o.t) - co.t) / std::fabs(co.t));
            rep.worst_t_embree = std::max(rep.worst_t_embree, std::fabs(double(e.t) - ce.t) / std::fabs(ce.t));
          }
        }
        if (!ok && o.prim != e.prim) ++rep.mism_prim;
        detail = "kernel " + describe_check(co) + " embree " + describe_check(ce);
      }
      rep.ties += tie;
      if (tie && rep.first_tie.empty())
        rep.first_tie = describe_ray(i, r) + ": kernel " + describe_hit(o) + ", embree " + describe_hit(e) + " " + detail;
      if (!ok) {
        if (rep.mismatches == 0)
          rep.first = describe_ray(i, r) + ": kernel " + describe_hit(o) + ", embree " + describe_hit(e) + " " + detail;
        ++rep.mismatches;
      }
    }
  });
  SetReport rep;
  rep.rays = rays.size();
  for (const SetReport& p : parts) merge_report(rep, p);
  return rep;
}

/// Compares occlusion; on a difference the closest hits of both sides (in [tnear, tfar])
/// decide whether it is a boundary tie.
template <class OursClosest>
SetReport compare_occluded(const std::vector<Ray>& rays, const std::vector<uint8_t>& ours, const std::vector<uint8_t>& ref,
                           const TriangleMesh& m, const EmbreeScene& emb, OursClosest ours_closest) {
  SetReport rep;
  rep.rays = rays.size();
  for (size_t i = 0; i < rays.size(); ++i) {
    rep.hits += ref[i];
    if (ours[i] == ref[i]) continue;
    const Ray& r = rays[i];
    const Hit h = ref[i] ? emb.intersect(r) : ours_closest(r);
    const TriCheck c = h.hit() ? check_triangle(m, h.prim, r) : TriCheck{};
    const bool tie = h.hit() && (boundary_tie(c, r) || near_bounds(h.t, r, c));
    rep.ties += tie;
    if (tie && rep.first_tie.empty())
      rep.first_tie = describe_ray(i, r) + ": kernel " + (ours[i] ? "occluded" : "not occluded") + " (closest " +
                      describe_hit(h) + " " + describe_check(c) + ")";
    if (!tie) {
      if (rep.mismatches == 0)
        rep.first = describe_ray(i, r) + ": kernel " + (ours[i] ? "occluded" : "not occluded") + ", embree " +
                    (ref[i] ? "occluded" : "not occluded") + " (closest " + describe_hit(h) + " " + describe_check(c) +
                    ", embree closest " + describe_hit(emb.intersect(r)) + ")";
      ++rep.mismatches;
    }
  }
  return rep;
}

}  // namespace rs::test
