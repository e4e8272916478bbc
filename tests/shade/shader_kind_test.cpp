// Shader kinds: which materials ShadingData groups, and that shading a batch that mixes the
// materials of one kind (per-lane parameters, shade_kind) or merging the remainders of sorted
// material ranges (shade_sorted) changes nothing per path, only the SIMD calls it takes.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include "shade/counting_sort.h"
#include "shade/shade.h"
#include "shade_scene_util.h"

using namespace rs;
using namespace rs::test;

namespace {

/// Materials in pairs (and one single) that share a shader kind, differing in every per-lane
/// parameter: colours, texture, roughness, ior, eta / k, emission, pattern scale, and octaves
/// where the pattern ignores them. The kinds are interleaved in id order, so the rank order is
/// not the identity. Index 17 is the light make_material_scene appends (same kind as 15, 16).
std::vector<Material> kind_materials() {
  std::vector<Material> m(17);
  m[0].base_color = Vec3(0.8f, 0.2f, 0.1f);
  m[4].base_color = Vec3(0.1f, 0.7f, 0.3f);
  m[2].base_color_texture = 0;
  m[7].base_color_texture = 1, m[7].base_color = Vec3(0.5f);
  m[1].type = MaterialType::dielectric, m[1].roughness = 0.3f, m[1].ior = 1.3f;
  m[6].type = MaterialType::dielectric, m[6].roughness = 0.6f, m[6].ior = 1.7f;
  m[6].base_color = Vec3(0.9f, 0.8f, 1.0f);
  m[3].pattern = Pattern::fbm, m[3].octaves = 5;
  m[8].pattern = Pattern::fbm, m[8].octaves = 5, m[8].pattern_scale = 3.0f, m[8].color2 = Vec3(0.9f, 0.1f, 0.1f);
  m[9].pattern = Pattern::fbm, m[9].octaves = 7;  // other octaves: another kind
  m[5].type = MaterialType::conductor, m[5].roughness = 0.3f, m[5].base_color = Vec3(1.0f, 0.78f, 0.34f);
  m[11].type = MaterialType::conductor, m[11].roughness = 0.5f, m[11].base_color = Vec3(0.96f, 0.64f, 0.54f);
  m[10].type = MaterialType::plastic, m[10].pattern = Pattern::checker, m[10].octaves = 3, m[10].roughness = 0.4f;
  m[12].type = MaterialType::plastic, m[12].pattern = Pattern::checker, m[12].octaves = 9, m[12].roughness = 0.2f,
  m[12].specular = Vec3(0.08f);
  for (int i : {13, 14}) m[i].type = MaterialType::conductor, m[i].has_complex_ior = true;
  m[13].roughness = 0.3f, m[13].eta = Vec3(0.2f, 0.4f, 1.4f), m[13].k = Vec3(3.9f, 2.4f, 1.8f);
  m[14].roughness = 0.5f, m[14].eta = Vec3(1.7f, 0.9f, 0.6f), m[14].k = Vec3(3.0f, 2.9f, 2.6f);
  m[15].emission = Vec3(2.0f, 1.0f, 0.5f), m[15].base_color = Vec3(0.3f);
  m[16].emission = Vec3(0.5f, 1.5f, 3.0f), m[16].base_color = Vec3(0.6f);
  return m;
}

Scene kind_scene() {
  Scene s = make_material_scene(kind_materials(), 12);
  for (int t = 0; t < 2; ++t) {
    Texture tex;
    tex.name = "t" + std::to_string(t);
    tex.width = 3 + t;
    tex.height = 2;
    for (int i = 0; i < tex.width * tex.height * 3; ++i) tex.rgb.push_back(float((i * (t + 2)) % 7) / 7.0f + 0.1f);
    s.textures.push_back(tex);
  }
  return s;
}

void expect_close(float a, float b, const char* what, uint32_t path) {
  ASSERT_NEAR(a, b, 1e-5f * std::max(1.0f, std::fabs(a))) << what << " of path " << path;
}

/// a and b hold the same result for every path, whatever order their streams are in.
void expect_same_per_path(const ShadeRun& a, const ShadeRun& b, size_t slots) {
  for (uint32_t p = 0; p < slots; ++p) {
    for (int c = 0; c < 3; ++c) {
      expect_close(a.paths.throughput[c][p], b.paths.throughput[c][p], "throughput", p);
      expect_close(a.paths.radiance[c][p], b.paths.radiance[c][p], "radiance", p);
    }
    ASSERT_EQ(a.paths.bounce[p], b.paths.bounce[p]) << p;
    expect_close(a.paths.prev_pdf[p], b.paths.prev_pdf[p], "prev_pdf", p);
  }
  const ShadeOutputs &x = a.out.out, &y = b.out.out;
  auto index = [](const uint32_t* path, size_t n) {
    std::map<uint32_t, size_t> m;
    for (size_t i = 0; i < n; ++i) EXPECT_TRUE(m.emplace(path[i], i).second) << "path " << path[i] << " twice";
    return m;
  };
  const auto ex = index(x.ext.path, x.ext.count), ey = index(y.ext.path, y.ext.count);
  const auto sx = index(x.shadow.path, x.shadow.count), sy = index(y.shadow.path, y.shadow.count);
  const auto fx = index(x.finished.path, x.finished.count), fy = index(y.finished.path, y.finished.count);
  ASSERT_EQ(ex.size(), ey.size());
  ASSERT_EQ(sx.size(), sy.size());
  ASSERT_EQ(fx.size(), fy.size());
  for (auto [p, i] : ex) {
    ASSERT_TRUE(ey.count(p)) << "extension ray of path " << p;
    const size_t j = ey.at(p);
    for (int c = 0; c < 3; ++c) {
      expect_close(x.ext.org[c][i], y.ext.org[c][j], "extension origin", p);
      expect_close(x.ext.dir[c][i], y.ext.dir[c][j], "extension direction", p);
    }
  }
  for (auto [p, i] : sx) {
    ASSERT_TRUE(sy.count(p)) << "shadow ray of path " << p;
    const size_t j = sy.at(p);
    for (int c = 0; c < 3; ++c) {
      expect_close(x.shadow.dir[c][i], y.shadow.dir[c][j], "shadow direction", p);
      expect_close(x.shadow.contrib[c][i], y.shadow.contrib[c][j], "shadow contribution", p);
    }
    expect_close(x.shadow.tfar[i], y.shadow.tfar[j], "shadow tfar", p);
  }
  for (auto [p, i] : fx) ASSERT_TRUE(fy.count(p)) << "finished path " << p;
}

uint64_t round_up(uint64_t n, uint64_t w) { return (n + w - 1) / w * w; }

/// Per shader kind, the rays its materials leave over after their full SIMD calls of w lanes.
std::map<uint32_t, uint64_t> kind_remainders(const ShadingContext& ctx, const MaterialSorter& sorter, uint64_t w) {
  std::map<uint32_t, uint64_t> tail;
  for (uint32_t r = 0; r < ctx.material_count; ++r)
    tail[ctx.material_kind[ctx.by_rank[r]]] += (sorter.end(r) - sorter.begin(r)) % w;
  return tail;
}

}  // namespace

