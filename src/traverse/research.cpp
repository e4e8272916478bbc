// Baseline TU of the research library: collects the per-ISA research variants.
#include "traverse/research.h"

namespace rs::research {

#ifdef RS_NO_RESEARCH_KERNELS  // -DRS_RESEARCH_KERNELS=OFF
bool kernels_built() { return false; }
std::vector<StreamVariant> stream_variants() { return {}; }
#else
bool kernels_built() { return true; }
std::vector<StreamVariant> stream_variants() {
  std::vector<StreamVariant> out;
  if (cpu_supports(Isa::avx2)) avx2::add_research_variants(out);
  if (cpu_supports(Isa::avx512)) avx512::add_research_variants(out);
  return out;
}
#endif

}  // namespace rs::research
