#include "bvh/tri_block.h"
#include <immintrin.h>
#include <cstring>
#include <limits>

namespace rs {

namespace {

/// Lane j of the four triangles' vertex k, coordinate a, in double (t is zero-padded to 4).
__m256d coord(const Vec3 (&t)[4][3], int k, int a) {
  return _mm256_cvtps_pd(_mm_setr_ps(t[0][k][a], t[1][k][a], t[2][k][a], t[3][k][a]));
}

void put(float (&dst)[4], __m256d x) { _mm_storeu_ps(dst, _mm256_cvtpd_ps(x)); }

struct V3d {
  __m256d x, y, z;
  __m256d operator[](int a) const { return a == 0 ? x : (a == 1 ? y : z); }
  V3d operator-(const V3d& o) const { return {x - o.x, y - o.y, z - o.z}; }
  __m256d dot(const V3d& o) const { return x * o.x + y * o.y + z * o.z; }
  V3d cross(const V3d& o) const {
    return {_mm256_fmsub_pd(y, o.z, z * o.y), _mm256_fmsub_pd(z, o.x, x * o.z), _mm256_fmsub_pd(x, o.y, y * o.x)};
  }
};

}  // namespace

void write_block(TriBlock4& b, const Vec3 (*v)[3], int n, TriangleTest test) {
  // In double from the float vertices, four triangles at once: the differences are exact
  // there and the products nearly so, which keeps the normal accurate for slivers, where
  // float cross products of two nearly parallel edges lose most of their bits.
  Vec3 t[4][3] = {};
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < 3; ++k) t[j][k] = v[j][k];
  V3d p[3];
  for (int k = 0; k < 3; ++k) p[k] = {coord(t, k, 0), coord(t, k, 1), coord(t, k, 2)};
  const V3d e1 = p[1] - p[0], e2 = p[2] - p[0];
  V3d nv = e1.cross(e2);
  for (int a = 0; a < 3; ++a) put(b.p[0][a], p[0][a]);
  if (test == TriangleTest::watertight) {
    for (int k = 1; k < 3; ++k)
      for (int a = 0; a < 3; ++a) put(b.p[k][a], p[k][a]);
    const __m256d nn = nv.dot(nv);
    // Nearly collinear ("cap") triangles: even at the corner opposite the longest edge, where
    // the two edges meet at 60 degrees or more in a well-shaped triangle, |p x q|^2 < 1e-3
    // |p|^2 |q|^2. A unit normal rounded to float is then off by enough that t from the plane
    // loses more than a few ulps for hits far from the anchor vertex (2e-6 relative seen on
    // test slivers). |p x q|^2 is twice the area squared at every corner, so nn serves; p and
    // q are the two shorter edges.
    // squared lengths of the edges opposite vertex 0, 1, 2 (e2 and e1 are the last two, up to sign)
    const V3d d0 = p[2] - p[1];
    const __m256d l0 = d0.dot(d0), l1 = e2.dot(e2), l2 = e1.dot(e1);
    const __m256d longest = _mm256_max_pd(l0, _mm256_max_pd(l1, l2));
    const __m256d shorter = _mm256_blendv_pd(_mm256_blendv_pd(l0 * l1, l0 * l2, _mm256_cmp_pd(l1, longest, _CMP_EQ_OQ)),
                                             l1 * l2, _mm256_cmp_pd(l0, longest, _CMP_EQ_OQ));
    // no float normal gives t to a few ulps for degenerate, non-finite or cap triangles: NaN
    // sends the kernels to their exact path
    const __m256d usable = _mm256_and_pd(
        _mm256_and_pd(_mm256_cmp_pd(nn, _mm256_setzero_pd(), _CMP_GT_OQ),
                      _mm256_cmp_pd(nn, _mm256_set1_pd(std::numeric_limits<double>::max()), _CMP_LE_OQ)),
        _mm256_cmp_pd(nn, _mm256_set1_pd(1e-3) * shorter, _CMP_NLT_UQ));
    const __m256d inv = _mm256_set1_pd(1.0) / _mm256_sqrt_pd(nn);
    const __m256d nan = _mm256_set1_pd(std::numeric_limits<double>::quiet_NaN());
    nv = {_mm256_blendv_pd(nan, nv.x * inv, usable), _mm256_blendv_pd(nan, nv.y * inv, usable),
          _mm256_blendv_pd(nan, nv.z * inv, usable)};
  } else {
    // Embree's Triangle4 edges, in float: e1 = v0 - v1, e2 = v2 - v0
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < 4; ++j) {
        b.p[1][a][j] = t[j][0][a] - t[j][1][a];
        b.p[2][a][j] = t[j][2][a] - t[j][0][a];
      }
  }
  // unused slots: all zeros
  const __m256d used = _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_set1_epi64x(n), _mm256_setr_epi64x(0, 1, 2, 3)));
  put(b.n[0], _mm256_and_pd(nv.x, used));
  put(b.n[1], _mm256_and_pd(nv.y, used));
  put(b.n[2], _mm256_and_pd(nv.z, used));
}

void write_triangle(TriBlock4& b, int j, Vec3 v0, Vec3 v1, Vec3 v2, TriangleTest test) {
  const Vec3 v[1][3] = {{v0, v1, v2}};
  TriBlock4 one{};
  write_block(one, v, 1, test);
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) b.p[k][a][j] = one.p[k][a][0];
  for (int a = 0; a < 3; ++a) b.n[a][j] = one.n[a][0];
}

bool holds_triangle(const TriBlock4& b, int j, Vec3 v0, Vec3 v1, Vec3 v2, TriangleTest test) {
  TriBlock4 ref{};
  write_triangle(ref, j, v0, v1, v2, test);
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a)
      if (std::memcmp(&ref.p[k][a][j], &b.p[k][a][j], sizeof(float)) != 0) return false;
  for (int a = 0; a < 3; ++a)
    if (std::memcmp(&ref.n[a][j], &b.n[a][j], sizeof(float)) != 0) return false;
  return true;
}

}  // namespace rs
