// Generated triangle meshes for the BVH tests.
#pragma once
#include <cstdint>
#include "core/rng.h"
#include "scene/scene.h"

namespace rs::test {

/// Appends triangle (a, b, c) with its own three vertices.
inline void add_triangle(TriangleMesh& m, Vec3 a, Vec3 b, Vec3 c, bool valid = true) {
  uint32_t base = uint32_t(m.positions.size());
  m.positions.insert(m.positions.end(), {a, b, c});
  m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
  m.material.push_back(0);
  m.valid.push_back(valid ? 1 : 0);
}

/// n random triangles of size up to `size` with corners in [0, extent]^3 (fixed seed).
inline TriangleMesh random_soup(size_t n, uint32_t seed = 1, float extent = 1.0f, float size = 0.02f) {
  TriangleMesh m;
  auto r = [&](size_t i, uint32_t d) { return rng_uniform(seed, uint32_t(i), 0, 0, d); };
  for (size_t i = 0; i < n; ++i) {
    Vec3 c{r(i, 0) * extent, r(i, 1) * extent, r(i, 2) * extent};
    Vec3 a = c + Vec3{r(i, 3), r(i, 4), r(i, 5)} * (size * extent);
    Vec3 b = c + Vec3{r(i, 6), r(i, 7), r(i, 8)} * (size * extent);
    add_triangle(m, c, a, b);
  }
  return m;
}

/// An n x n grid of quads (2 triangles each) in the z = 0 plane, sharing vertices.
inline TriangleMesh grid(int n, float scale = 1.0f) {
  TriangleMesh m;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.positions.push_back(Vec3{float(x), float(y), 0.0f} * scale);
  auto v = [n](int x, int y) { return uint32_t(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      m.indices.insert(m.indices.end(), {v(x, y), v(x + 1, y), v(x + 1, y + 1)});
      m.indices.insert(m.indices.end(), {v(x, y), v(x + 1, y + 1), v(x, y + 1)});
      m.material.insert(m.material.end(), {0, 0});
      m.valid.insert(m.valid.end(), {1, 1});
    }
  return m;
}

}  // namespace rs::test
