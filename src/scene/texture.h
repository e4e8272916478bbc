// Image texture, row 0 at the top (v = 0), in one of two encodings: the 8-bit sRGB texels of an
// image file, decoded to linear at each lookup through srgb8_table (a third of the memory of
// floats, so more of a scene's textures stay in cache: sponza-dabrovic's 25 MB of float texels
// are 8.4 MB), or linear floats (procedural textures).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "core/vec3.h"

namespace rs {

/// Linear value of each 8-bit sRGB channel value (the sRGB transfer function; 256 entries).
const float* srgb8_table();

struct Texture {
  std::string name;
  int width = 0, height = 0;
  std::vector<uint32_t> srgb8;  ///< width * height texels R | G << 8 | B << 16, sRGB-encoded; or empty
  std::vector<float> rgb;       ///< width * height * 3 linear floats, when srgb8 is empty

  /// True if exactly one encoding holds width * height texels.
  bool consistent() const;
  /// Linear RGB of texel i (row-major).
  Vec3 texel(size_t i) const;
};

}  // namespace rs
