// Pinhole camera with vertical field of view.
#pragma once
#include "core/ray.h"
#include "core/vec3.h"

namespace rs {

struct Camera {
  Vec3 eye{0, 0, 5};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 1, 0};
  float vfov_deg = 40.0f;
  /// Aspect ratio (width / height) the scene file asked for; 0 = use the image's.
  float aspect = 0.0f;
};

/// Precomputed camera frame for ray generation at one resolution.
struct CameraFrame {
  Vec3 eye, top_left, du, dv;  ///< pixel (px, py) in [0,w)x[0,h), py = 0 at the top
  CameraFrame() = default;
  CameraFrame(const Camera& c, int width, int height);
  /// Ray through film position (fx, fy) in pixels (fractional), direction normalised.
  Ray generate(float fx, float fy) const {
    Vec3 d = normalize(top_left + du * fx + dv * fy);
    return Ray{eye, 0.0f, d, inf};
  }
};

}  // namespace rs
