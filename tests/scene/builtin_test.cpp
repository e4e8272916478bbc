// Builtin procedural scenes: loading, determinism, the materials-N contract, Cornell box
// closure (brute-force rays) and mesh sanity (unit normals that agree with the winding).
#include <gtest/gtest.h>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include "core/error.h"
#include "core/rng.h"
#include "scenes/load_scene.h"
#include "scenes/builtin.h"
#include "scenes/builtin_scenes.h"
#include "scenes/mesh_builder.h"

namespace rs {
namespace {

/// Each builtin is generated once per test binary: materials-256 has ~290K triangles.
const Scene& loaded(const std::string& name) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, load_scene("builtin:" + name)).first;
  return it->second;
}

bool same_mesh(const TriangleMesh& a, const TriangleMesh& b) {
  if (a.positions.size() != b.positions.size() || a.uvs.size() != b.uvs.size()) return false;
  for (size_t i = 0; i < a.positions.size(); ++i)
    if (!(a.positions[i] == b.positions[i]) || !(a.normals[i] == b.normals[i])) return false;
  for (size_t i = 0; i < a.uvs.size(); ++i)
    if (a.uvs[i].x != b.uvs[i].x || a.uvs[i].y != b.uvs[i].y) return false;
  return a.indices == b.indices && a.valid == b.valid;
}

bool same_material(const Material& a, const Material& b) {
  return a.name == b.name && a.type == b.type && a.base_color == b.base_color &&
         a.base_color_texture == b.base_color_texture && a.roughness == b.roughness && a.ior == b.ior &&
         a.emission == b.emission && a.pattern == b.pattern && a.color2 == b.color2 &&
         a.pattern_scale == b.pattern_scale && a.octaves == b.octaves;
}

/// Möller-Trumbore; returns t or -1.
float hit_triangle(Vec3 o, Vec3 d, Vec3 p0, Vec3 p1, Vec3 p2) {
  Vec3 e1 = p1 - p0, e2 = p2 - p0, pv = cross(d, e2);
  float det = dot(e1, pv);
  if (std::fabs(det) < 1e-12f) return -1.0f;
  float inv = 1.0f / det;
  Vec3 tv = o - p0;
  float u = dot(tv, pv) * inv;
  if (u < 0.0f || u > 1.0f) return -1.0f;
  Vec3 qv = cross(tv, e1);
  float v = dot(d, qv) * inv;
  if (v < 0.0f || u + v > 1.0f) return -1.0f;
  float t = dot(e2, qv) * inv;
  return t > 1e-4f ? t : -1.0f;
}

TEST(Builtin, EveryBuiltinLoadsAndFinalizes) {
  for (const char* name : {"cornell", "default", "materials-1", "materials-256"}) {
    SCOPED_TRACE(name);
    const Scene& s = loaded(name);
    EXPECT_EQ(s.name, std::string("builtin:") + name);
    EXPECT_GT(s.mesh.triangle_count(), 0u);
    EXPECT_FALSE(s.lights.empty());
    EXPECT_TRUE(s.has_camera);
    EXPECT_TRUE(s.warnings.empty());
    for (uint8_t v : s.mesh.valid) ASSERT_EQ(v, 1);
    for (uint32_t m : s.mesh.material) ASSERT_LT(m, s.materials.size());
  }
  std::vector<std::string> names = builtin_names();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()),
            (std::set<std::string>{"cornell", "default", "materials-N"}));
}

TEST(Builtin, GenerationIsDeterministic) {
  for (const char* name : {"cornell", "default", "materials-16"}) {
    SCOPED_TRACE(name);
    // finalize() leaves an all-valid mesh as it is, so a fresh generation must equal the loaded one.
    Scene a = make_builtin(name);
    const Scene& b = loaded(name);
    EXPECT_TRUE(same_mesh(a.mesh, b.mesh));
    EXPECT_EQ(a.mesh.material, b.mesh.material);
    ASSERT_EQ(a.materials.size(), b.materials.size());
    for (size_t i = 0; i < a.materials.size(); ++i) EXPECT_TRUE(same_material(a.materials[i], b.materials[i]));
    ASSERT_EQ(a.textures.size(), b.textures.size());
    for (size_t i = 0; i < a.textures.size(); ++i) EXPECT_EQ(a.textures[i].rgb, b.textures[i].rgb);
    EXPECT_EQ(a.camera.eye, b.camera.eye);
  }
}

