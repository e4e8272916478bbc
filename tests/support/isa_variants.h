// Which ISA variants a test run covers. RS_FORCE_ISA caps them as well as the run-time kernel
// choice, so RS_FORCE_ISA=avx2 on an AVX-512 machine runs (and skips) what an AVX2-only machine
// would. A variant not run is a GTEST_SKIP naming it, never a silent filter.
#pragma once
#include <gtest/gtest.h>
#include <ostream>
#include <string>
#include "simd/isa.h"

namespace rs {
/// Test names show the ISA ("avx512") instead of its bytes.
inline void PrintTo(Isa isa, std::ostream* os) { *os << isa_name(isa); }
}  // namespace rs

namespace rs::test {

/// Whether this run tests variants of isa: the CPU has it and RS_FORCE_ISA does not exclude it.
inline bool isa_enabled(Isa isa) { return cpu_supports(isa) && isa_width(isa) <= isa_width(active_isa()); }

/// Why variants of isa are not run ("" when they are).
inline std::string isa_skip_reason(Isa isa) {
  if (!cpu_supports(isa)) return std::string(isa_name(isa)) + " variant not run: the CPU lacks " + isa_name(isa);
  if (!isa_enabled(isa))
    return std::string(isa_name(isa)) + " variant not run: RS_FORCE_ISA=" + isa_name(active_isa());
  return "";
}

/// Fixture of tests run once per ISA (GetParam()); a variant this run does not cover is skipped.
class PerIsa : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override {
    if (const std::string why = isa_skip_reason(GetParam()); !why.empty()) GTEST_SKIP() << why;
  }
};

inline std::string isa_param_name(const ::testing::TestParamInfo<Isa>& info) { return isa_name(info.param); }

}  // namespace rs::test

/// Values for INSTANTIATE_TEST_SUITE_P over ISAs.
#define RS_ALL_ISAS ::testing::Values(::rs::Isa::scalar, ::rs::Isa::avx2, ::rs::Isa::avx512)
#define RS_SIMD_ISAS ::testing::Values(::rs::Isa::avx2, ::rs::Isa::avx512)

/// Ends the calling test as skipped, naming the variant, unless this run covers isa.
#define RS_NEED_ISA(isa)                                                                         \
  do {                                                                                           \
    if (const std::string rs_why_ = ::rs::test::isa_skip_reason(isa); !rs_why_.empty()) GTEST_SKIP() << rs_why_; \
  } while (0)
