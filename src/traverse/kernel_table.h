// Internal: the per-ISA function table behind traverse.h. Each ISA TU family fills its own
// table through register_* functions; adding a kernel (DRST, ORST) means adding its files, a
// register_* declaration here and one line in kernel_table.cpp.
#pragma once
#include "traverse/traverse.h"

namespace rs {

// Intersect1Fn, Occluded1Fn: traverse.h (SingleRayKernels hands them out)
using IntersectStreamFn = void (*)(const Bvh8&, const RaySoA&, const uint32_t*, size_t, const HitSoA&,
                                   TraversalStats*);
using OccludedStreamFn = void (*)(const Bvh8&, const RaySoA&, const uint32_t*, size_t, uint8_t*, TraversalStats*);
using ScratchBytesFn = size_t (*)();

/// Kernels of one ISA; a null entry means "not available on this ISA".
struct KernelTable {
  Intersect1Fn intersect1 = nullptr;
  Occluded1Fn occluded1 = nullptr;
  IntersectStreamFn intersect[kernel_count] = {};
  OccludedStreamFn occluded[kernel_count] = {};
  ScratchBytesFn scratch_bytes[kernel_count] = {};  ///< null: the kernel keeps no scratch
};

/// Baseline (no SIMD assumption) reference kernels: single ray only.
void register_scalar_kernels(KernelTable& t);

namespace avx2 {
void fill_kernel_table(KernelTable& t);
void register_single_kernels(KernelTable& t);
void register_packet_kernels(KernelTable& t);
void register_drst_kernels(KernelTable& t);  ///< traverse/drst.cpp
void register_orst_kernels(KernelTable& t);  ///< traverse/orst.cpp
}  // namespace avx2
namespace avx512 {
void fill_kernel_table(KernelTable& t);
void register_single_kernels(KernelTable& t);
void register_packet_kernels(KernelTable& t);
void register_drst_kernels(KernelTable& t);  ///< traverse/drst.cpp
void register_orst_kernels(KernelTable& t);  ///< traverse/orst.cpp
}  // namespace avx512

}  // namespace rs
