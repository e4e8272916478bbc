// Transparent-huge-page hints for the builder's large arrays: on Linux with THP in madvise
// mode, first-touch page faults otherwise cost more than the build itself (Embree's
// os_malloc does the same).
#pragma once
#include <sys/mman.h>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

namespace rs::bvh_detail {

constexpr size_t huge_page = size_t(2) << 20;

/// Advises MADV_HUGEPAGE on the 2 MiB-aligned pages inside [p, p + bytes); a no-op for
/// small ranges or where the kernel refuses.
inline void advise_huge_pages(void* p, size_t bytes) {
  uintptr_t lo = (uintptr_t(p) + huge_page - 1) & ~(huge_page - 1);
  uintptr_t hi = (uintptr_t(p) + bytes) & ~(huge_page - 1);
  if (hi > lo) (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

/// Large scratch allocations kept for the next build (at most cache_limit bytes): touching
/// fresh memory costs page faults and zeroing, which on virtual machines rivals the build.
/// Thread-safe.
class ScratchCache {
 public:
  static constexpr size_t cache_limit = size_t(256) << 20;
  static ScratchCache& instance() {
    static ScratchCache cache;
    return cache;
  }
  ~ScratchCache() {
    for (auto& [p, n] : free_) std::free(p);
  }
  /// 2 MiB aligned, huge-page advised, at least bytes (a multiple of huge_page) long.
  void* get(size_t bytes) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (size_t i = 0; i < free_.size(); ++i)
        if (free_[i].second == bytes) {
          void* p = free_[i].first;
          cached_ -= bytes;
          free_.erase(free_.begin() + long(i));
          return p;
        }
    }
    void* p = std::aligned_alloc(huge_page, bytes);
    if (!p) throw std::bad_alloc();
    advise_huge_pages(p, bytes);
    return p;
  }
  void put(void* p, size_t bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    while (!free_.empty() && cached_ + bytes > cache_limit) {  // keep the most recent sizes
      std::free(free_.front().first);
      cached_ -= free_.front().second;
      free_.erase(free_.begin());
    }
    if (cached_ + bytes > cache_limit) {
      std::free(p);
      return;
    }
    free_.emplace_back(p, bytes);
    cached_ += bytes;
  }

 private:
  std::mutex mutex_;
  std::vector<std::pair<void*, size_t>> free_;
  size_t cached_ = 0;
};

/// Uninitialised array of n trivially copyable T from the ScratchCache.
template <class T>
class HugeArray {
 public:
  explicit HugeArray(size_t n)
      : bytes_(((n ? n : 1) * sizeof(T) + huge_page - 1) & ~(huge_page - 1)),
        p_(static_cast<T*>(ScratchCache::instance().get(bytes_))) {}
  ~HugeArray() { ScratchCache::instance().put(p_, bytes_); }
  HugeArray(const HugeArray&) = delete;
  HugeArray& operator=(const HugeArray&) = delete;
  T* get() const { return p_; }

 private:
  size_t bytes_;
  T* p_;
};

}  // namespace rs::bvh_detail
