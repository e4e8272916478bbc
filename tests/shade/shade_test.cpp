// Batch shading, one test case per ISA: each SIMD ISA produces the same streams and path
// updates as scalar, masked / unrelated lanes stay untouched, the mixed-material (packet) mode
// equals the sorted mode, and emission (with its MIS weight) and depth limits follow shade.h.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include "shade/counting_sort.h"
#include "shade/shade.h"
#include "shade_scene_util.h"

using namespace rs;
using namespace rs::test;

namespace {

/// Sorts by material and shades each range on its own (no merged remainders).
void shade_each_material(Isa isa, const ShadingData& sd, const ShadeConfig& cfg, const RayHitBuffers& rays,
                         size_t n, ShadeRun& r) {
  MaterialSorter sorter;
  sorter.sort(rays.prim.data(), n, sd.context().geom.material, sd.context().material_count);
  PathStateSoA pv = r.paths.view();
  for (uint32_t m = 0; m < sd.context().material_count; ++m)
    shade(isa, sd.context(), cfg, m, sorter.ids() + sorter.begin(m), sorter.end(m) - sorter.begin(m), rays.view(), pv,
          r.out.out, r.stats);
}

void expect_near_vec(const float* a, const float* b, size_t n, const char* what) {
  for (size_t i = 0; i < n; ++i)
    ASSERT_NEAR(a[i], b[i], 1e-4f * std::max(1.0f, std::fabs(a[i]))) << what << " index " << i;
}

}  // namespace

class ShadePerIsa : public PerIsa {};
class ShadeSimdIsa : public PerIsa {};
INSTANTIATE_TEST_SUITE_P(Isa, ShadePerIsa, RS_ALL_ISAS, isa_param_name);
INSTANTIATE_TEST_SUITE_P(Isa, ShadeSimdIsa, RS_SIMD_ISAS, isa_param_name);

TEST_P(ShadeSimdIsa, ProducesTheSameStreamsAsScalar) {
  Scene scene = make_material_scene(test_materials());
  ShadingData sd(scene);
  const size_t n = 1000;
  RayHitBuffers rays;
  PathBuffers init;
  make_hits(scene, n, 1, rays, init);
  ShadeConfig cfg;
  cfg.rr_start_bounce = 2;
  const Isa isas[2] = {Isa::scalar, GetParam()};
  ShadeRun runs[2] = {ShadeRun(init, n), ShadeRun(init, n)};
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(isa_name(isas[k]));
    shade_each_material(isas[k], sd, cfg, rays, n, runs[k]);
    EXPECT_EQ(runs[k].stats.lanes_active, n);
    const ShadeOutputs& o = runs[k].out.out;
    EXPECT_EQ(o.ext.count + o.finished.count, n) << "every ray continues or finishes";
    EXPECT_GT(o.shadow.count, n / 4);
  }
  const ShadeOutputs& s = runs[0].out.out;
  const ShadeOutputs& o = runs[1].out.out;
  ASSERT_EQ(o.ext.count, s.ext.count);
  ASSERT_EQ(o.shadow.count, s.shadow.count);
  ASSERT_EQ(o.finished.count, s.finished.count);
  EXPECT_TRUE(std::equal(s.ext.path, s.ext.path + s.ext.count, o.ext.path));
  EXPECT_TRUE(std::equal(s.shadow.path, s.shadow.path + s.shadow.count, o.shadow.path));
  EXPECT_TRUE(std::equal(s.finished.path, s.finished.path + s.finished.count, o.finished.path));
  for (int c = 0; c < 3; ++c) {
    expect_near_vec(s.ext.org[c], o.ext.org[c], s.ext.count, "ext org");
    expect_near_vec(s.ext.dir[c], o.ext.dir[c], s.ext.count, "ext dir");
    expect_near_vec(s.shadow.dir[c], o.shadow.dir[c], s.shadow.count, "shadow dir");
    expect_near_vec(s.shadow.contrib[c], o.shadow.contrib[c], s.shadow.count, "shadow contrib");
    expect_near_vec(runs[0].paths.throughput[c].data(), runs[1].paths.throughput[c].data(), n, "throughput");
    expect_near_vec(runs[0].paths.radiance[c].data(), runs[1].paths.radiance[c].data(), n, "radiance");
  }
  expect_near_vec(s.shadow.tfar, o.shadow.tfar, s.shadow.count, "shadow tfar");
  EXPECT_EQ(runs[0].paths.bounce, runs[1].paths.bounce);
}

