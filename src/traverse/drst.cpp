// Per-ISA TU: the production DRST kernels (default DrstTuning), closest and any hit.
// GCC 12's AVX-512 intrinsics pass _mm512_undefined_ps() through, which -Wmaybe-uninitialized
// flags once inlined (GCC PR 105593); the pragma must precede <immintrin.h>.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "traverse/drst_impl.h"
#include "traverse/kernel_table.h"

namespace rs::RS_ISA {

void register_drst_kernels(KernelTable& t) {
  t.intersect[int(Kernel::drst)] = drst_intersect<stream_width, DrstTuning{}>;
  t.occluded[int(Kernel::drst)] = drst_occluded<stream_width, DrstTuning{}>;
  t.scratch_bytes[int(Kernel::drst)] = drst_scratch_bytes;
}

}  // namespace rs::RS_ISA
