// 64-byte aligned storage for SoA streams and BVH nodes.
#pragma once
#include <cstddef>
#include <new>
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
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Align))); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(Align)); }
  template <class U>
  bool operator==(const AlignedAllocator<U, Align>&) const { return true; }
};

/// std::vector whose data() is 64-byte aligned.
template <class T>
using aligned_vector = std::vector<T, AlignedAllocator<T, 64>>;

}  // namespace rs
