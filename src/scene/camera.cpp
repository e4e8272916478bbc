#include "scene/camera.h"
#include <cmath>

namespace rs {

CameraFrame::CameraFrame(const Camera& c, int width, int height) {
  Vec3 w = normalize(c.eye - c.target);
  Vec3 u = normalize(cross(c.up, w));
  Vec3 v = cross(w, u);
  float half_h = std::tan(c.vfov_deg * 0.5f * 3.14159265358979f / 180.0f);
  float half_w = half_h * float(width) / float(height);
  eye = c.eye;
  du = u * (2.0f * half_w / float(width));
  dv = v * (-2.0f * half_h / float(height));  // image rows go down
  top_left = -w - u * half_w + v * half_h;   // top-left corner of the film at distance 1
}

}  // namespace rs