TEST(Builtin, BadNamesThrowInputError) {
  for (const char* name : {"materials-0", "materials-257", "materials-x", "materials-", "materials-1x",
                           "materials--1", "materials-+5", "materials- 5", "materials-99999999999", "nope",
                           "", "Cornell"}) {
    SCOPED_TRACE(name);
    EXPECT_THROW(make_builtin(name), InputError);
    EXPECT_THROW(load_scene(std::string("builtin:") + name), InputError);
  }
}

TEST(Builtin, NormalsUnitAndAgreeWithWinding) {
  for (const char* name : {"cornell", "default", "materials-256"}) {
    SCOPED_TRACE(name);
    const TriangleMesh& m = loaded(name).mesh;
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
      ASSERT_TRUE(is_finite(m.positions[i])) << "vertex " << i;
      ASSERT_TRUE(is_finite(m.normals[i])) << "vertex " << i;
      ASSERT_NEAR(length(m.normals[i]), 1.0f, 1e-5f) << "vertex " << i;
      ASSERT_TRUE(std::isfinite(m.uvs[i].x) && std::isfinite(m.uvs[i].y)) << "vertex " << i;
    }
    // Every triangle is non-degenerate and its vertex normals lie on its front side, so the
    // shapes are wound consistently (counter-clockwise seen from outside).
    for (size_t t = 0; t < m.triangle_count(); ++t) {
      Vec3 ng = geometric_normal(m, t);
      ASSERT_GT(length(ng), 0.0f) << "triangle " << t;
      for (int k = 0; k < 3; ++k)
        ASSERT_GT(dot(normalize(ng), m.normals[m.indices[3 * t + size_t(k)]]), 0.2f) << "triangle " << t;
    }
  }
}

// Glass needs closed surfaces: after welding vertices by exact position, every edge of a closed
// shape is used exactly once in each direction (consistent winding, no cracks at the seams).
TEST(BuiltinMeshBuilder, ClosedShapesAreWatertight) {
  using Shape = void (*)(MeshBuilder&);
  const std::pair<const char*, Shape> shapes[] = {
      {"sphere", [](MeshBuilder& b) { b.sphere(Frame::rotate_y({1, 2, 3}, 0.7f), 1.3f, 17, 9); }},
      {"torus", [](MeshBuilder& b) { b.torus(Frame::with_up({0, 1, 0}, {1, 2, 0.5f}), 1.0f, 0.3f, 23, 11); }},
      {"box", [](MeshBuilder& b) { b.box(Frame::rotate_y({-1, 0.5f, 2}, 0.3f), {0.7f, 0.4f, 1.1f}, 5); }},
      {"cylinder", [](MeshBuilder& b) { b.cylinder(Frame::rotate_y({0, 0, 0}, 1.0f), 0.6f, 2.0f, 19, 4); }},
      {"torus knot", [](MeshBuilder& b) { b.torus_knot(Frame{}, 1.2f, 0.25f, 2, 3, 97, 13); }},
  };
  for (const auto& [name, make] : shapes) {
    SCOPED_TRACE(name);
    TriangleMesh m;
    MeshBuilder b(m);
    make(b);
    std::map<std::tuple<float, float, float>, uint32_t> weld;
    std::vector<uint32_t> id(m.positions.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
      Vec3 p = m.positions[i];
      id[i] = weld.emplace(std::make_tuple(p.x, p.y, p.z), uint32_t(weld.size())).first->second;
    }
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t t = 0; t < m.triangle_count(); ++t)
      for (int k = 0; k < 3; ++k)
        ++directed[{id[m.indices[3 * t + size_t(k)]], id[m.indices[3 * t + size_t((k + 1) % 3)]]}];
    for (const auto& [edge, count] : directed) {
      ASSERT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second << " used twice in one direction";
      ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << "open edge " << edge.first << "-" << edge.second;
    }
  }
}

