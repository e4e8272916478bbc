// Test/bench helper: generated closed meshes and the ray sets the traversal kernels are checked
// and timed on (camera, diffuse bounce, shadow, and adversarial sets). Deterministic.
#pragma once
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include "core/aligned.h"
#include "core/ray.h"
#include "scene/camera.h"
#include "scene/scene.h"
#include "traverse/embree_oracle.h"
#include "traverse/traverse.h"

namespace rs::test {

/// Small counter-free RNG (splitmix64) for test data.
struct TestRng {
  uint64_t s;
  explicit TestRng(uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 1) {}
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float uniform() { return float(next() >> 40) * 0x1p-24f; }
  uint32_t below(uint32_t n) { return uint32_t((next() >> 32) % n); }
  Vec3 unit_vector() {
    float z = 2.0f * uniform() - 1.0f, phi = 6.2831853f * uniform(), r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
};

/// Closed UV sphere sharing its vertices (poles included), so it is watertight.
inline TriangleMesh closed_sphere(int segments, int rings, float radius = 1.0f, Vec3 center = Vec3{0.0f}) {
  TriangleMesh m;
  m.positions.push_back(center + Vec3{0, radius, 0});
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      float th = 3.14159265f * float(r) / float(rings), ph = 6.2831853f * float(s) / float(segments);
      m.positions.push_back(center + Vec3{std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)} * radius);
    }
  m.positions.push_back(center + Vec3{0, -radius, 0});
  auto ring = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
  const uint32_t south = uint32_t(m.positions.size() - 1);
  auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
    m.indices.insert(m.indices.end(), {a, b, c});
    m.material.push_back(0);
    m.valid.push_back(1);
  };
  for (int s = 0; s < segments; ++s) tri(0, ring(1, s + 1), ring(1, s));
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      tri(ring(r, s), ring(r, s + 1), ring(r + 1, s + 1));
      tri(ring(r, s), ring(r + 1, s + 1), ring(r + 1, s));
    }
  for (int s = 0; s < segments; ++s) tri(ring(rings - 1, s), ring(rings - 1, s + 1), south);
  return m;
}

/// Closed axis-aligned box [lo, hi], each face an n x n grid, vertices shared across faces.
inline TriangleMesh closed_box(int n, Vec3 lo, Vec3 hi) {
  TriangleMesh m;
  std::map<std::tuple<int, int, int>, uint32_t> ids;
  auto vid = [&](int i, int j, int k) {
    auto [it, fresh] = ids.try_emplace({i, j, k}, uint32_t(m.positions.size()));
    if (fresh) {
      auto lerp = [n](float a, float b, int t) { return t == 0 ? a : (t == n ? b : a + (b - a) * float(t) / float(n)); };
      m.positions.push_back({lerp(lo.x, hi.x, i), lerp(lo.y, hi.y, j), lerp(lo.z, hi.z, k)});
    }
    return it->second;
  };
  auto quad = [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    m.material.insert(m.material.end(), {0, 0});
    m.valid.insert(m.valid.end(), {1, 1});
  };
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      quad(vid(a, b, 0), vid(a, b + 1, 0), vid(a + 1, b + 1, 0), vid(a + 1, b, 0));
      quad(vid(a, b, n), vid(a + 1, b, n), vid(a + 1, b + 1, n), vid(a, b + 1, n));
      quad(vid(0, a, b), vid(0, a, b + 1), vid(0, a + 1, b + 1), vid(0, a + 1, b));
      quad(vid(n, a, b), vid(n, a + 1, b), vid(n, a + 1, b + 1), vid(n, a, b + 1));
      quad(vid(a, 0, b), vid(a + 1, 0, b), vid(a + 1, 0, b + 1), vid(a, 0, b + 1));
      quad(vid(a, n, b), vid(a, n, b + 1), vid(a + 1, n, b + 1), vid(a + 1, n, b));
    }
  return m;
}

/// Bounds of the valid triangles.
inline Bbox3 mesh_bounds(const TriangleMesh& m) {
  Bbox3 b;
  for (size_t i = 0; i < m.triangle_count(); ++i)
    if (m.valid[i])
      for (int k = 0; k < 3; ++k) b.extend(m.vertex(i, k));
  return b;
}

