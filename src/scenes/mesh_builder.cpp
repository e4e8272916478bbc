#include "scenes/mesh_builder.h"
#include <cmath>
#include <vector>
#include "core/error.h"

namespace rs {
namespace {

constexpr float two_pi = 6.28318530717958647f;
constexpr float pi = 3.14159265358979324f;

/// cos/sin of k / n turns; k is reduced mod n first so seam vertices get bit-identical
/// positions (the shapes stay watertight).
Vec2 unit_circle(int k, int n) {
  float a = two_pi * float(k % n) / float(n);
  return {std::cos(a), std::sin(a)};
}

}  // namespace

Frame Frame::rotate_y(Vec3 origin, float radians) {
  Frame f;
  f.origin = origin;
  float c = std::cos(radians), s = std::sin(radians);
  f.x = {c, 0, -s};
  f.z = {s, 0, c};
  return f;
}

Frame Frame::with_up(Vec3 origin, Vec3 up, float twist_radians) {
  Frame f;
  f.origin = origin;
  f.y = normalize(up);
  // Any helper axis not parallel to y, then Gram-Schmidt.
  Vec3 helper = std::fabs(f.y.x) < 0.9f ? Vec3(1, 0, 0) : Vec3(0, 0, 1);
  Vec3 x0 = normalize(cross(f.y, cross(helper, f.y)));
  Vec3 z0 = cross(x0, f.y);
  float c = std::cos(twist_radians), s = std::sin(twist_radians);
  f.x = x0 * c - z0 * s;
  f.z = x0 * s + z0 * c;
  return f;
}

void MeshBuilder::reserve(size_t vertices, size_t triangles) {
  const size_t v = mesh_.positions.size() + vertices, t = mesh_.material.size() + triangles;
  mesh_.positions.reserve(v);
  mesh_.normals.reserve(v);
  mesh_.uvs.reserve(v);
  mesh_.indices.reserve(3 * t);
  mesh_.material.reserve(t);
  mesh_.valid.reserve(t);
}

uint32_t MeshBuilder::vertex(Vec3 p, Vec3 n, Vec2 uv) {
  float len = length(n);
  RS_CHECK(len > 0.0f && std::isfinite(len), "builtin mesh: zero or non-finite normal");
  mesh_.positions.push_back(p);
  mesh_.normals.push_back(n / len);
  mesh_.uvs.push_back(uv);
  return uint32_t(mesh_.positions.size() - 1);
}

void MeshBuilder::triangle(uint32_t a, uint32_t b, uint32_t c) {
  mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
  mesh_.material.push_back(material_);
  mesh_.valid.push_back(1);
}

void MeshBuilder::grid(uint32_t first, int nu, int nv) {
  const uint32_t row = uint32_t(nu + 1);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      uint32_t a = first + uint32_t(j) * row + uint32_t(i);
      triangle(a, a + 1, a + row + 1);
      triangle(a, a + row + 1, a + row);
    }
}

void MeshBuilder::quad(Vec3 corner, Vec3 edge_u, Vec3 edge_v, int nu, int nv, Vec2 uv_scale) {
  const Vec3 n = cross(edge_u, edge_v);
  const uint32_t first = uint32_t(mesh_.positions.size());
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      float s = float(i) / float(nu), t = float(j) / float(nv);
      vertex(corner + edge_u * s + edge_v * t, n, {s * uv_scale.x, t * uv_scale.y});
    }
  grid(first, nu, nv);
}

