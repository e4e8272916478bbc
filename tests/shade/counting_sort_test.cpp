#include <gtest/gtest.h>
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>
#include "core/ray.h"
#include "shade/counting_sort.h"

using namespace rs;

namespace {

// Reference: std::stable_sort of ids by key.
std::vector<uint32_t> reference_sort(const std::vector<uint32_t>& keys) {
  std::vector<uint32_t> ids(keys.size());
  std::iota(ids.begin(), ids.end(), 0u);
  std::stable_sort(ids.begin(), ids.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
  return ids;
}

void check_sort(const std::vector<uint32_t>& keys, uint32_t num_keys) {
  std::vector<uint32_t> ids(keys.size()), offsets(num_keys + 1), counts(num_keys);
  counting_sort(keys.data(), keys.size(), num_keys, ids.data(), offsets.data(), counts.data());
  ASSERT_EQ(ids, reference_sort(keys));
  ASSERT_EQ(offsets[0], 0u);
  ASSERT_EQ(offsets[num_keys], keys.size());
  for (uint32_t k = 0; k < num_keys; ++k)
    for (uint32_t i = offsets[k]; i < offsets[k + 1]; ++i) ASSERT_EQ(keys[ids[i]], k);
}

}  // namespace

TEST(CountingSort, EqualsStableSortOnRandomKeys) {
  std::mt19937 rng(1);
  for (uint32_t num_keys : {1u, 2u, 7u, 100u, 1000u}) {
    for (size_t n : {size_t(1), size_t(5), size_t(2048), size_t(16384)}) {
      std::vector<uint32_t> keys(n);
      for (auto& k : keys) k = rng() % num_keys;
      check_sort(keys, num_keys);
    }
  }
}

TEST(CountingSort, EmptyInput) {
  std::vector<uint32_t> keys;
  check_sort(keys, 4);
}

TEST(CountingSort, SingleMaterialKeepsInputOrder) {
  std::vector<uint32_t> keys(1000, 3u);
  std::vector<uint32_t> ids(1000), offsets(6), counts(5);
  counting_sort(keys.data(), keys.size(), 5, ids.data(), offsets.data(), counts.data());
  for (uint32_t i = 0; i < 1000; ++i) EXPECT_EQ(ids[i], i);
  EXPECT_EQ(offsets[3], 0u);
  EXPECT_EQ(offsets[4], 1000u);
  EXPECT_EQ(offsets[5], 1000u);
}

TEST(MaterialSorter, MissesGoToTheLastBucket) {
  // 4 triangles with materials 2, 0, 1, 0; rays hit prims in some order, some miss
  const std::vector<uint32_t> material = {2, 0, 1, 0};
  const std::vector<uint32_t> prim = {3, invalid_prim, 0, 1, invalid_prim, 2, 3};
  MaterialSorter s;
  s.sort(prim.data(), prim.size(), material.data(), 3);
  ASSERT_EQ(s.key_count(), 4u);
  std::vector<uint32_t> got(s.ids(), s.ids() + prim.size());
  EXPECT_EQ(got, (std::vector<uint32_t>{0, 3, 6, 5, 2, 1, 4}));
  EXPECT_EQ(s.begin(0), 0u);
  EXPECT_EQ(s.end(0), 3u);
  EXPECT_EQ(s.begin(3), 5u);  // misses
  EXPECT_EQ(s.end(3), 7u);
}
