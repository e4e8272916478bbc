// Float RGB framebuffer.
#pragma once
#include <cstddef>
#include <vector>
#include "core/vec3.h"

namespace rs {

/// Image of width x height linear RGB pixels, row 0 at the top, stored row-major.
struct Film {
  int width = 0, height = 0;
  std::vector<float> rgb;  ///< 3 floats per pixel

  Film() = default;
  Film(int w, int h) : width(w), height(h), rgb(size_t(w) * size_t(h) * 3, 0.0f) {}
  size_t pixel_count() const { return size_t(width) * size_t(height); }
  Vec3 get(int x, int y) const {
    const float* p = &rgb[(size_t(y) * width + x) * 3];
    return {p[0], p[1], p[2]};
  }
  void set(int x, int y, Vec3 c) {
    float* p = &rgb[(size_t(y) * width + x) * 3];
    p[0] = c.x; p[1] = c.y; p[2] = c.z;
  }
  /// Mean over all pixels and channels.
  double mean() const;
};

}  // namespace rs
