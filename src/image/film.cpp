#include "image/film.h"

namespace rs {

double Film::mean() const {
  double s = 0.0;
  for (float v : rgb) s += v;
  return rgb.empty() ? 0.0 : s / double(rgb.size());
}

}  // namespace rs
