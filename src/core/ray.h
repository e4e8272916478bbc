// Ray and hit records, following ../shared/formats/rays-and-hits.md.
#pragma once
#include <cstdint>
#include <limits>
#include "core/vec3.h"

namespace rs {

constexpr uint32_t invalid_prim = 0xFFFFFFFFu;
constexpr float inf = std::numeric_limits<float>::infinity();

/// A ray; t is in units of dir (dir need not be normalised). A hit counts only for
/// tnear <= t <= tfar, as in Embree.
struct Ray {
  Vec3 org;
  float tnear = 0.0f;
  Vec3 dir;
  float tfar = inf;
};

/// Closest-hit result. u, v are the barycentrics of vertex 1 and vertex 2.
struct Hit {
  float t = inf;
  float u = 0.0f;
  float v = 0.0f;
  uint32_t prim = invalid_prim;
  bool hit() const { return prim != invalid_prim; }
};

}  // namespace rs
