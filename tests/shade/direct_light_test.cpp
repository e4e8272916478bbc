// End to end through the shading kernel: direct lighting of a Lambertian floor by a square area
// light, estimated by NEE + BSDF sampling with MIS (max_depth 1, a two-line "traversal" of the
// light plane), equals the analytic irradiance (Lambert's polygon formula) times albedo / pi.
#include <gtest/gtest.h>
#include <cmath>
#include "shade/shade.h"
#include "shade_scene_util.h"

using namespace rs;
using namespace rs::test;

namespace {

/// Triangle containing p (on the mesh) and its barycentrics (b1, b2), by brute force.
bool locate(const Scene& s, Vec3 p, uint32_t first, uint32_t last, uint32_t& prim, float& b1, float& b2) {
  for (uint32_t t = first; t < last; ++t) {
    Vec3 a = s.mesh.vertex(t, 0), e1 = s.mesh.vertex(t, 1) - a, e2 = s.mesh.vertex(t, 2) - a, d = p - a;
    Vec3 n = cross(e1, e2);
    float inv = 1.0f / dot(n, n);
    float u = dot(cross(d, e2), n) * inv, v = dot(cross(e1, d), n) * inv;
    if (u >= -1e-6f && v >= -1e-6f && u + v <= 1.0f + 1e-6f) {
      prim = t, b1 = u, b2 = v;
      return true;
    }
  }
  return false;
}

/// Irradiance at p (normal +y) from a uniform polygon of radiance le (Lambert's formula).
double polygon_irradiance(Vec3 p, const std::vector<Vec3>& poly, double le) {
  double sum = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    Vec3 a = normalize(poly[i] - p), b = normalize(poly[(i + 1) % poly.size()] - p);
    double ang = std::acos(std::clamp(double(dot(a, b)), -1.0, 1.0));
    Vec3 g = normalize(cross(a, b));
    sum += ang * g.y;
  }
  return 0.5 * le * std::fabs(sum);
}

class ShadeDirectLight : public PerIsa {};
INSTANTIATE_TEST_SUITE_P(Isa, ShadeDirectLight, RS_ALL_ISAS, isa_param_name);

}  // namespace

TEST_P(ShadeDirectLight, NeeAndBsdfSamplingWithMisMatchAnalytic) {
  std::vector<Material> mats(1);
  mats[0].base_color = Vec3(0.5f);
  Scene scene = make_material_scene(mats, 2);  // floor [-1, 1]^2 at y = 0, light [-1, 1]^2 at y = 3
  ShadingData sd(scene);
  const ShadingContext& ctx = sd.context();
  const uint32_t ntri = uint32_t(scene.mesh.triangle_count());
  const Vec3 x{0.3f, 0.0f, -0.2f};
  const double expected = 0.5 / M_PI * polygon_irradiance(x, {{-1, 3, -1}, {1, 3, -1}, {1, 3, 1}, {-1, 3, 1}}, 5.0);

  const size_t n = 8192;
  uint32_t prim;
  float b1, b2;
  ASSERT_TRUE(locate(scene, x, 0, ntri - 2, prim, b1, b2));
  const Isa isa = GetParam();
  RayHitBuffers cam;
  PathBuffers paths;
  cam.resize(n);
  paths.resize(n);
  for (size_t i = 0; i < n; ++i) {  // camera rays straight down onto x
    cam.org[0][i] = x.x, cam.org[1][i] = 1.0f, cam.org[2][i] = x.z;
    cam.dir[0][i] = 0.0f, cam.dir[1][i] = -1.0f, cam.dir[2][i] = 0.0f;
    cam.t[i] = 1.0f, cam.u[i] = b1, cam.v[i] = b2, cam.prim[i] = prim, cam.path[i] = uint32_t(i);
    for (int c = 0; c < 3; ++c) paths.throughput[c][i] = 1.0f, paths.radiance[c][i] = 0.0f;
    paths.pixel[i] = 7, paths.sample[i] = uint32_t(i), paths.bounce[i] = 0, paths.prev_pdf[i] = 0.0f;
  }
  ShadeConfig cfg;
  cfg.max_depth = 1;
  ShadeOutBuffers out;
  out.resize(n);
  ShadeStats stats;
  std::vector<uint32_t> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = uint32_t(i);
  PathStateSoA pv = paths.view();
  shade(isa, ctx, cfg, 0, ids.data(), n, cam.view(), pv, out.out, stats);
  // shadow rays are never occluded here
  const ShadowStreamOut& sh = out.out.shadow;
  for (size_t i = 0; i < sh.count; ++i)
    for (int c = 0; c < 3; ++c) paths.radiance[c][sh.path[i]] += sh.contrib[c][i];
  // "trace" the extension rays against the light plane
  const RayStreamOut& ex = out.out.ext;
  RayHitBuffers hits;
  hits.resize(ex.count);
  std::vector<uint32_t> hit_ids;
  for (size_t i = 0; i < ex.count; ++i) {
    Vec3 o{ex.org[0][i], ex.org[1][i], ex.org[2][i]}, d{ex.dir[0][i], ex.dir[1][i], ex.dir[2][i]};
    if (d.y <= 0.0f) continue;
    float t = (3.0f - o.y) / d.y;
    Vec3 q = o + d * t;
    uint32_t lp;
    float l1, l2;
    if (!locate(scene, q, ntri - 2, ntri, lp, l1, l2)) continue;
    size_t k = hit_ids.size();
    for (int c = 0; c < 3; ++c) hits.org[c][k] = o[c], hits.dir[c][k] = d[c];
    hits.t[k] = t, hits.u[k] = l1, hits.v[k] = l2, hits.prim[k] = lp, hits.path[k] = ex.path[i];
    hit_ids.push_back(uint32_t(k));
  }
  ShadeOutBuffers out2;
  out2.resize(hit_ids.size());
  shade(isa, ctx, cfg, ctx.material_count - 1, hit_ids.data(), hit_ids.size(), hits.view(), pv, out2.out, stats);
  EXPECT_EQ(out2.out.ext.count, 0u) << "max_depth 1 ends at the light";
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += paths.radiance[0][i];
  EXPECT_NEAR(sum / n, expected, 0.02 * expected) << isa_name(isa);
}
