#include "scene/texture.h"
#include <array>
#include <cmath>

namespace rs {

const float* srgb8_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const float c = float(i) / 255.0f;
      t[size_t(i)] = c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
    }
    return t;
  }();
  return table.data();
}

bool Texture::consistent() const {
  if (width <= 0 || height <= 0) return srgb8.empty() && rgb.empty();
  const size_t n = size_t(width) * size_t(height);
  return srgb8.empty() ? rgb.size() == 3 * n : srgb8.size() == n && rgb.empty();
}

Vec3 Texture::texel(size_t i) const {
  if (srgb8.empty()) return {rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]};
  const float* t = srgb8_table();
  const uint32_t c = srgb8[i];
  return {t[c & 255u], t[(c >> 8) & 255u], t[(c >> 16) & 255u]};
}

}  // namespace rs