/// Rays as SoA arrays (64-byte aligned), plus the AoS copy for the single-ray oracle calls.
struct RayBatch {
  std::vector<Ray> rays;
  aligned_vector<float> ox, oy, oz, dx, dy, dz, tn, tf;
  void finish() {
    for (auto* v : {&ox, &oy, &oz, &dx, &dy, &dz, &tn, &tf}) v->resize(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) {
      const Ray& r = rays[i];
      ox[i] = r.org.x; oy[i] = r.org.y; oz[i] = r.org.z;
      dx[i] = r.dir.x; dy[i] = r.dir.y; dz[i] = r.dir.z;
      tn[i] = r.tnear; tf[i] = r.tfar;
    }
  }
  RaySoA soa() const { return {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tn.data(), tf.data()}; }
  size_t size() const { return rays.size(); }
};

/// Hit results as SoA arrays.
struct HitBatch {
  aligned_vector<float> t, u, v;
  aligned_vector<uint32_t> prim;
  explicit HitBatch(size_t n) : t(n), u(n), v(n), prim(n) {}
  HitSoA soa() { return {t.data(), u.data(), v.data(), prim.data()}; }
  Hit at(size_t i) const { return {t[i], u[i], v[i], prim[i]}; }
};

/// A look-at camera outside the mesh bounds (used where the scene has none).
inline Camera bounds_camera(const Bbox3& b) {
  Camera c;
  Vec3 ext = b.extent();
  c.target = b.center();
  c.eye = b.center() + Vec3{0.35f * ext.x, 0.25f * ext.y, 1.1f * std::max(ext.x, std::max(ext.y, ext.z))};
  c.vfov_deg = 50.0f;
  return c;
}

/// Camera rays in 4x4 tiles of a square image (random position inside each pixel).
inline std::vector<Ray> camera_rays(const Camera& cam, size_t n, uint64_t seed) {
  const int res = std::max(4, int(std::ceil(std::sqrt(double(n)) / 4.0)) * 4);
  CameraFrame f(cam, res, res);
  TestRng rng(seed);
  std::vector<Ray> out;
  out.reserve(n);
  for (int ty = 0; ty < res && out.size() < n; ty += 4)
    for (int tx = 0; tx < res && out.size() < n; tx += 4)
      for (int k = 0; k < 16 && out.size() < n; ++k)
        out.push_back(f.generate(float(tx + (k & 3)) + rng.uniform(), float(ty + (k >> 2)) + rng.uniform()));
  return out;
}

/// Where rays from `rays` first hit (Embree robust), with geometric normals facing the ray.
struct SurfacePoint {
  Vec3 p, n;
  Vec3 incoming;
};
inline std::vector<SurfacePoint> first_hits(const EmbreeScene& emb, const TriangleMesh& m, const std::vector<Ray>& rays) {
  std::vector<Hit> hits(rays.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 4096), [&](const tbb::blocked_range<size_t>& br) {
    for (size_t i = br.begin(); i < br.end(); ++i) hits[i] = emb.intersect(rays[i]);
  });
  std::vector<SurfacePoint> pts;
  for (size_t i = 0; i < rays.size(); ++i) {
    const Ray& r = rays[i];
    const Hit& h = hits[i];
    if (!h.hit()) continue;
    Vec3 n = normalize(geometric_normal(m, h.prim));
    if (!is_finite(n)) continue;
    if (dot(n, r.dir) > 0) n = -n;
    pts.push_back({r.org + r.dir * h.t, n, r.dir});
  }
  return pts;
}

/// Cosine-distributed bounce rays from surface points, origins offset along the normal.
inline std::vector<Ray> diffuse_rays(const std::vector<SurfacePoint>& pts, size_t n, float eps, uint64_t seed) {
  TestRng rng(seed);
  std::vector<Ray> out;
  if (pts.empty()) return out;
  for (size_t i = 0; i < n; ++i) {
    const SurfacePoint& s = pts[i % pts.size()];
    Vec3 d = normalize(s.n + rng.unit_vector() * 0.999f);
    if (!is_finite(d)) d = s.n;
    out.push_back(Ray{s.p + s.n * eps, 0.0f, d, inf});
  }
  return out;
}