void MeshBuilder::box(const Frame& f, Vec3 half, int n) {
  // Each face walks the integer lattice [0,n]^3 and every lattice point maps through the same
  // expression, so the faces share bit-identical edge vertices.
  struct Face {
    int axis_u, axis_v, axis_n;
    int dir_u, dir_v;  // +1: lattice index runs 0..n along the face axis, -1: n..0
    int side;          // lattice index (0 or n) on the normal axis, as 0 / 1
  };
  // cross(u, v) points along the outward normal for each face (derived in the table).
  static constexpr Face faces[6] = {
      {2, 1, 0, -1, +1, 1},  // +x: u = -z, v = +y
      {2, 1, 0, +1, +1, 0},  // -x: u = +z, v = +y
      {0, 1, 2, +1, +1, 1},  // +z: u = +x, v = +y
      {0, 1, 2, -1, +1, 0},  // -z: u = -x, v = +y
      {0, 2, 1, +1, -1, 1},  // +y: u = +x, v = -z
      {0, 2, 1, +1, +1, 0},  // -y: u = +x, v = +z
  };
  auto lattice = [&](int axis, int k) { return -half[axis] + 2.0f * half[axis] * (float(k) / float(n)); };
  for (const Face& face : faces) {
    Vec3 normal(0.0f);
    normal[face.axis_n] = face.side ? 1.0f : -1.0f;
    const uint32_t first = uint32_t(mesh_.positions.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        Vec3 p;
        p[face.axis_u] = lattice(face.axis_u, face.dir_u > 0 ? i : n - i);
        p[face.axis_v] = lattice(face.axis_v, face.dir_v > 0 ? j : n - j);
        p[face.axis_n] = face.side ? half[face.axis_n] : -half[face.axis_n];
        vertex(f.point(p), f.vector(normal), {float(i) / float(n), float(j) / float(n)});
      }
    grid(first, n, n);
  }
}

void MeshBuilder::sphere(const Frame& f, float radius, int segments, int rings) {
  RS_CHECK(segments >= 3 && rings >= 2, "sphere needs >= 3 segments and >= 2 rings");
  const uint32_t first = uint32_t(mesh_.positions.size());
  for (int j = 0; j <= rings; ++j) {
    float theta = pi * float(j) / float(rings);
    // Exact poles: sin(pi) is not 0 in float.
    float st = (j == 0 || j == rings) ? 0.0f : std::sin(theta);
    float ct = j == 0 ? 1.0f : (j == rings ? -1.0f : std::cos(theta));
    for (int i = 0; i <= segments; ++i) {
      Vec2 cs = unit_circle(i, segments);
      Vec3 n(st * cs.x, ct, st * cs.y);
      if (j == 0 || j == rings) n = Vec3(0, ct, 0);
      // Pole vertices sit at the middle of their cell in u so the texture does not swirl.
      float u = (j == 0 || j == rings) ? (float(i) + 0.5f) / float(segments) : float(i) / float(segments);
      vertex(f.point(n * radius), f.vector(n), {u, float(j) / float(rings)});
    }
  }
  // Like grid(), minus the degenerate halves of the pole cells.
  const uint32_t row = uint32_t(segments + 1);
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      uint32_t a = first + uint32_t(j) * row + uint32_t(i);
      if (j != 0) triangle(a, a + 1, a + row + 1);
      if (j != rings - 1) triangle(a, a + row + 1, a + row);
    }
}

void MeshBuilder::torus(const Frame& f, float major, float minor, int nu, int nv) {
  const uint32_t first = uint32_t(mesh_.positions.size());
  for (int j = 0; j <= nv; ++j) {
    Vec2 tube = unit_circle(j, nv);
    for (int i = 0; i <= nu; ++i) {
      Vec2 ring = unit_circle(i, nu);
      // The tube angle runs downward on the outside so cross(dP/du, dP/dv) points outward.
      Vec3 n(tube.x * ring.x, -tube.y, tube.x * ring.y);
      Vec3 centre(major * ring.x, 0.0f, major * ring.y);
      vertex(f.point(centre + n * minor), f.vector(n), {float(i) / float(nu), float(j) / float(nv)});
    }
  }
  grid(first, nu, nv);
}

