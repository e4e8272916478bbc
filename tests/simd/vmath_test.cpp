// vmath: accuracy against libm, and W = 8 / 16 lane-identical to W = 1 (one test case per
// width: a width this run does not cover is a skip naming it).
// GCC 12 AVX-512 intrinsics use deliberately undefined vectors (-Wmaybe-uninitialized noise).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <gtest/gtest.h>
#include <cmath>
#include <random>
#include <vector>
#include "simd/isa.h"
#include "simd/vmath.h"
#include "support/isa_variants.h"
#include "vmath_eval.h"

using namespace rs;
using namespace rs::test;

namespace {

struct Fn {
  const char* name;
  float lo, hi;
  double abs_tol, rel_tol;  // versus libm
};

/// Function k at width W over xs (size a multiple of 16); W = 16 runs the AVX-512 copy.
template <int W>
std::vector<float> eval_all(int k, const std::vector<float>& xs) {
  std::vector<float> out(xs.size());
  if constexpr (W == 16)
    avx512::vmath_eval(k, xs.data(), out.data(), xs.size());
  else
    test::eval_fn<W>(k, xs.data(), out.data(), xs.size());
  return out;
}

double reference(int k, double x) {
  switch (k) {
    case 0: return std::sin(x);
    case 1: return std::cos(x);
    case 2: return std::exp(x);
    case 3: return std::log(x);
    case 4: return std::pow(x, 2.4);
    default: return std::exp2(x);
  }
}

const Fn fns[] = {{"sin", -100.0f, 100.0f, 2e-6, 0}, {"cos", -100.0f, 100.0f, 2e-6, 0},
                  {"exp", -80.0f, 80.0f, 0, 1e-5},   {"log", 1e-30f, 1e10f, 2e-6, 1e-6},
                  {"pow", 0.0f, 10.0f, 1e-6, 4e-6},  {"exp2", -120.0f, 120.0f, 0, 2e-6}};

std::vector<float> inputs(const Fn& f, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<float> xs(4096);
  for (size_t i = 0; i < xs.size(); ++i) {
    // log-uniform for log over many decades, uniform otherwise
    float u = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
    xs[i] = f.name[0] == 'l' ? std::exp(std::log(f.lo) + u * (std::log(f.hi) - std::log(f.lo))) : f.lo + u * (f.hi - f.lo);
  }
  return xs;
}

}  // namespace

TEST(VMath, ScalarMatchesLibm) {
  for (int k = 0; k < 6; ++k) {
    auto xs = inputs(fns[k], 10 + k);
    auto ys = eval_all<1>(k, xs);
    for (size_t i = 0; i < xs.size(); ++i) {
      double r = reference(k, xs[i]);
      double tol = fns[k].abs_tol + fns[k].rel_tol * std::fabs(r);
      ASSERT_NEAR(ys[i], r, tol) << fns[k].name << "(" << xs[i] << ")";
    }
  }
}

/// Every lane of eval_fn<W> agrees with W = 1 (6 functions x 4096 inputs).
template <int W>
void expect_lanes_match_scalar() {
  size_t compared = 0;
  for (int k = 0; k < 6; ++k) {
    auto xs = inputs(fns[k], 20 + k);
    auto ys1 = eval_all<1>(k, xs), yw = eval_all<W>(k, xs);
    ASSERT_EQ(yw.size(), xs.size());
    for (size_t i = 0; i < xs.size(); ++i, ++compared)
      ASSERT_NEAR(yw[i], ys1[i], 1e-5 * std::fabs(ys1[i]) + 1e-30) << fns[k].name << "(" << xs[i] << ") W=" << W;
  }
  EXPECT_EQ(compared, 6u * 4096u);
}

TEST(VMath, EightLanesMatchScalarLaneByLane) {
  RS_NEED_ISA(Isa::avx2);
  expect_lanes_match_scalar<8>();
}

TEST(VMath, SixteenLanesMatchScalarLaneByLane) {
  RS_NEED_ISA(Isa::avx512);
  expect_lanes_match_scalar<16>();
}

TEST(VMath, SpecialValues) {
  EXPECT_FLOAT_EQ(vsin<1>(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(vcos<1>(0.0f), 1.0f);
  EXPECT_FLOAT_EQ(vexp<1>(0.0f), 1.0f);
  EXPECT_FLOAT_EQ(vlog<1>(1.0f), 0.0f);
  EXPECT_EQ(vpow<1>(0.0f, 2.0f), 0.0f);
  EXPECT_FLOAT_EQ(vpow<1>(2.0f, 10.0f), 1024.0f);
  EXPECT_TRUE(std::isfinite(vlog<1>(0.0f)));
}