class ShaderKindPerIsa : public PerIsa {};
class ShaderKindPerSimdIsa : public PerIsa {};
INSTANTIATE_TEST_SUITE_P(Isa, ShaderKindPerIsa, RS_ALL_ISAS, isa_param_name);
INSTANTIATE_TEST_SUITE_P(Isa, ShaderKindPerSimdIsa, RS_SIMD_ISAS, isa_param_name);

TEST(ShaderKind, MaterialsThatRunTheSameCodeShareAKind) {
  const Scene scene = kind_scene();
  const ShadingData sd(scene);
  const ShadingContext& ctx = sd.context();
  ASSERT_EQ(ctx.material_count, 18u);
  const uint32_t* k = ctx.material_kind;
  for (auto [a, b] : {std::pair{0, 4}, {2, 7}, {1, 6}, {3, 8}, {5, 11}, {10, 12}, {13, 14}, {15, 16}, {15, 17}})
    EXPECT_EQ(k[a], k[b]) << "materials " << a << " and " << b;
  EXPECT_NE(k[3], k[9]) << "fbm octaves set the loop count";
  EXPECT_NE(k[0], k[2]) << "textured and untextured";
  EXPECT_NE(k[0], k[15]) << "emitters";
  EXPECT_NE(k[5], k[13]) << "Schlick and complex-IOR conductors";
  EXPECT_EQ(ctx.kind_count, 9u);
  bool identity = true;
  for (uint32_t r = 0; r < ctx.material_count; ++r) identity &= ctx.by_rank[r] == r;
  EXPECT_FALSE(identity) << "the test needs interleaved kinds";
  // by_rank and sort_rank are inverse permutations, and every kind is one run of ranks
  std::set<uint32_t> done;
  for (uint32_t r = 0; r < ctx.material_count; ++r) {
    const uint32_t m = ctx.by_rank[r];
    ASSERT_LT(m, ctx.material_count);
    EXPECT_EQ(ctx.sort_rank[m], r);
    if (r > 0 && k[ctx.by_rank[r - 1]] != k[m]) {
      EXPECT_TRUE(done.insert(k[ctx.by_rank[r - 1]]).second);
    }
    EXPECT_FALSE(done.count(k[m])) << "kind " << k[m] << " split in the rank order";
  }
}

