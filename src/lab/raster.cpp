#include "lab/raster.h"
#include <stb_easy_font.h>
#include <stb_image_write.h>
#include <algorithm>
#include <cmath>
#include <ostream>
#include "core/error.h"
#include "image/output_file.h"

namespace rs::lab {

Canvas::Canvas(int w, int h, Rgb fill) : width(w), height(h), px(size_t(w) * size_t(h) * 3) {
  fill_rect(0, 0, w, h, fill);
}

void Canvas::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  std::copy(c.begin(), c.end(), px.begin() + (ptrdiff_t(y) * width + x) * 3);
}

Rgb Canvas::get(int x, int y) const {
  const uint8_t* p = px.data() + (size_t(y) * size_t(width) + size_t(x)) * 3;
  return {p[0], p[1], p[2]};
}

void Canvas::fill_rect(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, y0); y < std::min(height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(width, x1); ++x) set(x, y, c);
}

void Canvas::text(int x, int y, const std::string& s, Rgb c, int scale) {
  // stb_easy_font emits axis-aligned quads (4 vertices of x, y, z, colour: 16 bytes each)
  static thread_local std::vector<char> buf(1 << 16);
  std::string str = s;
  const int quads = stb_easy_font_print(0, 0, str.data(), nullptr, buf.data(), int(buf.size()));
  const float* v = reinterpret_cast<const float*>(buf.data());
  for (int q = 0; q < quads; ++q) {
    const float* a = v + q * 16;  // vertices 0 and 2 are opposite corners
    const int qx0 = int(std::lround(a[0])), qy0 = int(std::lround(a[1]));
    const int qx1 = int(std::lround(a[8])), qy1 = int(std::lround(a[9]));
    fill_rect(x + qx0 * scale, y + qy0 * scale, x + qx1 * scale, y + qy1 * scale, c);
  }
}

int text_width(const std::string& s, int scale) {
  std::string str = s;
  return stb_easy_font_width(str.data()) * scale;
}

Rgb cost_colour(float t) {
  // inferno at 9 stops
  static constexpr float stops[9][3] = {{0, 0, 4},      {31, 12, 72},   {85, 15, 109},  {136, 34, 106}, {186, 54, 85},
                                        {227, 89, 51},  {249, 140, 10}, {249, 201, 50}, {252, 255, 164}};
  t = std::isnan(t) ? 0.0f : std::clamp(t, 0.0f, 1.0f);
  const float f = t * 8.0f;
  const int i = std::min(7, int(f));
  const float w = f - float(i);
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = uint8_t(std::lround(stops[i][k] * (1.0f - w) + stops[i + 1][k] * w));
  return c;
}

Rgb series_colour(int i) {
  static constexpr Rgb c[8] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                               {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127}};
  return c[i % 8];
}

void write_png(const std::string& path, const Canvas& c) {
  write_output(path, [&](std::ostream& os, bool) {
    const auto put = [](void* ctx, void* data, int size) { static_cast<std::ostream*>(ctx)->write(static_cast<const char*>(data), size); };
    if (!stbi_write_png_to_func(put, &os, c.width, c.height, 3, c.px.data(), c.width * 3))
      throw InputError(path + ": PNG encoding failed");
  });
}

}  // namespace rs::lab
