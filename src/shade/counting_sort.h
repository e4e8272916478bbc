// Stable counting sort of ray ids by a small key, e.g. a material's rank (histogram, exclusive prefix sum, scatter):
// O(n + keys), the "very fast (and simple) ray sorting" of local ray streams (Áfra et al. 2016).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rs {

/// Sorts the ids 0..n-1 by keys[id] (each < num_keys), stably: out_ids[offsets[k] ..
/// offsets[k+1]) are the ids with key k in increasing order. out_ids holds n entries,
/// offsets num_keys + 1. `counts` is scratch of num_keys entries (avoids allocation per call).
void counting_sort(const uint32_t* keys, size_t n, uint32_t num_keys, uint32_t* out_ids, uint32_t* offsets,
                   uint32_t* counts);

/// Sorts a stream's rays by the material of their hit triangle; misses go to the last bucket
/// (key = material_count). Reuses its buffers across calls; not thread-safe per object.
class MaterialSorter {
 public:
  /// Sorts ray ids 0..n-1: key = rank[material[prim[id]]] (rank: a permutation of the
  /// materials, e.g. ShadingContext::sort_rank; null = the material id itself), or
  /// material_count for prim == invalid_prim.
  void sort(const uint32_t* prim, size_t n, const uint32_t* material, uint32_t material_count,
            const uint32_t* rank = nullptr);
  /// Sorted ray ids (n entries).
  const uint32_t* ids() const { return ids_.data(); }
  /// Ray ids of key k (the material of rank k, or the misses for k == material_count):
  /// [begin(k), end(k)) in ids().
  uint32_t begin(uint32_t k) const { return offsets_[k]; }
  uint32_t end(uint32_t k) const { return offsets_[k + 1]; }
  uint32_t key_count() const { return uint32_t(offsets_.size() - 1); }
  /// The rank table of the last sort (null: keys were material ids).
  const uint32_t* rank() const { return rank_; }
  /// Bytes of the buffers it holds (their capacities).
  size_t allocated_bytes() const {
    return (keys_.capacity() + ids_.capacity() + offsets_.capacity() + counts_.capacity()) * sizeof(uint32_t);
  }

 private:
  std::vector<uint32_t> keys_, ids_, offsets_, counts_;
  const uint32_t* rank_ = nullptr;
};

}  // namespace rs
