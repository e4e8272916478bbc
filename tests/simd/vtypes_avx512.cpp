// The 16-lane vtypes checks, compiled for AVX-512 (rs_add_avx512_objects).
#include "vtypes_checks.h"

namespace rs::avx512 {

void arithmetic_matches_scalar_lane_by_lane() { test::arithmetic_matches_scalar_lane_by_lane<16>(); }
void integer_and_mask_ops_match_scalar() { test::integer_and_mask_ops_match_scalar<16>(); }
void compress_store_packs_active_lanes_in_order() { test::compress_store_packs_active_lanes_in_order<16>(); }
void gather_scatter_permute() { test::gather_scatter_permute<16>(); }
void transpose_swaps_rows_and_columns() { test::transpose_swaps_rows_and_columns<16>(); }
void rng_bits_identical_to_scalar() { test::rng_bits_identical_to_scalar<16>(); }

}  // namespace rs::avx512