/// Shadow rays from surface points to random points of the light triangles (or of a small
/// square near the top of the bounds), tfar just short of the light.
inline std::vector<Ray> shadow_rays(const std::vector<SurfacePoint>& pts, const Scene* scene, const Bbox3& b, size_t n,
                                    float eps, uint64_t seed) {
  TestRng rng(seed);
  std::vector<Ray> out;
  if (pts.empty()) return out;
  const Vec3 c = b.center(), e = b.extent();
  for (size_t i = 0; i < n; ++i) {
    const SurfacePoint& s = pts[i % pts.size()];
    Vec3 target;
    if (scene && !scene->lights.empty()) {
      const AreaLight& l = scene->lights[rng.below(uint32_t(scene->lights.size()))];
      float a = rng.uniform(), bb = rng.uniform();
      if (a + bb > 1) { a = 1 - a; bb = 1 - bb; }
      const TriangleMesh& m = scene->mesh;
      target = m.vertex(l.prim, 0) * (1 - a - bb) + m.vertex(l.prim, 1) * a + m.vertex(l.prim, 2) * bb;
    } else {
      target = Vec3{c.x + (rng.uniform() - 0.5f) * 0.2f * e.x, b.hi.y - 0.02f * e.y, c.z + (rng.uniform() - 0.5f) * 0.2f * e.z};
    }
    Vec3 o = s.p + s.n * eps;
    out.push_back(Ray{o, 0.0f, target - o, 0.999f});
  }
  return out;
}

/// Names of the adversarial sets made by adversarial_rays.
inline std::vector<std::string> adversarial_set_names() {
  return {"vertices", "edges", "grazing", "axis_aligned", "on_surface", "tnear", "tight_tfar", "back_faces"};
}

/// Adversarial rays for one set name (see adversarial_set_names). Closed meshes: rays through
/// vertices and edges must hit one of the triangles sharing them.
inline std::vector<Ray> adversarial_rays(const std::string& set, const TriangleMesh& m, const EmbreeScene& emb,
                                         size_t n, uint64_t seed) {
  TestRng rng(seed);
  const Bbox3 b = mesh_bounds(m);
  const Vec3 c = b.center(), e = b.extent();
  const float diag = length(e);
  std::vector<uint32_t> tris;
  for (size_t i = 0; i < m.triangle_count(); ++i)
    if (m.valid[i]) tris.push_back(uint32_t(i));
  auto outside = [&] { return c + rng.unit_vector() * (0.75f * diag * (1.0f + rng.uniform())); };
  auto any_point = [&] { return Vec3{b.lo.x + rng.uniform() * e.x, b.lo.y + rng.uniform() * e.y, b.lo.z + rng.uniform() * e.z}; };
  auto surface = [&](uint32_t t) {
    float a = rng.uniform(), bb = rng.uniform();
    if (a + bb > 1) { a = 1 - a; bb = 1 - bb; }
    return m.vertex(t, 0) * (1 - a - bb) + m.vertex(t, 1) * a + m.vertex(t, 2) * bb;
  };
  std::vector<Ray> out;
  out.reserve(n);
  while (out.size() < n) {
    const uint32_t t = tris[rng.below(uint32_t(tris.size()))];
    const Vec3 v0 = m.vertex(t, 0), v1 = m.vertex(t, 1), v2 = m.vertex(t, 2);
    Ray r;
    if (set == "vertices") {
      // from outside or inside the bounds exactly at a vertex (t = 1)
      Vec3 o = rng.uniform() < 0.5f ? outside() : any_point();
      r = Ray{o, 0.0f, m.vertex(t, int(rng.below(3))) - o, inf};
    } else if (set == "edges") {
      const int k = int(rng.below(3));
      const Vec3 a = m.vertex(t, k), bb = m.vertex(t, (k + 1) % 3);
      const float s = rng.uniform();
      Vec3 o = rng.uniform() < 0.5f ? outside() : any_point();
      r = Ray{o, 0.0f, (a + (bb - a) * s) - o, inf};
    } else if (set == "grazing") {
      // nearly in the plane of a triangle, aimed at a point on it
      Vec3 n = normalize(cross(v1 - v0, v2 - v0));
      if (!is_finite(n)) continue;
      Vec3 p = surface(t);
      Vec3 in = normalize(cross(n, rng.unit_vector()));
      if (!is_finite(in)) continue;
      Vec3 d = in + n * ((rng.uniform() - 0.5f) * 1e-3f);
      r = Ray{p - d * (0.5f * diag), 0.0f, d, inf};
    } else if (set == "axis_aligned") {
      // direction along one axis (two components exactly 0), through a vertex, an edge point or random
      const int axis = int(rng.below(3));
      Vec3 d{0.0f};
      d[axis] = rng.uniform() < 0.5f ? 1.0f : -1.0f;
      if (rng.uniform() < 0.5f) d[(axis + 1) % 3] = d[(axis + 2) % 3] = -0.0f;  // negative zeros too
      const float pick = rng.uniform();
      Vec3 p = pick < 0.4f ? m.vertex(t, int(rng.below(3))) : (pick < 0.7f ? (v0 + v1) * 0.5f : surface(t));
      const float back = rng.uniform() < 0.5f ? diag : 0.0f;  // from outside or from the point itself
      Vec3 o = p - d * back;
      r = Ray{o, back == 0.0f ? 1e-6f * diag : 0.0f, d, inf};
    } else if (set == "on_surface") {
      // origin on a triangle, tnear excludes the self hit
      r = Ray{surface(t), 1e-4f * diag, rng.unit_vector(), inf};
    } else if (set == "tnear") {
      Vec3 o = outside();
      Vec3 d = surface(t) - o;
      r = Ray{o, 0.2f + 0.9f * rng.uniform(), d, inf};
    } else if (set == "tight_tfar") {
      // tfar just before or just after the reference hit
      Vec3 o = rng.uniform() < 0.5f ? outside() : any_point();
      Ray probe{o, 0.0f, surface(t) - o, inf};
      Hit h = emb.intersect(probe);
      if (!h.hit()) continue;
      probe.tfar = h.t * (rng.uniform() < 0.5f ? 1.0f - 1e-4f : 1.0f + 1e-4f);
      r = probe;
    } else if (set == "back_faces") {
      // from behind a triangle through it
      Vec3 n = normalize(cross(v1 - v0, v2 - v0));
      if (!is_finite(n)) continue;
      Vec3 p = surface(t);
      Vec3 d = normalize(rng.unit_vector() * 0.7f + n);
      r = Ray{p - d * (0.01f * diag), 0.0f, d, inf};
    } else {
      throw std::runtime_error("unknown adversarial set " + set);
    }
    if (!is_finite(r.dir) || (r.dir.x == 0 && r.dir.y == 0 && r.dir.z == 0)) continue;
    out.push_back(r);
  }
  return out;
}

