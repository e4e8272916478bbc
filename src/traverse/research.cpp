// Baseline TU of the research library: collects the per-ISA research variants.
#include "traverse/research.h"

namespace rs::research {

std::vector<StreamVariant> stream_variants() {
  std::vector<StreamVariant> out;
  if (cpu_supports(Isa::avx2)) avx2::add_research_variants(out);
  if (cpu_supports(Isa::avx512)) avx512::add_research_variants(out);
  return out;
}

}  // namespace rs::research
