#include <cstdlib>
#include "core/error.h"
#include "simd/isa.h"

namespace rs {

bool cpu_supports(Isa isa) {
  switch (isa) {
    case Isa::scalar: return true;
    case Isa::avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
    case Isa::avx512:
      return cpu_supports(Isa::avx2) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
  }
  return false;
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::scalar: return "scalar";
    case Isa::avx2: return "avx2";
    case Isa::avx512: return "avx512";
  }
  return "?";
}

Isa parse_isa(const std::string& name) {
  if (name == "scalar") return Isa::scalar;
  if (name == "avx2") return Isa::avx2;
  if (name == "avx512") return Isa::avx512;
  throw InputError("unknown ISA '" + name + "' (expected scalar, avx2 or avx512)");
}

int isa_width(Isa isa) { return isa == Isa::avx512 ? 16 : (isa == Isa::avx2 ? 8 : 1); }

static Isa detect() {
  if (const char* forced = std::getenv("RS_FORCE_ISA"); forced && *forced) {
    Isa isa = parse_isa(forced);
    if (!cpu_supports(isa)) throw InputError(std::string("RS_FORCE_ISA=") + forced + ": not supported by this CPU");
    return isa;
  }
  if (cpu_supports(Isa::avx512)) return Isa::avx512;
  if (cpu_supports(Isa::avx2)) return Isa::avx2;
  return Isa::scalar;
}

Isa active_isa() {
  static const Isa isa = detect();
  return isa;
}

}  // namespace rs