TEST_P(ShadePerIsa, UnreferencedPathsAndTailLanesUntouched) {
  Scene scene = make_material_scene(test_materials());
  ShadingData sd(scene);
  const size_t n = 37, slots = 100;  // 37: a partial last batch at every width
  RayHitBuffers rays;
  PathBuffers init;
  make_hits(scene, n, 2, rays, init, slots);
  for (size_t i = n; i < slots; ++i) {
    for (int c = 0; c < 3; ++c) init.throughput[c][i] = init.radiance[c][i] = -7.0f;
    init.bounce[i] = 99;
    init.prev_pdf[i] = -1.0f;
  }
  const Isa isa = GetParam();
  ShadeRun r(init, n);
  shade_each_material(isa, sd, ShadeConfig{}, rays, n, r);
  for (size_t i = n; i < slots; ++i) {
    ASSERT_EQ(r.paths.throughput[0][i], -7.0f) << isa_name(isa);
    ASSERT_EQ(r.paths.radiance[2][i], -7.0f) << isa_name(isa);
    ASSERT_EQ(r.paths.bounce[i], 99u) << isa_name(isa);
    ASSERT_EQ(r.paths.prev_pdf[i], -1.0f) << isa_name(isa);
  }
  // each path exactly once in extension + finished
  std::vector<int> seen(slots, 0);
  const ShadeOutputs& o = r.out.out;
  for (size_t i = 0; i < o.ext.count; ++i) ++seen[o.ext.path[i]];
  for (size_t i = 0; i < o.finished.count; ++i) ++seen[o.finished.path[i]];
  for (size_t i = 0; i < slots; ++i) ASSERT_EQ(seen[i], i < n ? 1 : 0) << isa_name(isa) << " path " << i;
  const int w = isa_width(isa);
  EXPECT_EQ(r.stats.lanes_active, n);
  EXPECT_EQ(r.stats.lanes_executed % uint64_t(w), 0u);
}

TEST_P(ShadePerIsa, MixedModeEqualsSortedModePerPath) {
  Scene scene = make_material_scene(test_materials());
  ShadingData sd(scene);
  const size_t n = 512;
  RayHitBuffers rays;
  PathBuffers init;
  make_hits(scene, n, 3, rays, init);
  std::vector<uint32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0u);
  const Isa isa = GetParam();
  ShadeRun a(init, n), b(init, n);
  shade_each_material(isa, sd, ShadeConfig{}, rays, n, a);
  shade_mixed(isa, sd.context(), ShadeConfig{}, ids.data(), n, rays.view(), b.paths.view(), b.out.out, b.stats);
  std::map<uint32_t, size_t> ea, eb;
  for (size_t i = 0; i < a.out.out.ext.count; ++i) ea[a.out.out.ext.path[i]] = i;
  for (size_t i = 0; i < b.out.out.ext.count; ++i) eb[b.out.out.ext.path[i]] = i;
  ASSERT_EQ(ea.size(), eb.size()) << isa_name(isa);
  for (auto [p, i] : ea) {
    ASSERT_TRUE(eb.count(p));
    EXPECT_NEAR(a.out.out.ext.dir[1][i], b.out.out.ext.dir[1][eb[p]], 1e-5f);
  }
  for (int c = 0; c < 3; ++c) expect_near_vec(a.paths.throughput[c].data(), b.paths.throughput[c].data(), n, "tp");
  EXPECT_EQ(a.out.out.shadow.count, b.out.out.shadow.count);
  if (isa != Isa::scalar) {
    EXPECT_GT(a.stats.utilization(), b.stats.utilization()) << isa_name(isa);
  }
}