TEST_P(ShaderKindPerIsa, KindBatchEqualsShadingEachMaterialOnItsOwn) {
  const Scene scene = kind_scene();
  const ShadingData sd(scene);
  const ShadingContext& ctx = sd.context();
  const size_t n = 3000;
  RayHitBuffers rays;
  PathBuffers init;
  make_hits(scene, n, 11, rays, init);
  ShadeConfig cfg;
  cfg.rr_start_bounce = 2;
  const Isa isa = GetParam();
  SCOPED_TRACE(isa_name(isa));
  uint32_t kinds_compared = 0;
  for (uint32_t kind = 0; kind < ctx.kind_count; ++kind) {
    // the kind's rays in stream order (materials interleaved), and per material
    std::vector<uint32_t> ids;
    std::map<uint32_t, std::vector<uint32_t>> per_material;
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t m = ctx.geom.material[rays.prim[i]];
      if (ctx.material_kind[m] != kind) continue;
      ids.push_back(i);
      per_material[m].push_back(i);
    }
    if (per_material.size() < 2) continue;
    ShadeRun merged(init, n), each(init, n);
    PathStateSoA pm = merged.paths.view(), pe = each.paths.view();
    shade_kind(isa, ctx, cfg, ids.data(), ids.size(), rays.view(), pm, merged.out.out, merged.stats);
    for (const auto& [m, v] : per_material)
      shade(isa, ctx, cfg, m, v.data(), v.size(), rays.view(), pe, each.out.out, each.stats);
    SCOPED_TRACE("kind " + std::to_string(kind));
    expect_same_per_path(merged, each, n);
    const uint64_t w = uint64_t(isa_width(isa));
    EXPECT_EQ(merged.stats.lanes_active, ids.size());
    EXPECT_EQ(merged.stats.lanes_executed, round_up(ids.size(), w));
    EXPECT_EQ(merged.stats.merged_batches, merged.stats.batches);
    EXPECT_EQ(each.stats.merged_batches, 0u);
    ++kinds_compared;
  }
  EXPECT_GE(kinds_compared, 2u) << "kind_scene() has kinds of several materials";
}

TEST(ShaderKind, KindBatchRejectsMaterialsOfDifferentKinds) {
  const Scene scene = kind_scene();
  const ShadingData sd(scene);
  const ShadingContext& ctx = sd.context();
  RayHitBuffers rays;
  PathBuffers paths;
  make_hits(scene, 200, 12, rays, paths);
  std::vector<uint32_t> ids;
  for (uint32_t i = 0; i < 200 && ids.size() < 2; ++i) {
    const uint32_t m = ctx.geom.material[rays.prim[i]];
    if (ids.empty() || ctx.material_kind[m] != ctx.material_kind[ctx.geom.material[rays.prim[ids[0]]]])
      ids.push_back(i);
  }
  ASSERT_EQ(ids.size(), 2u);
  ShadeOutBuffers out;
  out.resize(200);
  ShadeStats st;
  PathStateSoA pv = paths.view();
  EXPECT_THROW(shade_kind(Isa::scalar, ctx, ShadeConfig{}, ids.data(), 2, rays.view(), pv, out.out, st),
               std::logic_error);
}

