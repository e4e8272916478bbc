// Direct light in the Cornell reference scene against the exact formula for a polygon light.
// Issue 19 found Cycles' own light sampling 1 % dark on the unshadowed upper walls (2.3 % near
// the light's plane); this checks raystream there without any other renderer.
//
// At depth 1 a pixel holds only the emission it sees and one scattering event (light sampling
// and BSDF sampling combined by MIS). At a Lambert point x (normal n, albedo rho) with the whole
// light in view the radiance is rho / pi * E, and the irradiance from a polygon of radiance L is
// Lambert's E = L / 2 * sum over edges of angle(a_i, a_i+1) * n . normalize(a_i x a_i+1), with
// a_i = v_i - x. The test takes the pixels that see only one wall (or the ceiling), above the
// taller box (no shadow can reach there: every occluder lies below and the light above), finds
// their points by casting 8 x 8 camera rays per pixel against the scene's triangles by brute force (no
// BVH), and compares every mode with the per-pixel average of the formula within the render's
// own noise.
#include <gtest/gtest.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>
#include "noise_compare.h"
#include "reference_util.h"

namespace rs::test {
namespace {

struct D3 {
  double x, y, z;
};
D3 d3(Vec3 v) { return {v.x, v.y, v.z}; }
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
D3 unit(D3 a) { return a * (1.0 / std::sqrt(dot(a, a))); }

/// Irradiance factor (E / L) at x with unit normal n from the triangle (Lambert's formula);
/// the triangle faces x, so the sum has one sign.
double polygon_factor(D3 x, D3 n, const std::array<D3, 3>& v) {
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    const D3 a = v[size_t(i)] - x, b = v[size_t((i + 1) % 3)] - x;
    const D3 c = cross(a, b);
    const double len = std::sqrt(dot(c, c));
    if (len == 0.0) continue;
    s += std::atan2(len, dot(a, b)) * dot(n, c * (1.0 / len));
  }
  return 0.5 * std::fabs(s);
}

struct Hit {
  double t;
  size_t tri;
};

/// Closest hit of the ray among all triangles (Moller-Trumbore, double precision).
std::optional<Hit> closest_hit(const TriangleMesh& m, D3 o, D3 d) {
  std::optional<Hit> best;
  for (size_t i = 0; i < m.triangle_count(); ++i) {
    const D3 p0 = d3(m.vertex(i, 0)), e1 = d3(m.vertex(i, 1)) - p0, e2 = d3(m.vertex(i, 2)) - p0;
    const D3 p = cross(d, e2);
    const double det = dot(e1, p);
    if (std::fabs(det) < 1e-15) continue;
    const D3 s = o - p0;
    const double u = dot(s, p) / det;
    if (u < 0 || u > 1) continue;
    const D3 q = cross(s, e1);
    const double v = dot(d, q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = dot(e2, q) / det;
    if (t > 1e-9 && (!best || t < best->t)) best = Hit{t, i};
  }
  return best;
}

constexpr int sub = 8;

/// The scene, the expected image and the mask of the compared pixels (computed once).
struct DirectLightReference {
  LoadedScene loaded;
  ManifestRow row;
  Film expected;
  std::vector<uint8_t> mask;
  size_t masked = 0;
};

DirectLightReference make_reference() {
  DirectLightReference ref{LoadedScene(load_scene(scenes_dir() + "/cornell.gltf")), {}, {}, {}, 0};
  const std::optional<ManifestRow> row = manifest_row("cornell");
  if (!row) throw std::runtime_error("cornell is not in scenes/manifest.txt");
  ref.row = *row;
  const Scene& sc = ref.loaded.scene;
  const TriangleMesh& m = sc.mesh;
  if (sc.lights.empty()) throw std::runtime_error("cornell.gltf has no light");

  // the light's triangles and radiance; the top of the boxes
  std::vector<std::array<D3, 3>> light;
  Vec3 le(0.0f);
  for (const AreaLight& a : sc.lights) {
    light.push_back({d3(m.vertex(a.prim, 0)), d3(m.vertex(a.prim, 1)), d3(m.vertex(a.prim, 2))});
    le = a.emission;
  }
  double box_top = -1e30;
  for (size_t i = 0; i < m.triangle_count(); ++i)
    if (sc.materials[m.material[i]].name == "box_white")
      for (int k = 0; k < 3; ++k) box_top = std::max(box_top, double(m.vertex(i, k).y));
  if (!(box_top > 0.0)) throw std::runtime_error("cornell.gltf has no box_white triangles");
  for (const auto& t : light)
    for (const D3& v : t)
      if (!(v.y > box_top)) throw std::runtime_error("the light must lie above every occluder");

  // expected image and mask: pixels whose every ray meets the same wall (or the ceiling) above the boxes
  const int w = row->width, h = row->height;
  const CameraFrame cam(sc.camera, w, h);
  ref.expected = Film(w, h);
  ref.mask.assign(size_t(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::array<double, 3> acc{};
      bool ok = true;
      const Material* first = nullptr;
      D3 first_n{0, 0, 0};
      for (int s = 0; s < sub * sub && ok; ++s) {
        const Ray r = cam.generate(float(x + (s % sub + 0.5) / sub), float(y + (s / sub + 0.5) / sub));
        const D3 o = d3(r.org), d = d3(r.dir);
        const std::optional<Hit> hit = closest_hit(m, o, d);
        if (!hit) {
          ok = false;
          break;
        }
        const Material& mat = sc.materials[m.material[hit->tri]];
        const D3 p = o + d * hit->t;
        ok = mat.name.rfind("wall", 0) == 0 && p.y > box_top + 1e-3;
        if (!ok) break;
        D3 n = unit(d3(geometric_normal(m, hit->tri)));
        if (dot(n, d) > 0) n = n * -1.0;
        // one wall per pixel: where two meet, the 8 x 8 rays would only approximate the share of each
        if (!first) {
          first = &mat;
          first_n = n;
        }
        ok = first == &mat && dot(n, first_n) > 0.9999;
        if (!ok) break;
        double f = 0;
        for (const auto& t : light) f += polygon_factor(p, n, t);
        for (int c = 0; c < 3; ++c) acc[size_t(c)] += double(mat.base_color[c]) / M_PI * double(le[c]) * f;
      }
      if (!ok) continue;
      ref.mask[size_t(y) * w + x] = 1;
      ++ref.masked;
      ref.expected.set(x, y, Vec3(float(acc[0] / (sub * sub)), float(acc[1] / (sub * sub)), float(acc[2] / (sub * sub))));
    }
  return ref;
}

const DirectLightReference& reference() {
  static const DirectLightReference ref = make_reference();
  return ref;
}

class CornellDirectLight : public ::testing::TestWithParam<RenderMode> {};

TEST_P(CornellDirectLight, MatchesThePolygonFormula) {
  const RenderMode mode = GetParam();
  if (!mode_runs_here(mode)) GTEST_SKIP() << mode_name(mode) << " mode needs AVX2; direct light not compared";
  const DirectLightReference& ref = reference();
  const int w = ref.row.width, h = ref.row.height;
  ASSERT_GT(ref.masked, size_t(w * h / 5)) << "too few unshadowed wall pixels to test";
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.spp = 2 * ref.row.raystream_spp * spp_scale();
  s.max_depth = 1;  // direct light only
  s.mode = mode;
  const std::vector<Film> t = render_seeds(ref.loaded, s);
  dump_pair(std::string("cornell-direct.") + mode_name(mode), t, {ref.expected});
  const ImageComparison c = compare_within_noise(pointers(t), {&ref.expected}, 8, &ref.mask);
  std::printf("cornell direct light, %s mode, %d spp x %d seeds, %zu pixels against the polygon formula\n%s\n",
              mode_name(mode), s.spp, test_seeds, ref.masked, c.describe().c_str());
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_LT(std::fabs(c.relative(ch)), 0.005) << "channel " << "RGB"[ch];
    EXPECT_LT(std::fabs(c.relative(ch)) / c.relative_sigma(ch), 4.0)
        << "channel " << "RGB"[ch] << ": the mean is off by more than its noise";
  }
  EXPECT_LE(c.beyond_fraction(), 0.01);
}

INSTANTIATE_TEST_SUITE_P(Modes, CornellDirectLight,
                         ::testing::Values(RenderMode::single, RenderMode::packet, RenderMode::stream),
                         [](const ::testing::TestParamInfo<RenderMode>& i) { return std::string(mode_name(i.param)); });

}  // namespace
}  // namespace rs::test
