// Per-ISA TU: the production ORST kernels (default OrstTuning), closest and any hit.
// GCC 12's AVX-512 intrinsics pass _mm512_undefined_ps() through, which -Wmaybe-uninitialized
// flags once inlined (GCC PR 105593); the pragma must precede <immintrin.h>.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "traverse/kernel_table.h"
#include "traverse/orst_impl.h"

namespace rs::RS_ISA {

void register_orst_kernels(KernelTable& t) {
  t.intersect[int(Kernel::orst)] = orst_intersect<stream_width, OrstTuning{}>;
  t.occluded[int(Kernel::orst)] = orst_occluded<stream_width, OrstTuning{}>;
  t.scratch_bytes[int(Kernel::orst)] = orst_scratch_bytes;
}

}  // namespace rs::RS_ISA
