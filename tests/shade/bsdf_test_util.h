// Helpers shared by the shade tests: BSDF configurations in a local frame (n = z).
#pragma once
#include <cmath>
#include <ostream>
#include <string>
#include <vector>
#include "shade/bsdf.h"

namespace rs::test {

/// A named BSDF configuration at W lanes (every lane the same parameters).
struct BsdfConfig {
  std::string name;
  MaterialType type;
  bool smooth = false;
  bool complex_ior = false;
  float alpha = 0.3f;
  float ior = 1.5f;
  Vec3 albedo{0.7f}, f0{0.04f}, eta{1.0f}, k{0.0f};
};

inline void PrintTo(const BsdfConfig& c, std::ostream* os) { *os << c.name; }

template <int W>
Bsdf<W> make_test_bsdf(const BsdfConfig& c) {
  using F = vfloat<W>;
  Bsdf<W> b;
  b.type = c.type;
  b.smooth = c.smooth;
  b.complex_ior = c.complex_ior;
  b.ior = F(c.ior);
  b.frame = Frame<W>(Vec3v<W>(F(0.0f), F(0.0f), F(1.0f)));
  b.ng = b.frame.n;
  b.albedo = Vec3v<W>(c.albedo);
  b.f0 = Vec3v<W>(c.f0);
  b.eta = Vec3v<W>(c.eta);
  b.k = Vec3v<W>(c.k);
  b.alpha = F(c.alpha);
  return b;
}

inline std::vector<BsdfConfig> rough_configs() {
  using MT = MaterialType;
  return {
      {"lambert", MT::diffuse, false, false, 1.0f, 1.5f, Vec3(0.7f)},
      {"conductor_a03", MT::conductor, false, false, 0.3f, 1.5f, Vec3(0.7f), Vec3(0.9f, 0.6f, 0.3f)},
      {"conductor_a07", MT::conductor, false, false, 0.7f, 1.5f, Vec3(0.7f), Vec3(0.9f, 0.6f, 0.3f)},
      {"conductor_gold_a04", MT::conductor, false, true, 0.4f, 1.5f, Vec3(0.7f), Vec3(0.0f), Vec3(0.14f, 0.37f, 1.44f),
       Vec3(3.98f, 2.38f, 1.6f)},
      {"plastic_a03", MT::plastic, false, false, 0.3f, 1.5f, Vec3(0.5f, 0.3f, 0.2f), Vec3(0.04f)},
      {"plastic_smooth", MT::plastic, true, false, 0.3f, 1.5f, Vec3(0.5f, 0.3f, 0.2f), Vec3(0.04f)},
      {"dielectric_a03", MT::dielectric, false, false, 0.3f, 1.5f, Vec3(1.0f)},
      {"dielectric_a06_ior133", MT::dielectric, false, false, 0.6f, 1.33f, Vec3(1.0f)},
  };
}

/// Unit direction at polar angle theta (from +z) and azimuth phi.
inline Vec3 spherical(float theta, float phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

}  // namespace rs::test
