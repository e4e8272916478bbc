// Image texture: linear RGB floats, decoded from sRGB at load time.
#pragma once
#include <string>
#include <vector>
#include "core/vec3.h"

namespace rs {

struct Texture {
  std::string name;
  int width = 0, height = 0;
  std::vector<float> rgb;  ///< width * height * 3 linear floats, row 0 at the top (v = 0)
};

}  // namespace rs
