#include "bvh/tri_block.h"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace rs {

namespace {

void put(float (&dst)[3][4], int j, double x, double y, double z) {
  dst[0][j] = float(x);
  dst[1][j] = float(y);
  dst[2][j] = float(z);
}

/// Nearly collinear ("cap") triangles: even at the corner opposite the longest edge, where the
/// two edges meet at 60 degrees or more in a well-shaped triangle, |p x q|^2 < 1e-3 |p|^2 |q|^2.
/// A unit normal rounded to float is then off by enough that t from the plane loses more than
/// a few ulps for hits far from the anchor vertex (2e-6 relative seen on test slivers).
/// |p x q|^2 is twice the area squared at every corner, so the normal's nn serves; p and q
/// are the two shorter edges.
bool is_cap(Vec3 v0, Vec3 v1, Vec3 v2, double nn) {
  const Vec3 v[3] = {v0, v1, v2};
  double len[3];  // squared length of the edge opposite vertex i
  for (int i = 0; i < 3; ++i) {
    const Vec3 a = v[(i + 1) % 3], b = v[(i + 2) % 3];
    const double d[3] = {double(b.x) - a.x, double(b.y) - a.y, double(b.z) - a.z};
    len[i] = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  }
  const double longest = std::max({len[0], len[1], len[2]});
  const double shorter = len[0] == longest ? len[1] * len[2] : (len[1] == longest ? len[0] * len[2] : len[0] * len[1]);
  return nn < 1e-3 * shorter;
}

}  // namespace

void write_triangle(TriBlock4& b, int j, Vec3 v0, Vec3 v1, Vec3 v2, TriangleTest test) {
  // The normal in double from the float vertices: the differences are exact there and the
  // products nearly so, which keeps it accurate for slivers, where float cross products of
  // two nearly parallel edges lose most of their bits.
  const double e1[3] = {double(v1.x) - v0.x, double(v1.y) - v0.y, double(v1.z) - v0.z};
  const double e2[3] = {double(v2.x) - v0.x, double(v2.y) - v0.y, double(v2.z) - v0.z};
  double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  put(b.p[0], j, v0.x, v0.y, v0.z);
  if (test == TriangleTest::watertight) {
    put(b.p[1], j, v1.x, v1.y, v1.z);
    put(b.p[2], j, v2.x, v2.y, v2.z);
    const double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (!(nn > 0.0) || !std::isfinite(nn) || is_cap(v0, v1, v2, nn)) {
      // no float normal gives t to a few ulps here: NaN sends the kernels to their exact path
      for (double& c : n) c = std::numeric_limits<double>::quiet_NaN();
    } else {
      const double inv = 1.0 / std::sqrt(nn);
      for (double& c : n) c *= inv;
    }
  } else {
    // Embree's Triangle4 edges, in float: e1 = v0 - v1, e2 = v2 - v0
    put(b.p[1], j, v0.x - v1.x, v0.y - v1.y, v0.z - v1.z);
    put(b.p[2], j, v2.x - v0.x, v2.y - v0.y, v2.z - v0.z);
  }
  put(b.n, j, n[0], n[1], n[2]);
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
