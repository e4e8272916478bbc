// Per-ISA TU: fills this ISA's kernel table (compiled once per ISA, see rs_add_isa_kernels).
#include "traverse/kernel_table.h"

namespace rs::RS_ISA {

void fill_kernel_table(KernelTable& t) {
  register_single_kernels(t);
  register_packet_kernels(t);
  register_drst_kernels(t);
  register_orst_kernels(t);
}

}  // namespace rs::RS_ISA
