// White-box tests of the spatial split search (src/bvh/spatial_split.h): the cost and child
// bounds find_spatial estimates from its bins must be those of the partition it leads to.
#include "bvh/spatial_split.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <vector>
#include "bvh/prim_ref.h"
#include "bvh/test_meshes.h"

namespace rs::bvh_detail {
namespace {

/// Long thin triangles over overlapping x ranges (0.1 (i mod 5) + [0, 0.5]): every spatial
/// split plane in x cuts many of them, and the bins left of a plane hold mostly their pieces.
TriangleMesh long_triangles() {
  TriangleMesh m;
  for (int i = 0; i < 100; ++i) {
    const float x0 = float(i % 5) * 0.1f, x1 = x0 + 0.5f, y = float(i) / 100.0f, z = float(i % 7) / 7.0f;
    test::add_triangle(m, {x0, y, z}, {x1, y + 0.3f, z + 0.2f}, {x1, y, z + 0.01f});
  }
  return m;
}

/// One reference per triangle with room for as many more, as the builder lays them out.
std::vector<PrimRef> refs_of(const TriangleMesh& m, PrimInfo& info) {
  std::vector<PrimRef> refs(2 * m.triangle_count());
  info = PrimInfo{};
  for (uint32_t t = 0; t < m.triangle_count(); ++t) {
    Box4 b;
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = m.vertex(t, k);
      b.extend(_mm_setr_ps(p.x, p.y, p.z, 0.0f));
    }
    refs[t] = make_prim_ref(b, t);
    info.add(refs[t]);
  }
  info.end = m.triangle_count();
  info.cap = refs.size();
  return refs;
}

/// |a - b| on each axis's lo and hi, relative to the extent of a.
float box_distance(const Box4& a, const Box4& b) {
  float worst = 0.0f;
  for (int i = 0; i < 3; ++i) {
    const float ext = std::max(a.hi_at(i) - a.lo_at(i), 1e-30f);
    worst = std::max({worst, std::abs(a.lo_at(i) - b.lo_at(i)) / ext, std::abs(a.hi_at(i) - b.hi_at(i)) / ext});
  }
  return worst;
}

/// The best spatial split of all of long_triangles()' references, applied.
struct SplitLongTriangles {
  TriangleMesh m = long_triangles();
  PrimInfo info, left, right;
  std::vector<PrimRef> refs = refs_of(m, info);
  Split s = find_spatial(refs.data(), info, m);
  SplitLongTriangles() {
    if (s.kind == SplitKind::spatial) partition_spatial(refs.data(), info, s, m, left, right);
  }
};

TEST(SpatialSplit, EstimateMatchesThePartition) {
  const SplitLongTriangles x;
  const Split& s = x.s;
  const PrimInfo &info = x.info, &left = x.left, &right = x.right;
  ASSERT_EQ(s.kind, SplitKind::spatial);
  EXPECT_EQ(left.size(), s.left_count);
  EXPECT_EQ(right.size(), s.right_count);
  EXPECT_GT(left.size() + right.size(), info.size());  // the long triangles were split
  // the bins' chained clips and the partition's single clip agree up to their padding
  EXPECT_LT(box_distance(left.geom, s.left_box), 1e-3f);
  EXPECT_LT(box_distance(right.geom, s.right_box), 1e-3f);
  const double actual = half_area(left.geom) * sah_blocks(left.size()) + half_area(right.geom) * sah_blocks(right.size());
  EXPECT_NEAR(s.sah, actual, 1e-3 * actual);
}

TEST(SpatialSplit, PiecesCoverTheLongTrianglesOnBothSides) {
  const SplitLongTriangles x;
  const TriangleMesh& m = x.m;
  const std::vector<PrimRef>& refs = x.refs;
  const Split& s = x.s;
  const PrimInfo &left = x.left, &right = x.right;
  ASSERT_EQ(s.kind, SplitKind::spatial);
  // a triangle referenced on both sides: its two pieces meet at the plane and together span
  // the triangle's extent on the split axis
  size_t both = 0;
  for (size_t i = left.begin; i < left.end; ++i)
    for (size_t j = right.begin; j < right.end; ++j) {
      if (refs[i].prim() != refs[j].prim()) continue;
      ++both;
      const Box4 l = refs[i].box(), r = refs[j].box();
      const uint32_t t = refs[i].prim();
      float lo = 1e30f, hi = -1e30f;
      for (int k = 0; k < 3; ++k) {
        const Vec3 p = m.vertex(t, k);
        const float c = s.axis == 0 ? p.x : (s.axis == 1 ? p.y : p.z);
        lo = std::min(lo, c), hi = std::max(hi, c);
      }
      EXPECT_FLOAT_EQ(l.lo_at(s.axis), lo);
      EXPECT_FLOAT_EQ(r.hi_at(s.axis), hi);
      EXPECT_NEAR(l.hi_at(s.axis), s.plane, 1e-5f);
      EXPECT_NEAR(r.lo_at(s.axis), s.plane, 1e-5f);
    }
  EXPECT_GT(both, 0u);
}

}  // namespace
}  // namespace rs::bvh_detail
