// Environment light seen by rays that leave the scene: a constant colour or an
// equirectangular (latitude-longitude) EXR map. Reached only by BSDF-sampled rays (no
// next-event estimation for the environment), so its MIS weight is 1.
#pragma once
#include <string>
#include "core/vec3.h"
#include "image/film.h"

namespace rs {

class Environment {
 public:
  /// No environment: black.
  Environment() = default;
  /// Uniform radiance.
  static Environment constant(Vec3 radiance);
  /// Equirectangular map from an EXR file, scaled; +y is up, u = 0 at -z... see radiance().
  /// Throws InputError for unreadable files.
  static Environment from_exr(const std::string& path, float scale);

  bool black() const { return !map_ && color_.x == 0.0f && color_.y == 0.0f && color_.z == 0.0f; }
  /// Radiance arriving from direction -d... i.e. seen looking along d (d need not be normalised).
  /// Map lookup: u = atan2(d.x, -d.z) / 2pi + 0.5, v = acos(d.y) / pi (v = 0 at the zenith).
  Vec3 radiance(Vec3 d) const;

 private:
  Vec3 color_{0.0f};
  bool map_ = false;
  Film image_;
  float scale_ = 1.0f;
};

}  // namespace rs
