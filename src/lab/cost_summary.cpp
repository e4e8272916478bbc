#include "lab/cost_summary.h"
#include <algorithm>
#include <cmath>

namespace rs::lab {

Distribution distribution(std::vector<uint32_t> v) {
  Distribution d;
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (uint32_t x : v) sum += x;
  d.mean = sum / double(v.size());
  const auto rank = [&](double p) { return v[size_t(std::max(1.0, std::ceil(p * double(v.size())))) - 1]; };
  d.p50 = rank(0.50);
  d.p90 = rank(0.90);
  d.p99 = rank(0.99);
  d.max = v.back();
  return d;
}

Histogram histogram(const std::vector<uint32_t>& values, int bins) {
  Histogram h;
  const uint32_t mx = values.empty() ? 0 : *std::max_element(values.begin(), values.end());
  h.bin_width = std::max<uint32_t>(1, (mx + uint32_t(bins)) / uint32_t(bins));
  h.counts.assign(size_t(mx / h.bin_width) + 1, 0);
  for (uint32_t x : values) ++h.counts[x / h.bin_width];
  return h;
}

nlohmann::json cost_summary(const std::vector<RayCost>& costs) {
  nlohmann::json j;
  j["rays"] = costs.size();
  const std::pair<const char*, uint32_t RayCost::*> metrics[] = {{"nodes", &RayCost::nodes},   {"boxes", &RayCost::boxes},
                                                                 {"leaves", &RayCost::leaves}, {"tris", &RayCost::tris},
                                                                 {"pushes", &RayCost::pushes}, {"pops", &RayCost::pops}};
  for (const auto& [name, field] : metrics) {
    std::vector<uint32_t> v(costs.size());
    for (size_t i = 0; i < costs.size(); ++i) v[i] = costs[i].*field;
    const Distribution d = distribution(v);
    j[name] = {{"mean", d.mean}, {"p50", d.p50}, {"p90", d.p90}, {"p99", d.p99}, {"max", d.max}};
    if (std::string(name) == "nodes" || std::string(name) == "tris") {
      const Histogram h = histogram(v);
      j["histograms"][name] = {{"bin_width", h.bin_width}, {"counts", h.counts}};
    }
  }
  return j;
}

}  // namespace rs::lab