void MeshBuilder::cylinder(const Frame& f, float radius, float height, int segments, int rows) {
  // Angle runs clockwise seen from +y (z = -sin) so the side faces outward.
  auto rim = [&](int i, float y) {
    Vec2 cs = unit_circle(i, segments);
    return Vec3(radius * cs.x, y, -radius * cs.y);
  };
  const uint32_t first = uint32_t(mesh_.positions.size());
  for (int j = 0; j <= rows; ++j) {
    float y = height * float(j) / float(rows);
    for (int i = 0; i <= segments; ++i) {
      Vec3 p = rim(i, y);
      vertex(f.point(p), f.vector(Vec3(p.x, 0.0f, p.z)), {float(i) / float(segments), float(j) / float(rows)});
    }
  }
  grid(first, segments, rows);
  // Caps: fans around a centre vertex, planar UVs.
  for (int cap = 0; cap < 2; ++cap) {
    float y = cap ? height : 0.0f;
    Vec3 n(0.0f, cap ? 1.0f : -1.0f, 0.0f);
    uint32_t centre = vertex(f.point(Vec3(0.0f, y, 0.0f)), f.vector(n), {0.5f, 0.5f});
    for (int i = 0; i < segments; ++i) {
      Vec3 p = rim(i, y);
      vertex(f.point(p), f.vector(n), {0.5f + 0.5f * p.x / radius, 0.5f + 0.5f * p.z / radius});
    }
    for (int i = 0; i < segments; ++i) {
      uint32_t a = centre + 1 + uint32_t(i), b = centre + 1 + uint32_t((i + 1) % segments);
      if (cap)
        triangle(centre, a, b);
      else
        triangle(centre, b, a);
    }
  }
}

void MeshBuilder::torus_knot(const Frame& f, float radius, float tube, int p, int q, int segments, int sides) {
  auto curve = [&](float t) {
    float qt = float(q) / float(p) * t;
    float r = 0.5f * radius * (2.0f + std::cos(qt));
    return Vec3(r * std::cos(t), radius * 0.5f * std::sin(qt), r * std::sin(t));
  };
  const uint32_t first = uint32_t(mesh_.positions.size());
  std::vector<Vec3> ring(size_t(sides) + 1);
  for (int i = 0; i <= segments; ++i) {
    float t = float(p) * two_pi * float(i % segments) / float(segments);
    Vec3 c0 = curve(t), c1 = curve(t + 0.01f);
    // Frame from the chord and the sum of the two points (never parallel for a torus knot).
    Vec3 tangent = c1 - c0;
    Vec3 b = normalize(cross(tangent, c1 + c0));
    Vec3 n = normalize(cross(b, tangent));
    for (int j = 0; j <= sides; ++j) {
      Vec2 cs = unit_circle(j, sides);
      // -b (not +b) makes cross(d/d angle, d/d t) point out of the tube.
      Vec3 dir = n * (-cs.x) - b * cs.y;
      vertex(f.point(c0 + dir * tube), f.vector(dir), {float(i) / float(segments), float(j) / float(sides)});
    }
  }
  // The rows run along the curve: the grid's u is the tube angle and v the curve parameter.
  grid(first, sides, segments);
}

void MeshBuilder::extrude(const Frame& f, const Vec2* profile, int count, float half_width, int nx) {
  RS_CHECK(count >= 2, "extrude needs >= 2 profile points");
  std::vector<float> arc(size_t(count), 0.0f);
  for (int k = 1; k < count; ++k) {
    Vec2 a = profile[k - 1], b = profile[k];
    arc[size_t(k)] = arc[size_t(k) - 1] + std::hypot(b.x - a.x, b.y - a.y);
  }
  const uint32_t first = uint32_t(mesh_.positions.size());
  for (int k = 0; k < count; ++k) {
    // Central-difference tangent (one-sided at the ends); the normal is its left perpendicular.
    Vec2 a = profile[k > 0 ? k - 1 : 0], b = profile[k < count - 1 ? k + 1 : count - 1];
    Vec3 n(0.0f, -(b.y - a.y), b.x - a.x);
    for (int i = 0; i <= nx; ++i) {
      float s = float(i) / float(nx);
      Vec3 p(-half_width + 2.0f * half_width * s, profile[k].x, profile[k].y);
      vertex(f.point(p), f.vector(n), {s, arc[size_t(k)] / arc.back()});
    }
  }
  grid(first, nx, count - 1);
}

}  // namespace rs
