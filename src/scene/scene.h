// The scene model every layer shares: one triangle mesh flattened to world space, a material
// table, textures, area lights and a camera.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "core/bbox.h"
#include "core/ray.h"
#include "core/vec3.h"
#include "scene/camera.h"
#include "scene/material.h"
#include "scene/texture.h"

namespace rs {

/// Triangle i has vertices indices[3i], indices[3i+1], indices[3i+2] into positions (and into
/// normals / uvs where those are non-empty). Triangle numbers follow load order (README:
/// "Triangle numbering"); a dropped triangle (NaN/Inf vertex) keeps its number, has
/// valid[i] == 0 and never hits.
struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  ///< per vertex shading normals, or empty
  std::vector<Vec2> uvs;      ///< per vertex texture coordinates, or empty
  std::vector<uint32_t> indices;
  std::vector<uint32_t> material;  ///< per triangle index into Scene::materials
  std::vector<uint8_t> valid;      ///< per triangle: 1 = usable, 0 = dropped

  size_t triangle_count() const { return material.size(); }
  Vec3 vertex(size_t tri, int k) const { return positions[indices[3 * tri + k]]; }
  bool has_normals() const { return !normals.empty(); }
  bool has_uvs() const { return !uvs.empty(); }
};

/// An emissive triangle, sampled by the integrators' next-event estimation.
struct AreaLight {
  uint32_t prim;  ///< triangle index
  Vec3 emission;  ///< radiance
  float area;
};

struct Scene {
  std::string name;    ///< file path or "builtin:NAME"
  TriangleMesh mesh;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<AreaLight> lights;  ///< filled by finalize()
  Camera camera;
  bool has_camera = false;        ///< the file (or builtin) defined a camera
  std::vector<std::string> warnings;  ///< non-fatal load problems, one line each

  /// Bounds of all valid triangles.
  Bbox3 bounds() const;
  /// Number of distinct materials referenced by valid triangles.
  size_t used_material_count() const;
  /// Drops triangles with non-finite vertices (warning with the count), builds the light list
  /// from emissive materials and sets a bounding-box camera if the scene has none. Throws
  /// InputError for an empty scene (no valid triangle). Loaders and builtins call it last.
  void finalize();
};

/// Geometric normal (unnormalised, right-handed in vertex order) of triangle i.
inline Vec3 geometric_normal(const TriangleMesh& m, size_t i) {
  return cross(m.vertex(i, 1) - m.vertex(i, 0), m.vertex(i, 2) - m.vertex(i, 0));
}

}  // namespace rs
