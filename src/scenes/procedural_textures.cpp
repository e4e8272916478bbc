#include "scenes/procedural_textures.h"
#include <cmath>
#include "core/rng.h"

namespace rs {
namespace {

void put(Texture& t, int x, int y, Vec3 c) {
  float* p = &t.rgb[3 * (size_t(y) * size_t(t.width) + size_t(x))];
  p[0] = c.x, p[1] = c.y, p[2] = c.z;
}

Texture blank(const char* name, int w, int h) {
  Texture t;
  t.name = name;
  t.width = w, t.height = h;
  t.rgb.assign(size_t(w) * size_t(h) * 3, 0.0f);
  return t;
}

}  // namespace

Texture make_tile_texture(int size, int tiles) {
  Texture t = blank("builtin-tiles", size, size);
  const float tile_px = float(size) / float(tiles);
  const float grout = std::fmax(1.0f, 0.04f * tile_px);
  const Vec3 light(0.78f, 0.72f, 0.62f), dark(0.10f, 0.12f, 0.16f), grout_colour(0.04f);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      int tx = int(float(x) / tile_px), ty = int(float(y) / tile_px);
      float fx = float(x) - float(tx) * tile_px, fy = float(y) - float(ty) * tile_px;
      float edge = std::fmin(std::fmin(fx, tile_px - 1 - fx), std::fmin(fy, tile_px - 1 - fy));
      if (edge < grout) {
        put(t, x, y, grout_colour);
        continue;
      }
      // Per-tile brightness jitter and a faint glaze gradient so the tiles do not look flat.
      float jitter = 0.9f + 0.2f * bits_to_unit_float(hash32(uint32_t(ty * tiles + tx) * 0x9e3779b9u + 5u));
      float glaze = 1.0f - 0.15f * (fx + fy) / (2.0f * tile_px);
      put(t, x, y, ((tx + ty) % 2 ? dark : light) * (jitter * glaze));
    }
  return t;
}

Texture make_uv_grid_texture(int width, int height) {
  Texture t = blank("builtin-uv-grid", width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      float u = (float(x) + 0.5f) / float(width), v = (float(y) + 0.5f) / float(height);
      // Hue wheel along u (piecewise-linear RGB), darker toward the poles.
      float h = u * 6.0f;
      Vec3 hue(std::fmin(1.0f, std::fmax(0.0f, std::fabs(h - 3.0f) - 1.0f)),
               std::fmin(1.0f, std::fmax(0.0f, 2.0f - std::fabs(h - 2.0f))),
               std::fmin(1.0f, std::fmax(0.0f, 2.0f - std::fabs(h - 4.0f))));
      float brightness = 0.15f + 0.65f * std::sin(3.14159265f * v);
      Vec3 c = (hue * 0.75f + Vec3(0.1f)) * brightness;
      // Grid lines every 1/24 in u and 1/12 in v, about 2 pixels wide.
      float gu = u * 24.0f, gv = v * 12.0f;
      float du = std::fabs(gu - std::round(gu)) * float(width) / 24.0f;
      float dv = std::fabs(gv - std::round(gv)) * float(height) / 12.0f;
      if (du < 1.0f || dv < 1.0f) c = Vec3(0.85f);
      put(t, x, y, c);
    }
  return t;
}

}  // namespace rs
