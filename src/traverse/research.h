// The research library (rs_traverse_research, linked by benchmarks and tests only): the
// ray-stream kernels instantiated with non-default compile-time tunings (stream_tuning.h), so
// experiments can compare settings and the tests can check that every setting still agrees
// with Embree. The renderer never links it.
#pragma once
#include <string>
#include <vector>
#include "traverse/kernel_table.h"

namespace rs::research {

/// One kernel of one tuning on one ISA.
struct StreamVariant {
  std::string name;  ///< e.g. "orst[min_rays=1,leaf_min_rays=1,vfilter=0,prefetch=0] avx2"
  Kernel kernel;     ///< drst or orst
  Isa isa;
  IntersectStreamFn intersect;
  OccludedStreamFn occluded;
};

/// Every research tuning of DRST and ORST for each ISA the CPU supports; none in a build
/// configured with -DRS_RESEARCH_KERNELS=OFF.
std::vector<StreamVariant> stream_variants();
/// False in a build configured with -DRS_RESEARCH_KERNELS=OFF.
bool kernels_built();

}  // namespace rs::research

namespace rs::avx2 {
void add_research_variants(std::vector<research::StreamVariant>& out);
}
namespace rs::avx512 {
void add_research_variants(std::vector<research::StreamVariant>& out);
}
