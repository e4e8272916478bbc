// 64-byte aligned storage for SoA streams and BVH nodes.
#pragma once
#include <sys/mman.h>
#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>
#include <vector>

namespace rs {

template <class T, std::size_t Align = 64>
struct AlignedAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = AlignedAllocator<U, Align>;
  };
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U, Align>&) {}
  /// Arrays of 1 MiB and more (BVH nodes and blocks, ray streams) are 2 MiB aligned, rounded
  /// up to whole 2 MiB pages and advised MADV_HUGEPAGE: first-touch page faults on 4 KiB
  /// pages otherwise dominate a BVH build (Embree's os_malloc does the same).
  static constexpr std::size_t huge_threshold = std::size_t(1) << 20, huge_page = std::size_t(2) << 20;
  T* allocate(std::size_t n) {
    // no size the round-up below could wrap (allocating too little) or push past PTRDIFF_MAX
    if (n > (std::size_t(PTRDIFF_MAX) - huge_page) / sizeof(T)) throw std::bad_array_new_length();
    std::size_t bytes = n * sizeof(T);
    if (bytes < huge_threshold) return static_cast<T*>(::operator new(bytes, std::align_val_t(Align)));
    bytes = (bytes + huge_page - 1) & ~(huge_page - 1);
    void* p = ::operator new(bytes, std::align_val_t(huge_page));
    (void)madvise(p, bytes, MADV_HUGEPAGE);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) {
    if (n * sizeof(T) < huge_threshold)
      ::operator delete(p, std::align_val_t(Align));
    else
      ::operator delete(p, std::align_val_t(huge_page));
  }
  template <class U>
  bool operator==(const AlignedAllocator<U, Align>&) const { return true; }
};

/// std::vector whose data() is 64-byte aligned.
template <class T>
using aligned_vector = std::vector<T, AlignedAllocator<T, 64>>;

/// AlignedAllocator whose resize(n) default-initialises: trivial elements stay unwritten, so
/// an array can be sized first and its pages first touched by the threads that fill it.
template <class T>
struct UninitAllocator : AlignedAllocator<T, 64> {
  template <class U>
  struct rebind {
    using other = UninitAllocator<U>;
  };
  UninitAllocator() = default;
  template <class U>
  UninitAllocator(const UninitAllocator<U>&) {}
  template <class U>
  void construct(U* p) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// aligned_vector whose resize() leaves trivial elements uninitialised (UninitAllocator).
template <class T>
using uninit_aligned_vector = std::vector<T, UninitAllocator<T>>;

}  // namespace rs
