#include "integrator/environment.h"
#include <algorithm>
#include <cmath>
#include "core/error.h"
#include "image/exr_io.h"

namespace rs {

Environment Environment::constant(Vec3 radiance) {
  Environment e;
  e.color_ = radiance;
  return e;
}

Environment Environment::from_exr(const std::string& path, float scale) {
  Environment e;
  e.image_ = read_exr(path);
  if (e.image_.width < 1 || e.image_.height < 1) throw InputError(path + ": empty environment map");
  for (float v : e.image_.rgb)
    if (!std::isfinite(v) || v < 0.0f) throw InputError(path + ": environment map has negative or non-finite pixels");
  e.map_ = true;
  e.scale_ = scale;
  return e;
}

Vec3 Environment::radiance(Vec3 d) const {
  if (!map_) return color_;
  d = normalize(d);
  constexpr float pi = 3.14159265358979f;
  float u = std::atan2(d.x, -d.z) / (2.0f * pi) + 0.5f;
  float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / pi;
  int x = std::clamp(int(u * float(image_.width)), 0, image_.width - 1);
  int y = std::clamp(int(v * float(image_.height)), 0, image_.height - 1);
  return image_.get(x, y) * scale_;
}

}  // namespace rs