struct NamedRays {
  std::string name;
  std::vector<Ray> rays;
};

/// Whether ray set `name` is checked: all unless RS_ORACLE_SETS lists names (comma-separated),
/// for re-running or profiling single sets of the full suite by hand.
inline bool set_selected(const std::string& name) {
  const char* v = std::getenv("RS_ORACLE_SETS");
  if (!v || !*v) return true;
  const std::string list = std::string(",") + v + ",";
  return list.find("," + name + ",") != std::string::npos;
}

/// The standard ray sets for a mesh: camera, diffuse, shadow, then each adversarial set (those
/// not selected by RS_ORACLE_SETS are left empty, except camera rays, which the others need).
inline std::vector<NamedRays> make_ray_sets(const TriangleMesh& m, const Scene* scene, const Camera& cam,
                                            const EmbreeScene& emb, size_t n, uint64_t seed, bool adversarial = true) {
  const Bbox3 b = mesh_bounds(m);
  const float eps = 1e-4f * length(b.extent());
  std::vector<NamedRays> sets;
  sets.push_back({"camera", camera_rays(cam, n, seed)});
  const std::vector<SurfacePoint> pts = first_hits(emb, m, sets[0].rays);
  sets.push_back({"diffuse", set_selected("diffuse") ? diffuse_rays(pts, n, eps, seed + 1) : std::vector<Ray>{}});
  sets.push_back({"shadow", set_selected("shadow") ? shadow_rays(pts, scene, b, n, eps, seed + 2) : std::vector<Ray>{}});
  if (!set_selected("camera")) sets[0].rays.clear();
  if (adversarial)
    for (const std::string& a : adversarial_set_names())
      sets.push_back({a, set_selected(a) ? adversarial_rays(a, m, emb, n, seed + 3) : std::vector<Ray>{}});
  return sets;
}

}  // namespace rs::test
