// A small analytic scene and synthetic hits for the batch shading tests and benchmarks.
#pragma once
#include <cmath>
#include <random>
#include <vector>
#include "core/ray.h"
#include "scene/scene.h"
#include "shade/path_state.h"
#include "shade/shade.h"
#include "simd/isa.h"
#include "support/isa_variants.h"

namespace rs::test {

/// One shading run's path state, output streams and counters.
struct ShadeRun {
  PathBuffers paths;
  ShadeOutBuffers out;
  ShadeStats stats;
  ShadeRun() = default;
  /// Starts from a copy of `init`, with output streams for n appends.
  ShadeRun(const PathBuffers& init, size_t n) : paths(init) { out.resize(n); }
};

/// Adds the quad a, a + e1, a + e1 + e2, a + e2 (two triangles, normal e1 x e2) with material m.
inline void add_quad(Scene& s, Vec3 a, Vec3 e1, Vec3 e2, uint32_t m) {
  uint32_t b = uint32_t(s.mesh.positions.size());
  Vec3 n = normalize(cross(e1, e2));
  for (Vec3 p : {a, a + e1, a + e1 + e2, a + e2}) {
    s.mesh.positions.push_back(p);
    s.mesh.normals.push_back(n);
  }
  s.mesh.uvs.insert(s.mesh.uvs.end(), {Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 1}, Vec2{0, 1}});
  s.mesh.indices.insert(s.mesh.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  s.mesh.material.insert(s.mesh.material.end(), {m, m});
}

/// A grid of quads, one material per quad, cycling through `materials`, plus a ceiling light.
inline Scene make_material_scene(const std::vector<Material>& materials, int grid = 8) {
  Scene s;
  s.name = "test:materials";
  s.materials = materials;
  Material light;
  light.name = "light";
  light.emission = Vec3(5.0f);
  s.materials.push_back(light);
  uint32_t nm = uint32_t(materials.size());
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j)
      add_quad(s, Vec3(float(i) - grid * 0.5f, 0.0f, float(j) - grid * 0.5f), Vec3(0, 0, 1), Vec3(1, 0, 0),
               uint32_t(i * grid + j) % nm);
  // light facing down (normal e1 x e2 = -y)
  add_quad(s, Vec3(-1.0f, 3.0f, -1.0f), Vec3(2, 0, 0), Vec3(0, 0, 2), nm);
  s.finalize();
  return s;
}

/// `n` hits on random non-light triangles, seen from above; paths are slots 0..n-1 with
/// bounce = 0 .. 3 and unit throughput.
inline void make_hits(const Scene& s, size_t n, uint32_t seed, RayHitBuffers& rays, PathBuffers& paths,
                      size_t path_slots = 0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  rays.resize(n);
  paths.resize(std::max(n, path_slots));
  const uint32_t ntri = uint32_t(s.mesh.triangle_count()) - 2;  // the last two are the light
  for (size_t i = 0; i < n; ++i) {
    uint32_t prim = rng() % ntri;
    float b1 = U(rng), b2 = U(rng);
    if (b1 + b2 > 1.0f) { b1 = 1.0f - b1; b2 = 1.0f - b2; }
    Vec3 p = s.mesh.vertex(prim, 0) * (1 - b1 - b2) + s.mesh.vertex(prim, 1) * b1 + s.mesh.vertex(prim, 2) * b2;
    Vec3 org{U(rng) * 6 - 3, 1.0f + U(rng) * 2, U(rng) * 6 - 3};
    Vec3 d = p - org;
    for (int c = 0; c < 3; ++c) {
      rays.org[c][i] = org[c];
      rays.dir[c][i] = d[c] * 0.5f;  // unnormalised on purpose: t = 2
    }
    rays.t[i] = 2.0f;
    rays.u[i] = b1;
    rays.v[i] = b2;
    rays.prim[i] = prim;
    rays.path[i] = uint32_t(i);
    for (int c = 0; c < 3; ++c) {
      paths.throughput[c][i] = 1.0f;
      paths.radiance[c][i] = 0.0f;
    }
    paths.pixel[i] = uint32_t(i / 4);
    paths.sample[i] = uint32_t(i % 4);
    paths.bounce[i] = uint32_t(i % 4);
    paths.prev_pdf[i] = (i % 3) ? 0.0f : 1.0f;
  }
}

/// Cheap and expensive materials of every type.
inline std::vector<Material> test_materials() {
  std::vector<Material> m(8);
  m[0].type = MaterialType::diffuse;
  m[1].type = MaterialType::conductor, m[1].roughness = 0.4f, m[1].base_color = Vec3(0.9f, 0.6f, 0.3f);
  m[2].type = MaterialType::conductor, m[2].roughness = 0.0f, m[2].has_complex_ior = true;
  m[3].type = MaterialType::dielectric, m[3].roughness = 0.0f;
  m[4].type = MaterialType::dielectric, m[4].roughness = 0.3f;
  m[5].type = MaterialType::plastic, m[5].roughness = 0.3f, m[5].pattern = Pattern::marble, m[5].octaves = 6;
  m[6].type = MaterialType::diffuse, m[6].pattern = Pattern::layered, m[6].octaves = 8, m[6].pattern_scale = 2.0f;
  m[7].type = MaterialType::plastic, m[7].roughness = 0.0f, m[7].pattern = Pattern::checker;
  return m;
}

}  // namespace rs::test
