// Instruction-set selection. Kernel TUs are compiled once per ISA with -DRS_ISA=avx2|avx512,
// which puts their code in namespace rs::avx2 or rs::avx512 (see cmake/isa_kernels.cmake).
#pragma once
#include <string>

namespace rs {

enum class Isa { scalar, avx2, avx512 };

/// Widest ISA this CPU supports, overridden by RS_FORCE_ISA=scalar|avx2|avx512 (an ISA the
/// CPU lacks is refused with an InputError). Computed once, thread-safe.
Isa active_isa();
/// Whether the CPU can run kernels of `isa` (ignores RS_FORCE_ISA).
bool cpu_supports(Isa isa);
const char* isa_name(Isa isa);
/// Parses "scalar", "avx2", "avx512"; throws InputError otherwise.
Isa parse_isa(const std::string& name);
/// Widest SIMD width for shading and packets on this ISA (1, 8 or 16).
int isa_width(Isa isa);

}  // namespace rs