TEST_P(ShaderKindPerIsa, SortedShadingMergesRemaindersPerKind) {
  const Scene scene = kind_scene();
  const ShadingData sd(scene);
  const ShadingContext& ctx = sd.context();
  for (size_t n : {size_t(37), size_t(700), size_t(2048)}) {
    RayHitBuffers rays;
    PathBuffers init;
    make_hits(scene, n, uint32_t(20 + n), rays, init);
    MaterialSorter sorter;
    sorter.sort(rays.prim.data(), n, ctx.geom.material, ctx.material_count, ctx.sort_rank);
    std::vector<uint32_t> scratch(n);
    const Isa isa = GetParam();
    SCOPED_TRACE(std::string(isa_name(isa)) + ", " + std::to_string(n) + " rays");
    ShadeRun merged(init, n), plain(init, n);
    PathStateSoA pm = merged.paths.view(), pp = plain.paths.view();
    shade_sorted(isa, ctx, ShadeConfig{}, sorter, true, scratch.data(), n, rays.view(), pm, merged.out.out,
                 merged.stats);
    shade_sorted(isa, ctx, ShadeConfig{}, sorter, false, scratch.data(), n, rays.view(), pp, plain.out.out,
                 plain.stats);
    expect_same_per_path(merged, plain, n);
    // Lanes executed, from the sorted ranges: without merging every material rounds up to
    // whole SIMD calls; with it, only each kind's collected remainders do.
    const uint64_t w = uint64_t(isa_width(isa));
    uint64_t expect_plain = 0, expect_merged = 0;
    for (uint32_t r = 0; r < ctx.material_count; ++r) {
      const uint64_t c = sorter.end(r) - sorter.begin(r);
      expect_plain += round_up(c, w);
      expect_merged += c / w * w;
    }
    for (auto [kind, t] : kind_remainders(ctx, sorter, w)) expect_merged += round_up(t, w);
    EXPECT_EQ(plain.stats.lanes_active, n);
    EXPECT_EQ(merged.stats.lanes_active, n);
    EXPECT_EQ(plain.stats.lanes_executed, expect_plain);
    EXPECT_EQ(merged.stats.lanes_executed, expect_merged);
    EXPECT_EQ(plain.stats.merged_batches, 0u);
    if (w > 1) {
      EXPECT_LT(merged.stats.lanes_executed, plain.stats.lanes_executed);
      EXPECT_GT(merged.stats.merged_batches, 0u);
    }
  }
}

TEST_P(ShaderKindPerIsa, SortedShadingDefersOnlyThePartialLastBatch) {
  // With a deferred list, shade_sorted runs full SIMD batches only and hands back the rest; those
  // rays are untouched, and shading them afterwards gives every path what one pass gives it.
  const Scene scene = kind_scene();
  const ShadingData sd(scene);
  const ShadingContext& ctx = sd.context();
  for (size_t n : {size_t(37), size_t(700), size_t(2048)}) {
    RayHitBuffers rays;
    PathBuffers init;
    make_hits(scene, n, uint32_t(40 + n), rays, init);
    MaterialSorter sorter;
    sorter.sort(rays.prim.data(), n, ctx.geom.material, ctx.material_count, ctx.sort_rank);
    std::vector<uint32_t> scratch(n), deferred(n);
    const Isa isa = GetParam();
    for (bool merge : {true, false}) {
      SCOPED_TRACE(std::string(isa_name(isa)) + ", " + std::to_string(n) + " rays, merge " + std::to_string(merge));
      ShadeRun later(init, n), once(init, n);
      PathStateSoA pl = later.paths.view(), po = once.paths.view();
      const size_t d = shade_sorted(isa, ctx, ShadeConfig{}, sorter, merge, scratch.data(), n, rays.view(), pl,
                                    later.out.out, later.stats, deferred.data());
      shade_sorted(isa, ctx, ShadeConfig{}, sorter, merge, scratch.data(), n, rays.view(), po, once.out.out,
                   once.stats);
      // Expected count from the sorted ranges: each unit's (kind's, or material's) remainder.
      const uint64_t w = uint64_t(isa_width(isa));
      uint64_t expect = 0;
      if (merge)
        for (auto [kind, t] : kind_remainders(ctx, sorter, w)) expect += t % w;
      else
        for (uint32_t r = 0; r < ctx.material_count; ++r) expect += (sorter.end(r) - sorter.begin(r)) % w;
      EXPECT_EQ(d, expect);
      EXPECT_EQ(later.stats.deferred, d);
      EXPECT_EQ(once.stats.deferred, 0u);
      EXPECT_EQ(later.stats.lanes_active + d, n);
      EXPECT_EQ(later.stats.lanes_executed, later.stats.lanes_active);  // only full batches ran
      if (w > 1 && n == 37) {
        EXPECT_GT(d, 0u);
      }
      // The deferred rays are distinct and their paths untouched.
      std::set<uint32_t> seen(deferred.begin(), deferred.begin() + d);
      ASSERT_EQ(seen.size(), d);
      for (size_t k = 0; k < d; ++k) {
        const uint32_t p = rays.path[deferred[k]];
        ASSERT_LT(deferred[k], n);
        EXPECT_EQ(later.paths.bounce[p], init.view().bounce[p]);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(later.paths.throughput[c][p], init.view().throughput[c][p]);
      }
      // Shading them now (as the next stage would, with other hits) completes the same work.
      shade_mixed(isa, ctx, ShadeConfig{}, deferred.data(), d, rays.view(), pl, later.out.out, later.stats);
      expect_same_per_path(later, once, n);
    }
  }
}

