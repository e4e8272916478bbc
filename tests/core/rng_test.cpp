// Counter-based RNG: a pure function of its key, uniform, and uncorrelated across keys.
#include <gtest/gtest.h>
#include <cmath>
#include <set>
#include <vector>
#include "core/bbox.h"
#include "core/rng.h"

namespace rs {
namespace {

TEST(Rng, IsAPureFunctionOfTheKey) {
  EXPECT_EQ(rng_uniform(1, 2, 3, 4, 5), rng_uniform(1, 2, 3, 4, 5));
  std::set<float> values;
  for (uint32_t k = 0; k < 6; ++k) {
    values.insert(rng_uniform(k, 2, 3, 4, 5));
    values.insert(rng_uniform(1, k + 10, 3, 4, 5));
    values.insert(rng_uniform(1, 2, k + 10, 4, 5));
    values.insert(rng_uniform(1, 2, 3, k + 10, 5));
    values.insert(rng_uniform(1, 2, 3, 4, k + 10));
  }
  EXPECT_GE(values.size(), 29u);  // changing any key component changes the value
}

TEST(Rng, UniformInUnitIntervalByChiSquare) {
  constexpr int bins = 64, n = 200000;
  std::vector<int> hist(bins, 0);
  for (int i = 0; i < n; ++i) {
    const float u = rng_uniform(7, uint32_t(i), uint32_t(i / 97), 0, 3);
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    ++hist[int(u * bins)];
  }
  double chi2 = 0, expect = double(n) / bins;
  for (int h : hist) chi2 += (h - expect) * (h - expect) / expect;
  EXPECT_LT(chi2, 120.0);  // 63 dof: p ~ 1e-5
}

TEST(Rng, NeighbouringDimensionsAreUncorrelated) {
  constexpr int n = 100000;
  double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng_uniform(0, uint32_t(i), 0, 0, 0), y = rng_uniform(0, uint32_t(i), 0, 0, 1);
    sx += x; sy += y; sxy += x * y; sxx += x * x; syy += y * y;
  }
  const double cov = sxy / n - sx / n * sy / n;
  const double r = cov / std::sqrt((sxx / n - sx / n * sx / n) * (syy / n - sy / n * sy / n));
  EXPECT_LT(std::fabs(r), 0.02);
}

// One path's numbers come from one key and consecutive counters (rng_bits_at): the pairs a
// sampler uses together, (dim, dim + 1) and the last dim of a bounce with the first of the next,
// must fill the unit square uniformly over paths.
TEST(Rng, PairsOfOnePathAreUniformInTheUnitSquare) {
  constexpr int bins = 16, n = 256000;
  const struct { uint32_t b0, d0, b1, d1; } pairs[] = {{0, 0, 0, 1}, {3, 5, 3, 6}, {0, 15, 1, 0}, {7, 2, 8, 2}};
  for (const auto& q : pairs) {
    std::vector<int> hist(bins * bins, 0);
    int differ = 0;  // PathRng must draw what rng_uniform draws for the same key
    for (int i = 0; i < n; ++i) {
      const PathRng rng(11, uint32_t(i), uint32_t(i / 251));
      const float x = rng.get(q.b0, q.d0), y = rng.get(q.b1, q.d1);
      differ += x != rng_uniform(11, uint32_t(i), uint32_t(i / 251), q.b0, q.d0);
      ++hist[int(x * bins) * bins + int(y * bins)];
    }
    EXPECT_EQ(differ, 0);
    double chi2 = 0, expect = double(n) / (bins * bins);
    for (int h : hist) chi2 += (h - expect) * (h - expect) / expect;
    // 255 degrees of freedom: p ~ 1e-5
    EXPECT_LT(chi2, 360.0) << "bounce " << q.b0 << " dim " << q.d0 << " vs bounce " << q.b1 << " dim " << q.d1;
  }
}

TEST(Bbox, AreaExtendAndContain) {
  Bbox3 b;
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.area(), 0.0f);
  b.extend(Vec3(0, 0, 0));
  b.extend(Vec3(1, 2, 3));
  EXPECT_FLOAT_EQ(b.area(), 2.0f * (2 + 6 + 3));
  Bbox3 inner;
  inner.extend(Vec3(0.5f, 1, 1));
  EXPECT_TRUE(b.contains(inner));
  EXPECT_FALSE(inner.contains(b));
}

}  // namespace
}  // namespace rs
