// vtypes at W = 8 / 16 against the W = 1 scalar definitions, lane by lane; pack-stores, transposes,
// gathers, permutes; the counter-based RNG bit-identical across widths. One test case per
// width: a width this run does not cover (the CPU, or RS_FORCE_ISA) is a skip naming it.
#include <gtest/gtest.h>
#include "support/isa_variants.h"
#include "vtypes_checks.h"

namespace rs::test {
namespace {

TEST(SimdOps8, ArithmeticMatchesScalarLaneByLane) {
  RS_NEED_ISA(Isa::avx2);
  arithmetic_matches_scalar_lane_by_lane<8>();
}
TEST(SimdOps16, ArithmeticMatchesScalarLaneByLane) {
  RS_NEED_ISA(Isa::avx512);
  avx512::arithmetic_matches_scalar_lane_by_lane();
}

TEST(SimdOps8, IntegerAndMaskOpsMatchScalar) {
  RS_NEED_ISA(Isa::avx2);
  integer_and_mask_ops_match_scalar<8>();
}
TEST(SimdOps16, IntegerAndMaskOpsMatchScalar) {
  RS_NEED_ISA(Isa::avx512);
  avx512::integer_and_mask_ops_match_scalar();
}

TEST(SimdOps8, CompressStorePacksActiveLanesInOrder) {
  RS_NEED_ISA(Isa::avx2);
  compress_store_packs_active_lanes_in_order<8>();
}
TEST(SimdOps16, CompressStorePacksActiveLanesInOrder) {
  RS_NEED_ISA(Isa::avx512);
  avx512::compress_store_packs_active_lanes_in_order();
}

TEST(SimdOps8, GatherScatterPermute) {
  RS_NEED_ISA(Isa::avx2);
  gather_scatter_permute<8>();
}
TEST(SimdOps16, GatherScatterPermute) {
  RS_NEED_ISA(Isa::avx512);
  avx512::gather_scatter_permute();
}

TEST(SimdOps8, TransposeSwapsRowsAndColumns) {
  RS_NEED_ISA(Isa::avx2);
  transpose_swaps_rows_and_columns<8>();
}
TEST(SimdOps16, TransposeSwapsRowsAndColumns) {
  RS_NEED_ISA(Isa::avx512);
  avx512::transpose_swaps_rows_and_columns();
}

TEST(SimdOps8, RngBitsIdenticalToScalar) {
  RS_NEED_ISA(Isa::avx2);
  rng_bits_identical_to_scalar<8>();
}
TEST(SimdOps16, RngBitsIdenticalToScalar) {
  RS_NEED_ISA(Isa::avx512);
  avx512::rng_bits_identical_to_scalar();
}

}  // namespace
}  // namespace rs::test
