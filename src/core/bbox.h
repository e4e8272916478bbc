// Axis-aligned bounding box.
#pragma once
#include <limits>
#include "core/vec3.h"

namespace rs {

struct Bbox3 {
  Vec3 lo{std::numeric_limits<float>::infinity()};
  Vec3 hi{-std::numeric_limits<float>::infinity()};

  RS_INLINE bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  RS_INLINE void extend(Vec3 p) { lo = min(lo, p); hi = max(hi, p); }
  RS_INLINE void extend(const Bbox3& b) { lo = min(lo, b.lo); hi = max(hi, b.hi); }
  RS_INLINE Vec3 extent() const { return hi - lo; }
  RS_INLINE Vec3 center() const { return (lo + hi) * 0.5f; }
  /// Surface area; 0 for an empty box.
  RS_INLINE float area() const {
    if (empty()) return 0.0f;
    Vec3 d = extent();
    return 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
  }
  RS_INLINE bool contains(const Bbox3& b) const {
    return b.lo.x >= lo.x && b.lo.y >= lo.y && b.lo.z >= lo.z && b.hi.x <= hi.x && b.hi.y <= hi.y &&
           b.hi.z <= hi.z;
  }
};

}  // namespace rs
