// The out-of-line members of the scratch vector types the ray-stream kernels share with baseline
// code live in the baseline library (traverse.cpp instantiates them), never in a per-ISA TU: an
// AVX-512 TU that stopped inlining, say, aligned_vector<uint32_t>::resize would otherwise emit
// its own copy, and the linker might hand that copy to baseline callers on an AVX2-only CPU
// (scripts/check_baseline_isa.sh).
#pragma once
#include <cstdint>
#include "core/aligned.h"

extern template class std::vector<uint32_t, rs::AlignedAllocator<uint32_t, 64>>;
extern template class std::vector<uint8_t, rs::AlignedAllocator<uint8_t, 64>>;
extern template class std::vector<float, rs::AlignedAllocator<float, 64>>;