TEST_P(ShadePerIsa, EmissionAndDepthLimit) {
  Scene scene = make_material_scene(test_materials());
  ShadingData sd(scene);
  const ShadingContext& ctx = sd.context();
  const uint32_t light_mat = ctx.material_count - 1;
  const uint32_t light_tri = uint32_t(scene.mesh.triangle_count()) - 2;
  RayHitBuffers rays;
  PathBuffers paths;
  make_hits(scene, 4, 4, rays, paths);
  for (size_t i = 0; i < 4; ++i) {  // look up at the light's centre from below
    rays.org[0][i] = 0.0f, rays.org[1][i] = 1.0f, rays.org[2][i] = 0.0f;
    rays.dir[0][i] = -0.5f, rays.dir[1][i] = 2.0f, rays.dir[2][i] = 0.5f;  // hits (-0.5, 3, 0.5) at t = 1
    rays.t[i] = 1.0f;
    rays.prim[i] = light_tri;
    rays.u[i] = 0.25f;
    rays.v[i] = 0.5f;
    paths.bounce[i] = i < 2 ? 0 : 8;  // 8 = max_depth: finish after emission
    paths.prev_pdf[i] = (i % 2) ? 0.3f : 0.0f;
  }
  const Isa isa = GetParam();
  PathBuffers p = paths;
  ShadeOutBuffers out;
  out.resize(4);
  ShadeStats st;
  uint32_t ids[4] = {0, 1, 2, 3};
  PathStateSoA pv = p.view();
  shade(isa, ctx, ShadeConfig{}, light_mat, ids, 4, rays.view(), pv, out.out, st);
  // After a BSDF bounce of pdf 0.3 the emission is weighted by the power heuristic against
  // light sampling, which picks a point on the one light quad (area 2 x 2) uniformly: area pdf
  // 1/4, times distance^2 / cos at the light for the solid-angle pdf (1.193; w = 0.0595).
  const double dist2 = 0.25 + 4.0 + 0.25, cos_l = 2.0 / std::sqrt(dist2);
  const double pdf_light = 0.25 * dist2 / cos_l, pdf_bsdf = 0.3;
  const double w = pdf_bsdf * pdf_bsdf / (pdf_bsdf * pdf_bsdf + pdf_light * pdf_light);
  for (int c = 0; c < 3; ++c) {
    EXPECT_FLOAT_EQ(p.radiance[c][0], 5.0f) << "camera ray sees Le with weight 1";
    EXPECT_FLOAT_EQ(p.radiance[c][2], 5.0f);
    EXPECT_NEAR(p.radiance[c][1], 5.0 * w, 5.0 * w * 1e-5) << "MIS weight after a BSDF bounce";
    EXPECT_NEAR(p.radiance[c][3], 5.0 * w, 5.0 * w * 1e-5) << "MIS weight also on the last bounce";
  }
  for (size_t i = 0; i < out.out.ext.count; ++i) EXPECT_LT(out.out.ext.path[i], 2u) << "depth limit";
  std::vector<uint32_t> fin(out.out.finished.path, out.out.finished.path + out.out.finished.count);
  EXPECT_NE(std::find(fin.begin(), fin.end(), 2u), fin.end());
  EXPECT_NE(std::find(fin.begin(), fin.end(), 3u), fin.end());
}

TEST(Shade, ShadowRaysPointAtTheLight) {
  std::vector<Material> mats(1);
  Scene scene = make_material_scene(mats, 2);
  ShadingData sd(scene);
  const size_t n = 256;
  RayHitBuffers rays;
  PathBuffers paths;
  make_hits(scene, n, 5, rays, paths);
  ShadeRun r(paths, n);
  shade_each_material(Isa::scalar, sd, ShadeConfig{}, rays, n, r);
  const ShadowStreamOut& sh = r.out.out.shadow;
  ASSERT_GT(sh.count, n / 2);
  for (size_t i = 0; i < sh.count; ++i) {
    Vec3 o{sh.org[0][i], sh.org[1][i], sh.org[2][i]}, d{sh.dir[0][i], sh.dir[1][i], sh.dir[2][i]};
    EXPECT_NEAR(length(d), 1.0f, 1e-5f);
    Vec3 q = o + d * (sh.tfar[i] / (1.0f - 1e-3f));  // the light point
    EXPECT_NEAR(q.y, 3.0f, 1e-3f);
    EXPECT_LE(std::fabs(q.x), 1.0f + 1e-3f);
    EXPECT_GT(o.y, 0.0f) << "origin offset above the floor";
    for (int c = 0; c < 3; ++c) EXPECT_GT(sh.contrib[c][i], 0.0f);
  }
}