TEST_P(ShaderKindPerSimdIsa, RaysThatWaitedAreShadedFirst) {
  // Stage 1 defers some hits. Stage 2 lists W fresh hits of every material first and the
  // deferred rays after them (ids >= waited_from), as the integrator does: every material then
  // runs a full batch, so no ray that waited may be deferred again, merged or not.
  const Scene scene = kind_scene();
  const ShadingData sd(scene);
  const ShadingContext& ctx = sd.context();
  // One pool of hits with their own path slots: stage 1 shades [0, n1), stage 2 draws fresh
  // hits from [n1, n1 + fresh).
  const size_t n1 = 700, fresh = 4096;
  RayHitBuffers pool;
  PathBuffers init;
  make_hits(scene, n1 + fresh, 91, pool, init);
  std::set<uint32_t> hit_materials;
  for (size_t i = 0; i < n1; ++i) hit_materials.insert(ctx.geom.material[pool.prim[i]]);
  const Isa isa = GetParam();  // (scalar shading has no partial batches to defer)
  const size_t w = size_t(isa_width(isa));
  for (bool merge : {true, false}) {
    SCOPED_TRACE(std::string(isa_name(isa)) + ", merge " + std::to_string(merge));
    MaterialSorter sorter;
    sorter.sort(pool.prim.data(), n1, ctx.geom.material, ctx.material_count, ctx.sort_rank);
    std::vector<uint32_t> scratch(n1 + fresh), d1(n1);
    ShadeRun stage(init, n1);
    PathStateSoA pv = stage.paths.view();
    const size_t nd = shade_sorted(isa, ctx, ShadeConfig{}, sorter, merge, scratch.data(), n1, pool.view(), pv,
                                   stage.out.out, stage.stats, d1.data());
    ASSERT_GT(nd, 0u);
    // Stage 2: w fresh hits per hit material, then the deferred rays.
    RayHitBuffers second;
    second.resize(n1 + fresh);
    size_t n2 = 0;
    const auto copy_ray = [&](size_t i) {
      for (int c = 0; c < 3; ++c) {
        second.org[c][n2] = pool.org[c][i];
        second.dir[c][n2] = pool.dir[c][i];
      }
      second.t[n2] = pool.t[i], second.u[n2] = pool.u[i], second.v[n2] = pool.v[i];
      second.prim[n2] = pool.prim[i], second.path[n2] = pool.path[i];
      ++n2;
    };
    std::map<uint32_t, size_t> per_material;
    for (size_t i = n1; i < n1 + fresh; ++i) {
      size_t& c = per_material[ctx.geom.material[pool.prim[i]]];
      if (c < w) {
        ++c;
        copy_ray(i);
      }
    }
    for (uint32_t m : hit_materials) ASSERT_EQ(per_material[m], w) << "material " << m;
    const uint32_t waited_from = uint32_t(n2);
    for (size_t k = 0; k < nd; ++k) copy_ray(d1[k]);
    sorter.sort(second.prim.data(), n2, ctx.geom.material, ctx.material_count, ctx.sort_rank);
    ShadeRun stage2(init, n2);
    PathStateSoA p2 = stage2.paths.view();
    std::vector<uint32_t> d2(n2);
    const size_t nd2 = shade_sorted(isa, ctx, ShadeConfig{}, sorter, merge, scratch.data(), scratch.size(),
                                    second.view(), p2, stage2.out.out, stage2.stats, d2.data(), waited_from);
    for (size_t k = 0; k < nd2; ++k) EXPECT_LT(d2[k], waited_from) << "a ray that waited was deferred again";
    EXPECT_EQ(stage2.stats.deferred_again, 0u);
    EXPECT_EQ(stage2.stats.lanes_active + nd2, n2);
  }
}
