#include "image/png_io.h"
#include <stb_image_write.h>
#include <cmath>
#include <cstdint>
#include <vector>
#include "core/error.h"
#include "image/output_file.h"

namespace rs {

float linear_to_srgb(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

static float aces_fit(float x) {
  // Narkowicz's fit of the ACES RRT+ODT curve.
  const float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
  return std::clamp(x * (a * x + b) / (x * (c * x + d) + e), 0.0f, 1.0f);
}

Vec3 tonemap_pixel(Vec3 c, Tonemap op, float exposure) {
  c = c * std::exp2(exposure);
  auto map = [op](float v) {
    if (!std::isfinite(v)) v = 0.0f;
    return linear_to_srgb(op == Tonemap::aces ? aces_fit(v) : v);
  };
  return {map(c.x), map(c.y), map(c.z)};
}

void write_png(const std::string& path, const Film& film, Tonemap op, float exposure) {
  std::vector<uint8_t> px(film.pixel_count() * 3);
  for (size_t i = 0; i < film.pixel_count(); ++i) {
    Vec3 c = tonemap_pixel({film.rgb[3 * i], film.rgb[3 * i + 1], film.rgb[3 * i + 2]}, op, exposure);
    for (int k = 0; k < 3; ++k) px[3 * i + k] = uint8_t(std::lround(c[k] * 255.0f));
  }
  write_output(path, [&](std::ostream& os, bool) {
    const auto put = [](void* ctx, void* data, int size) {
      static_cast<std::ostream*>(ctx)->write(static_cast<const char*>(data), size);
    };
    if (!stbi_write_png_to_func(put, &os, film.width, film.height, 3, px.data(), film.width * 3))
      throw InputError(path + ": cannot encode PNG");
  });
}

}  // namespace rs
