// Per-pixel comparison of two renders, shared by the integrator tests.
#pragma once
#include <algorithm>
#include <cmath>
#include "image/film.h"

namespace rs::test {

/// Fraction of pixels whose channels differ by more than rel * max(1, |a|) + 1e-4.
inline double mismatch_fraction(const Film& a, const Film& b, double rel) {
  size_t bad = 0;
  for (size_t i = 0; i < a.pixel_count(); ++i) {
    bool ok = true;
    for (int c = 0; c < 3; ++c) {
      const double x = a.rgb[3 * i + c], y = b.rgb[3 * i + c];
      ok &= std::fabs(x - y) <= rel * std::max(1.0, std::fabs(x)) + 1e-4;
    }
    bad += !ok;
  }
  return double(bad) / double(a.pixel_count());
}

}  // namespace rs::test
