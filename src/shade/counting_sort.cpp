#include "shade/counting_sort.h"
#include "core/error.h"
#include "core/ray.h"

namespace rs {

void counting_sort(const uint32_t* keys, size_t n, uint32_t num_keys, uint32_t* out_ids, uint32_t* offsets,
                   uint32_t* counts) {
  // histogram
  for (uint32_t k = 0; k < num_keys; ++k) counts[k] = 0;
  for (size_t i = 0; i < n; ++i) ++counts[keys[i]];
  // exclusive prefix sum
  uint32_t sum = 0;
  for (uint32_t k = 0; k < num_keys; ++k) {
    offsets[k] = sum;
    sum += counts[k];
    counts[k] = offsets[k];  // becomes the write cursor
  }
  offsets[num_keys] = sum;
  // scatter, in input order (stable)
  for (size_t i = 0; i < n; ++i) out_ids[counts[keys[i]]++] = uint32_t(i);
}

void MaterialSorter::sort(const uint32_t* prim, size_t n, const uint32_t* material, uint32_t material_count,
                          const uint32_t* rank) {
  RS_CHECK(n <= 0xFFFFFFFFu, "stream too large for 32-bit ray ids");
  const uint32_t num_keys = material_count + 1;
  rank_ = rank;
  keys_.resize(n);
  ids_.resize(n);
  offsets_.resize(num_keys + 1);
  counts_.resize(num_keys);
  if (rank)
    for (size_t i = 0; i < n; ++i) keys_[i] = prim[i] == invalid_prim ? material_count : rank[material[prim[i]]];
  else
    for (size_t i = 0; i < n; ++i) keys_[i] = prim[i] == invalid_prim ? material_count : material[prim[i]];
  counting_sort(keys_.data(), n, num_keys, ids_.data(), offsets_.data(), counts_.data());
}

}  // namespace rs
