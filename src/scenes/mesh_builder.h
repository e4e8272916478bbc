// Shape generators shared by the builtin scenes: each appends a tessellated shape with unit
// per-vertex normals and UVs to a TriangleMesh, all of its triangles using one material.
#pragma once
#include <cstdint>
#include "core/vec3.h"
#include "scene/scene.h"

namespace rs {

/// Rigid placement: local point p maps to origin + p.x * x + p.y * y + p.z * z. The axes are
/// orthonormal, so normals transform with the same axes.
struct Frame {
  Vec3 origin{0.0f};
  Vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};

  Vec3 point(Vec3 p) const { return origin + x * p.x + y * p.y + z * p.z; }
  Vec3 vector(Vec3 v) const { return x * v.x + y * v.y + z * v.z; }

  /// Frame at `origin`, rotated by `radians` about +y.
  static Frame rotate_y(Vec3 origin, float radians);
  /// Frame at `origin` whose local +y is `up` (normalised here); x and z complete it.
  static Frame with_up(Vec3 origin, Vec3 up, float twist_radians = 0.0f);
};

/// Appends shapes to a mesh. Triangles wind counter-clockwise seen from the side the normals
/// point to, so geometric and shading normals agree. Seam vertices are duplicated (for UVs)
/// but share bit-identical positions, so closed shapes are watertight.
class MeshBuilder {
 public:
  explicit MeshBuilder(TriangleMesh& mesh) : mesh_(mesh) {}

  /// All shapes appended from now on use material `id`.
  void set_material(uint32_t id) { material_ = id; }

  /// Reserves room for this many more vertices and triangles (a hint: avoids regrowing
  /// the arrays of a 300K-triangle scene several times).
  void reserve(size_t vertices, size_t triangles);

  /// Appends one vertex (the normal is normalised here); returns its index.
  uint32_t vertex(Vec3 p, Vec3 n, Vec2 uv);
  /// Appends triangle (a, b, c) with the current material.
  void triangle(uint32_t a, uint32_t b, uint32_t c);

  /// Parallelogram corner + s * edge_u + t * edge_v, s, t in [0,1], split into nu x nv cells
  /// (2 triangles each); normal = normalize(cross(edge_u, edge_v)), uv = (s, t) * uv_scale.
  void quad(Vec3 corner, Vec3 edge_u, Vec3 edge_v, int nu = 1, int nv = 1, Vec2 uv_scale = {1, 1});
  /// Box with half extents `half` in frame `f`, each face split into n x n cells.
  void box(const Frame& f, Vec3 half, int n = 1);
  /// UV sphere: `segments` around the local y axis, `rings` from pole to pole
  /// (2 * segments * (rings - 1) triangles). u = longitude / 2pi, v = colatitude / pi.
  void sphere(const Frame& f, float radius, int segments, int rings);
  /// Torus around local y: major radius R, tube radius r, nu x nv cells.
  void torus(const Frame& f, float major, float minor, int nu, int nv);
  /// Capped cylinder along local y from 0 to height, `segments` around, `rows` along the side.
  void cylinder(const Frame& f, float radius, float height, int segments, int rows = 1);
  /// (p, q) torus knot tube (Three.js TorusKnotGeometry frame), `segments` along x `sides` around.
  void torus_knot(const Frame& f, float radius, float tube, int p, int q, int segments, int sides);
  /// Surface swept by a profile curve (points in the local y-z plane) extruded along local x
  /// from -half_width to +half_width; profile normals are perpendicular to the curve, pointing
  /// to its left (+z side for a curve going up in y). u = x, v = arc length, both normalised.
  void extrude(const Frame& f, const Vec2* profile, int count, float half_width, int nx);

  size_t triangle_count() const { return mesh_.material.size(); }

 private:
  /// Grid of (nu + 1) x (nv + 1) vertices starting at `first`, row-major in v, two triangles per cell.
  void grid(uint32_t first, int nu, int nv);

  TriangleMesh& mesh_;
  uint32_t material_ = 0;
};

}  // namespace rs
