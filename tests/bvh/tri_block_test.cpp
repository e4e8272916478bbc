#include "bvh/tri_block.h"
#include <gtest/gtest.h>
#include <bit>
#include <cmath>
#include <cstring>
#include <array>
#include <random>
#include <vector>

namespace rs {
namespace {

/// Ordinary, cap (nearly collinear), sliver, degenerate and far-from-origin triangles.
std::vector<std::array<Vec3, 3>> mixed_triangles(int count) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<std::array<Vec3, 3>> out;
  for (int i = 0; i < count; ++i) {
    const float s = std::pow(10.0f, float(i % 7) - 3.0f);
    const Vec3 base{u(rng) * s * 50, u(rng) * s * 50, u(rng) * s * 50};
    std::array<Vec3, 3> t;
    for (Vec3& v : t) v = base + Vec3{u(rng), u(rng), u(rng)} * s;
    if (i % 5 == 1) t[2] = (t[0] + t[1]) * 0.5f + Vec3{0.0f, 0.0f, 1e-4f * s};  // cap
    if (i % 5 == 2) t[2] = t[1];                                                  // degenerate
    if (i % 5 == 3) t[1] = t[0] + Vec3{1e-3f * s, 0.0f, 0.0f};                    // sliver
    out.push_back(t);
  }
  return out;
}

bool zero(float f) { return std::bit_cast<uint32_t>(f) == 0; }

// write_block computes four triangles at once; every slot must be what the one-triangle form
// writes (which validate() compares leaves against), and the slots from n on all zeros.
TEST(TriBlock, BlockSlotsEqualOneTriangleWritesAndUnusedSlotsAreZero) {
  const auto tris = mixed_triangles(400);
  for (TriangleTest test : {TriangleTest::watertight, TriangleTest::moller}) {
    int nan_normals = 0;
    for (size_t i = 0; i + 4 <= tris.size(); i += 4) {
      for (int n = 1; n <= 4; ++n) {
        Vec3 v[4][3];
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < 3; ++k) v[j][k] = tris[i + size_t(j)][size_t(k)];
        TriBlock4 b;
        std::memset(&b, 0xff, sizeof b);  // nothing may be left unwritten
        write_block(b, v, n, test);
        for (int j = 0; j < 4; ++j) {
          if (j < n) {
            EXPECT_TRUE(holds_triangle(b, j, v[j][0], v[j][1], v[j][2], test)) << "triangle " << i + size_t(j);
            nan_normals += n == 4 && std::isnan(b.n[0][j]);
            continue;
          }
          for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) EXPECT_TRUE(zero(b.p[k][a][j])) << "slot " << j << " of " << n;
          for (int a = 0; a < 3; ++a) EXPECT_TRUE(zero(b.n[a][j])) << "slot " << j << " of " << n;
        }
      }
    }
    // watertight: the caps and the degenerate ones (2 in 5) get NaN normals, the rest unit ones
    if (test == TriangleTest::watertight) EXPECT_GE(nan_normals, 400 * 2 / 5 - 5);
    else EXPECT_EQ(nan_normals, 0);
  }
}

TEST(TriBlock, WatertightNormalIsUnitAndMollerKeepsEmbreeEdges) {
  const Vec3 v[1][3] = {{{0, 0, 0}, {2, 0, 0}, {0, 3, 0}}};
  TriBlock4 w{}, m{};
  write_block(w, v, 1, TriangleTest::watertight);
  write_block(m, v, 1, TriangleTest::moller);
  EXPECT_FLOAT_EQ(w.n[2][0], 1.0f);
  EXPECT_FLOAT_EQ(w.p[1][0][0], 2.0f);  // v1
  EXPECT_FLOAT_EQ(m.p[1][0][0], -2.0f);  // e1 = v0 - v1
  EXPECT_FLOAT_EQ(m.p[2][1][0], 3.0f);  // e2 = v2 - v0
  EXPECT_FLOAT_EQ(m.n[2][0], 6.0f);  // (v1 - v0) x (v2 - v0), not normalised
}

}  // namespace
}  // namespace rs
