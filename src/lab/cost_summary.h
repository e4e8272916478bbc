// Distribution of per-ray costs (RayCost): means, percentiles and histograms, as JSON for
// `trace --counters` and `compare-kernels --json`.
#pragma once
#include <vector>
#include <nlohmann/json.hpp>
#include "traverse/traverse.h"

namespace rs::lab {

struct Distribution {
  double mean = 0;
  uint32_t p50 = 0, p90 = 0, p99 = 0, max = 0;  ///< nearest-rank percentiles
};
Distribution distribution(std::vector<uint32_t> values);

/// Histogram of values: `bins` bins of equal integer width from 0 (width = ceil((max + 1) / bins)).
struct Histogram {
  uint32_t bin_width = 1;
  std::vector<uint64_t> counts;
};
Histogram histogram(const std::vector<uint32_t>& values, int bins = 32);

/// {"rays", per metric (nodes, boxes, leaves, tris, pushes, pops) {mean, p50, p90, p99, max},
///  "histograms": {nodes, tris: {bin_width, counts}}}.
nlohmann::json cost_summary(const std::vector<RayCost>& costs);

}  // namespace rs::lab