TEST(BuiltinCornell, MatchesTheMeasuredBox) {
  const Scene& s = loaded("cornell");
  Bbox3 b = s.bounds();
  EXPECT_EQ(b.lo, Vec3(0, 0, 0));
  EXPECT_EQ(b.hi, Vec3(556.0f, 548.8f, 559.2f));
  EXPECT_EQ(s.mesh.triangle_count(), 32u);  // 5 walls, the light, 2 blocks of 5 faces; 2 triangles each
  EXPECT_EQ(s.used_material_count(), 4u);
  ASSERT_EQ(s.lights.size(), 2u);
  float area = 0.0f;
  for (const AreaLight& l : s.lights) {
    area += l.area;
    EXPECT_EQ(l.emission, Vec3(17.0f, 12.0f, 4.0f));
    Vec3 n = geometric_normal(s.mesh, l.prim);
    EXPECT_LT(n.y, 0.0f);  // faces down into the box
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(s.mesh.vertex(l.prim, k).y, 548.7f);
  }
  EXPECT_NEAR(area, 130.0f * 105.0f, 0.5f);
  EXPECT_EQ(s.camera.eye, Vec3(278, 273, -800));
  EXPECT_EQ(s.camera.target, Vec3(278, 273, 0));
  EXPECT_FLOAT_EQ(s.camera.vfov_deg, 37.0f);
}

TEST(BuiltinCornell, ClosedExceptTowardTheCamera) {
  const Scene& s = loaded("cornell");
  const TriangleMesh& m = s.mesh;
  const Vec3 origins[] = {{278, 274, 279}, {100, 400, 100}, {450, 50, 520}, {278, 500, 30}};
  int escaped = 0, rays = 0;
  for (Vec3 o : origins)
    for (uint32_t i = 0; i < 2000; ++i, ++rays) {
      // Uniform direction on the sphere from two hashed numbers.
      float z = 1.0f - 2.0f * bits_to_unit_float(hash32(i * 2u + 1u));
      float phi = 6.2831853f * bits_to_unit_float(hash32(i * 2u + 2u));
      float r = std::sqrt(std::fmax(0.0f, 1.0f - z * z));
      Vec3 d(r * std::cos(phi), r * std::sin(phi), z);
      float best = INFINITY;
      size_t best_tri = 0;
      for (size_t t = 0; t < m.triangle_count(); ++t) {
        float h = hit_triangle(o, d, m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2));
        if (h > 0.0f && h < best) best = h, best_tri = t;
      }
      if (!std::isfinite(best)) {
        // The only way out is through the open front (z = 0) side.
        ASSERT_LT(d.z, 0.0f) << "ray " << i << " from (" << o.x << "," << o.y << "," << o.z << ") escaped";
        ++escaped;
        continue;
      }
      // From inside, every surface is seen from its front: normals face into the box.
      ASSERT_LT(dot(geometric_normal(m, best_tri), d), 0.0f) << "back face hit by ray " << i;
    }
  EXPECT_GT(escaped, rays / 50);
  EXPECT_LT(escaped, rays / 2);
}

TEST(BuiltinMaterials, UsesExactlyNMaterialsPlusOneLight) {
  for (int n : {1, 7, 16, 256}) {
    SCOPED_TRACE(n);
    const std::string name = "materials-" + std::to_string(n);
    Scene fresh;
    if (n == 7) fresh = make_builtin(name);
    const Scene& s = n == 7 ? fresh : loaded(name);
    ASSERT_EQ(s.materials.size(), size_t(n) + 1);
    EXPECT_EQ(s.used_material_count(), size_t(n) + 1);
    for (int k = 0; k < n; ++k) EXPECT_FALSE(s.materials[size_t(k)].emissive()) << k;
    EXPECT_TRUE(s.materials[size_t(n)].emissive());
  }
}

