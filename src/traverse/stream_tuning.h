// Compile-time tuning of the ray-stream kernels. The production kernels are instantiated with
// the defaults (the fastest measured, bench/traverse/RESULTS-stream.md); other settings are
// instantiated only in the research library (traverse/research.h), for the benchmarks and the
// tests that check every setting still agrees with Embree.
#pragma once
#include <cstdint>
#include <string>

namespace rs {

struct DrstTuning {
  /// Ranges with fewer rays leave the stream for single-ray traversal (DRST falls back below 8
  /// rays on its BVH2).
  uint32_t min_rays = 8;
  /// Leaves reached by at least this many rays are tested W rays per triangle (lane_leaf),
  /// smaller ones per ray by the single-ray kernel.
  uint32_t leaf_min_rays = 8;
  /// Child ranges (first visits first) whose node or leaf is prefetched at a split.
  uint32_t prefetch = 8;

  std::string name() const {
    return "min_rays=" + std::to_string(min_rays) + ",leaf_min_rays=" + std::to_string(leaf_min_rays) +
           ",prefetch=" + std::to_string(prefetch);
  }
};

struct OrstTuning {
  /// Groups with fewer active rays leave the stream for single-ray traversal.
  uint32_t min_rays = 4;
  /// Leaves reached by fewer rays are finished per ray by the single-ray kernel.
  uint32_t leaf_min_rays = 8;
  /// The pop's filter of the parent's ray list runs 16 (AVX-512) or 8 (AVX2) ids per instruction (else
  /// one id at a time).
  bool vector_filter = true;
  /// The children hit at a visit are prefetched.
  bool prefetch = true;

  std::string name() const {
    return "min_rays=" + std::to_string(min_rays) + ",leaf_min_rays=" + std::to_string(leaf_min_rays) +
           ",vfilter=" + std::to_string(int(vector_filter)) + ",prefetch=" + std::to_string(int(prefetch));
  }
};

}  // namespace rs