TEST(BuiltinMaterials, GeometryIsIdenticalForEveryN) {
  const Scene& one = loaded("materials-1");
  const Scene& many = loaded("materials-256");
  const Scene& some = loaded("materials-16");
  EXPECT_GE(one.mesh.triangle_count(), 250000u);
  EXPECT_LE(one.mesh.triangle_count(), 350000u);
  EXPECT_TRUE(same_mesh(one.mesh, many.mesh));
  EXPECT_TRUE(same_mesh(one.mesh, some.mesh));
  EXPECT_EQ(one.lights.size(), many.lights.size());
  EXPECT_EQ(one.camera.eye, many.camera.eye);
  // Only the assignment changes, and the lights are the same triangles for every N.
  for (size_t i = 0; i < many.mesh.triangle_count(); ++i)
    ASSERT_EQ(many.mesh.material[i] == 256, some.mesh.material[i] == 16) << "triangle " << i;
  EXPECT_NE(many.mesh.material, some.mesh.material);
}

TEST(BuiltinMaterials, SmallerNIsAPrefixOfLargerN) {
  const Scene& some = loaded("materials-16");
  const Scene& many = loaded("materials-256");
  for (size_t k = 0; k < 16; ++k) EXPECT_TRUE(same_material(some.materials[k], many.materials[k])) << k;
  std::set<std::string> names;
  for (size_t k = 0; k < 256; ++k) names.insert(many.materials[k].name);
  EXPECT_EQ(names.size(), 256u);
}

TEST(BuiltinMaterials, MixesCheapAndExpensiveShaders) {
  const Scene& s = loaded("materials-256");
  std::set<MaterialType> types;
  std::set<Pattern> patterns;
  int many_octaves = 0, plain = 0;
  for (size_t k = 0; k < 256; ++k) {
    const Material& m = s.materials[k];
    types.insert(m.type);
    patterns.insert(m.pattern);
    many_octaves += m.pattern != Pattern::none && m.octaves >= 8;
    plain += m.pattern == Pattern::none && (m.type == MaterialType::diffuse || m.type == MaterialType::plastic);
  }
  EXPECT_EQ(types.size(), 4u);
  for (Pattern p : {Pattern::none, Pattern::marble, Pattern::wood, Pattern::fbm, Pattern::layered})
    EXPECT_TRUE(patterns.count(p)) << int(p);
  EXPECT_GT(many_octaves, 32);
  EXPECT_GT(plain, 16);
  // The first 8 materials already mix all four types.
  std::set<MaterialType> first8;
  for (int k = 0; k < 8; ++k) first8.insert(materials_scene_material(k).type);
  EXPECT_EQ(first8.size(), 4u);
}

TEST(BuiltinDefault, ShowsEveryMaterialKind) {
  const Scene& s = loaded("default");
  EXPECT_GT(s.mesh.triangle_count(), 100000u);
  bool conductor = false, dielectric = false, textured = false, patterned = false, diffuse = false;
  std::set<uint32_t> used(s.mesh.material.begin(), s.mesh.material.end());
  for (uint32_t id : used) {
    const Material& m = s.materials[id];
    if (m.emissive()) continue;
    conductor |= m.type == MaterialType::conductor;
    dielectric |= m.type == MaterialType::dielectric;
    diffuse |= m.type == MaterialType::diffuse && m.pattern == Pattern::none && m.base_color_texture < 0;
    patterned |= m.pattern != Pattern::none;
    if (m.base_color_texture >= 0) {
      ASSERT_LT(size_t(m.base_color_texture), s.textures.size());
      textured = true;
    }
  }
  EXPECT_TRUE(conductor && dielectric && textured && patterned && diffuse);
  for (const Texture& t : s.textures) {
    ASSERT_GT(t.width, 0);
    ASSERT_EQ(t.rgb.size(), size_t(t.width) * size_t(t.height) * 3);
    for (float v : t.rgb) ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
  }
  EXPECT_GE(s.lights.size(), 2u);
  // The camera looks at the objects from outside them.
  Bbox3 b = s.bounds();
  EXPECT_TRUE(b.contains(Bbox3{s.camera.target, s.camera.target}));
}

}  // namespace
}  // namespace rs
