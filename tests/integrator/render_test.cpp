// Path tracer tests: the three modes render the same image, renders do not depend on the
// thread count, the estimator converges and matches analytic scenes, streams stay compact.
#include <gtest/gtest.h>
#include "integrator/film_compare.h"
#include "integrator/mode_variants.h"
#include <tbb/task_arena.h>
#include <cmath>
#include <map>
#include <memory>
#include "bvh/builder.h"
#include "core/error.h"
#include "integrator/render.h"
#include "scenes/load_scene.h"
#include "scenes/mesh_builder.h"
#include "simd/isa.h"
#include "traverse/traverse.h"

namespace rs {
namespace {

RenderSettings small(RenderMode mode, int w, int h, int spp) {
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.spp = spp;
  s.mode = mode;
  s.seed = 7;
  return s;
}

RenderOutput render_with_threads(const Scene& scene, const Bvh8& bvh, const RenderSettings& s, int threads) {
  tbb::task_arena arena(threads);
  RenderOutput out;
  arena.execute([&] { out = render(scene, bvh, s); });
  return out;
}

using test::mismatch_fraction;

struct Loaded {
  Scene scene;
  Bvh8 bvh;
  explicit Loaded(const std::string& name) : scene(load_scene(name)), bvh(build_bvh8(scene.mesh)) {}
  Loaded(Scene s) : scene(std::move(s)), bvh(build_bvh8(scene.mesh)) {}
};

/// One loaded scene per name, shared by the tests of this file.
const Loaded& cached(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Loaded>> scenes;
  std::unique_ptr<Loaded>& l = scenes[name];
  if (!l) l = std::make_unique<Loaded>(name);
  return *l;
}

class SameImageAcrossModes : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

TEST_P(SameImageAcrossModes, AgreesPerPixel) {
  const auto [scene, variant] = GetParam();
  const RenderSettings s = test::mode_variant(small(RenderMode::stream, 48, 32, 4), variant);
  if (const std::string why = test::why_unavailable(variant, s); !why.empty()) GTEST_SKIP() << why;
  const Loaded& l = cached(scene);
  static std::map<std::string, RenderOutput> refs;
  if (!refs.count(scene)) refs[scene] = render(l.scene, l.bvh, small(RenderMode::single, 48, 32, 4));
  const RenderOutput& ref = refs[scene];
  const RenderOutput out = render(l.scene, l.bvh, s);
  // Same random decisions for the same path: only float rounding differs, which can very
  // rarely flip a Russian-roulette or lobe choice and change one sample of a pixel.
  EXPECT_LT(mismatch_fraction(ref.film, out.film, 2e-3), 0.01);
  // (No check of the image means: one diverged path through glass can be a firefly that
  // moves the mean of a 4-spp image by a percent; the per-pixel count above is the test.)
  EXPECT_EQ(out.stats.camera_rays, ref.stats.camera_rays);
}

std::string variant_test_name(const ::testing::TestParamInfo<std::tuple<const char*, const char*>>& info) {
  std::string name = std::string(std::get<0>(info.param)).substr(8) + "_" + std::get<1>(info.param);  // no "builtin:"
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Builtins, SameImageAcrossModes,
                         ::testing::Combine(::testing::Values("builtin:cornell", "builtin:materials-16"),
                                            ::testing::Values("packet", "packet8", "stream_single", "stream_drst",
                                                              "stream_orst", "stream_no_regenerate", "stream_no_merge",
                                                              "stream_no_merge_no_defer")),
                         variant_test_name);

TEST(Render, EveryModeIsBitIdenticalForOneAndTwoThreads) {
  Loaded l("builtin:materials-16");
  std::string skipped;
  for (RenderMode mode : {RenderMode::single, RenderMode::packet, RenderMode::stream})
    for (bool regen : {false, true}) {
      if (mode != RenderMode::stream && regen) continue;
      RenderSettings s = small(mode, 40, 40, 8);
      s.regenerate = regen;
      if (const std::string why = test::why_unavailable(mode_name(mode), s); !why.empty()) {
        skipped += why + "; ";
        continue;
      }
      const RenderOutput a = render_with_threads(l.scene, l.bvh, s, 1);
      const RenderOutput b = render_with_threads(l.scene, l.bvh, s, 2);
      ASSERT_EQ(a.film.rgb.size(), b.film.rgb.size());
      EXPECT_EQ(a.film.rgb, b.film.rgb) << mode_name(mode) << " regenerate " << regen;
      EXPECT_EQ(a.stats.total_rays(), b.stats.total_rays());
    }
  if (!skipped.empty()) GTEST_SKIP() << "not compared: " << skipped;
}

TEST(Render, CornellHasNoNaNsAndMatchesAHigherSppMean) {
  Loaded l("builtin:cornell");
  const RenderOutput lo = render(l.scene, l.bvh, small(RenderMode::stream, 32, 32, 16));
  RenderSettings hs = small(RenderMode::stream, 32, 32, 256);
  hs.seed = 99;  // independent samples
  const RenderOutput hi = render(l.scene, l.bvh, hs);
  for (float v : lo.film.rgb) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
  EXPECT_GT(hi.film.mean(), 0.01);
  EXPECT_NEAR(lo.film.mean(), hi.film.mean(), 0.05 * hi.film.mean());
  EXPECT_EQ(lo.stats.dropped_samples, 0u);
}

TEST(Render, ErrorFallsLikeInverseSqrtSpp) {
  Loaded l("builtin:cornell");
  RenderSettings rs = small(RenderMode::stream, 16, 16, 1024);
  rs.seed = 1234;
  const Film ref = render(l.scene, l.bvh, rs).film;
  auto rmse = [&](int spp) {
    // Average over seeds so the estimate of the error itself is stable.
    double e = 0;
    for (uint32_t seed = 0; seed < 8; ++seed) {
      RenderSettings s = small(RenderMode::stream, 16, 16, spp);
      s.seed = seed;
      const Film f = render(l.scene, l.bvh, s).film;
      double sq = 0;
      for (size_t i = 0; i < f.rgb.size(); ++i) sq += (f.rgb[i] - ref.rgb[i]) * (f.rgb[i] - ref.rgb[i]);
      e += std::sqrt(sq / double(f.rgb.size()));
    }
    return e / 8;
  };
  const double e8 = rmse(8), e32 = rmse(32);
  // 4x the samples halves the error; the reference's own noise (1024 spp) is far below both.
  EXPECT_GT(e8 / e32, 1.6);
  EXPECT_LT(e8 / e32, 2.8);
}

TEST(Render, WhiteFurnaceReturnsTheEnvironment) {
  // A convex diffuse sphere of albedo 1 under a uniform white environment (the default light
  // of a scene without lights) is invisible: every pixel is 1.
  Scene sc;
  sc.name = "furnace";
  Material m;
  m.base_color = Vec3(1.0f);
  sc.materials.push_back(m);
  MeshBuilder(sc.mesh).sphere(Frame{}, 1.0f, 96, 48);
  sc.camera.eye = {0, 0, 4};
  sc.camera.target = {0, 0, 0};
  sc.camera.vfov_deg = 30;
  sc.has_camera = true;
  sc.finalize();
  Loaded l(std::move(sc));
  RenderSettings s = small(RenderMode::stream, 24, 24, 32);
  s.max_depth = 16;
  const RenderOutput out = render(l.scene, l.bvh, s);
  EXPECT_TRUE(out.stats.env_default_white);
  // The exact value is 1 (the rendering equation with L_env = 1 and albedo 1). The tolerance
  // is 5 standard errors of the image mean, from the spread of its pixels (independent pixel
  // estimates; the background's are exactly 1), plus float rounding.
  double sum = 0, sum2 = 0;
  const size_t n = out.film.rgb.size();
  for (float v : out.film.rgb) sum += v, sum2 += double(v) * v;
  const double mean = sum / double(n), sigma = std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean) / double(n));
  EXPECT_NEAR(out.film.mean(), 1.0, 5.0 * sigma + 1e-5);
}

TEST(Render, DiffusePlaneMatchesAnalyticIrradiance) {
  // A square light of half-size a at height h over a diffuse plane of albedo rho; direct light
  // only. Radiance at the point under the light's centre: rho * L * F, with F the form factor
  // to the square (4 corner rectangles, Howell's catalogue C-11).
  const float a = 0.25f, h = 2.0f, rho = 0.5f, le = 10.0f;
  Scene sc;
  sc.name = "plane";
  Material plane;
  plane.base_color = Vec3(rho);
  Material light;
  light.base_color = Vec3(0.0f);
  light.emission = Vec3(le);
  sc.materials = {plane, light};
  MeshBuilder mb(sc.mesh);
  mb.quad({-20, 0, 20}, {40, 0, 0}, {0, 0, -40});  // normal +y
  mb.set_material(1);
  mb.quad({-a, h, -a}, {2 * a, 0, 0}, {0, 0, 2 * a});  // normal -y, facing the plane
  sc.camera.eye = {0, 1.0f, 0.001f};
  sc.camera.target = {0, 0, 0};
  sc.camera.vfov_deg = 2.0f;
  sc.has_camera = true;
  sc.finalize();
  Loaded l(std::move(sc));
  RenderSettings s = small(RenderMode::stream, 8, 8, 256);
  s.max_depth = 1;
  const RenderOutput out = render(l.scene, l.bvh, s);
  const double x = a / h, y = a / h;
  const double f_corner = 1.0 / (2.0 * M_PI) *
                          (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
                           y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y)));
  const double expected = rho * le * 4.0 * f_corner;
  EXPECT_NEAR(out.film.mean(), expected, 0.02 * expected);
}

TEST(Render, StreamLosesAndDuplicatesNoPath) {
  Loaded l("builtin:materials-16");
  for (int size : {256, 1024, 4096}) {
    for (bool regen : {false, true}) {
      RenderSettings s = small(RenderMode::stream, 37, 21, 5);  // partial tiles, odd spp
      s.stream_size = size;
      s.regenerate = regen;
      s.check_invariants = true;
      const RenderOutput out = render(l.scene, l.bvh, s);
      EXPECT_EQ(out.stats.samples_accumulated, uint64_t(37 * 21 * 5)) << size << " " << regen;
      EXPECT_EQ(out.stats.camera_rays, uint64_t(37 * 21 * 5));
    }
  }
}

TEST(Render, RegenerationKeepsStreamsFuller) {
  Loaded l("builtin:materials-16");
  RenderSettings s = small(RenderMode::stream, 32, 32, 16);
  s.stream_size = 2048;
  s.regenerate = false;
  const RenderOutput plain_out = render(l.scene, l.bvh, s);
  s.regenerate = true;
  const RenderOutput regen_out = render(l.scene, l.bvh, s);
  const RenderStats &plain = plain_out.stats, &regen = regen_out.stats;
  const auto fill = [](const RenderStats& st) {
    return double(st.camera_rays + st.extension_rays) / double(st.trace_batches);
  };
  EXPECT_GT(fill(regen), 1.2 * fill(plain));
  EXPECT_EQ(regen.samples_accumulated, plain.samples_accumulated);
  // the same paths, only shaded in other company: the same image bit for bit (README)
  EXPECT_EQ(regen_out.film.rgb, plain_out.film.rgb);
}

TEST(Render, StreamShadingUtilizationBeatsPacket) {
  const RenderSettings packet_settings = small(RenderMode::packet, 32, 32, 8);
  if (const std::string why = test::why_unavailable("packet", packet_settings); !why.empty()) GTEST_SKIP() << why;
  Loaded l("builtin:materials-16");
  const auto util = [](const RenderStats& st) { return double(st.lanes_active) / double(st.lanes_executed); };
  const RenderStats st = render(l.scene, l.bvh, small(RenderMode::stream, 32, 32, 8)).stats;
  const RenderStats packet = render(l.scene, l.bvh, packet_settings).stats;
  // A 32x32 image gives short material runs per stream; full-size renders reach > 90%
  // (bench/RESULTS.md). Sorting must still beat packet shading by far.
  EXPECT_GT(util(st), 0.7);
  EXPECT_GT(util(st), 1.5 * util(packet));
}

TEST(Render, EveryModeShadesEachHitOnce) {
  // The camera inside a closed sphere: every ray traced (camera or extension) hits and is
  // shaded exactly once, so the shaded lanes count the rays. Single mode shades one point per
  // call with the scalar shader (one lane of one lane).
  Scene sc;
  sc.name = "inside a sphere";
  sc.materials.push_back(Material{});
  MeshBuilder(sc.mesh).sphere(Frame{}, 3.0f, 48, 24);
  sc.camera.eye = {0, 0.5f, 0};
  sc.camera.target = {1, 0, 0};
  sc.camera.vfov_deg = 60;
  sc.has_camera = true;
  sc.finalize();
  Loaded l(std::move(sc));
  std::string skipped;
  for (RenderMode mode : {RenderMode::single, RenderMode::packet, RenderMode::stream}) {
    const RenderSettings s = small(mode, 24, 16, 4);
    if (const std::string why = test::why_unavailable(mode_name(mode), s); !why.empty()) {
      skipped += why + "; ";
      continue;
    }
    const RenderStats st = render(l.scene, l.bvh, s).stats;
    SCOPED_TRACE(mode_name(mode));
    EXPECT_EQ(st.camera_rays, uint64_t(24 * 16 * 4));
    EXPECT_GT(st.extension_rays, st.camera_rays);
    EXPECT_EQ(st.lanes_active, st.camera_rays + st.extension_rays);
    EXPECT_EQ(st.samples_accumulated, st.camera_rays);
    if (mode == RenderMode::single) {
      EXPECT_EQ(st.simd_width, 1);
      EXPECT_EQ(st.lanes_executed, st.lanes_active);
      EXPECT_EQ(st.shading_batches, st.lanes_active);
      EXPECT_EQ(st.trace_batches, st.camera_rays + st.extension_rays);
    } else {
      EXPECT_GE(st.simd_width, 8);
      EXPECT_GE(st.lanes_executed, st.lanes_active);
      EXPECT_EQ(st.lanes_executed % uint64_t(st.simd_width), 0u);
    }
  }
  if (!skipped.empty()) GTEST_SKIP() << "not checked: " << skipped;
}

TEST(Render, MergingRemaindersPerShaderKindRaisesUtilizationOnly) {
  if (!cpu_supports(Isa::avx2)) GTEST_SKIP() << "stream shading needs AVX2, which this CPU lacks";
  Loaded l("builtin:materials-16");
  RenderSettings s = small(RenderMode::stream, 48, 48, 8);
  s.defer_tails = false;  // deferral alone fills most partial batches (next test)
  const RenderOutput merged = render(l.scene, l.bvh, s);
  s.merge_tails = false;
  const RenderOutput plain = render(l.scene, l.bvh, s);
  EXPECT_GT(merged.stats.merged_batches, 0u);
  EXPECT_EQ(plain.stats.merged_batches, 0u);
  EXPECT_LT(merged.stats.shading_batches, plain.stats.shading_batches);
  // Merging removes partly empty calls, so it cuts the idle lanes by a share that hardly
  // depends on the width. The utilization gain does depend on it: at 8 lanes the remainders are
  // smaller and the full calls more numerous, so fewer lanes idle to begin with (measured here,
  // seed 7: idle lanes 7036 -> 5980 at 16 lanes, utilization 0.772 -> 0.799; 3164 -> 2708 at
  // 8 lanes, 0.883 -> 0.898, a gain below the 0.02 this test used to demand).
  const auto idle = [](const RenderStats& st) { return double(st.lanes_executed - st.lanes_active); };
  EXPECT_LT(idle(merged.stats), 0.9 * idle(plain.stats)) << "width " << merged.stats.simd_width;
  // The same paths, each shaded with the same per-lane arithmetic and summed in sample order.
  // (Bit-identical with GCC 12 here; two inlined copies of the shader may contract to FMA
  // differently elsewhere, so only rounding-level differences are allowed.)
  EXPECT_EQ(merged.stats.lanes_active, plain.stats.lanes_active);
  EXPECT_EQ(merged.stats.total_rays(), plain.stats.total_rays());
  EXPECT_EQ(mismatch_fraction(merged.film, plain.film, 1e-5), 0.0);
}

TEST(Render, DeferringPartialBatchesRaisesUtilizationOnly) {
  if (!cpu_supports(Isa::avx2)) GTEST_SKIP() << "stream shading needs AVX2, which this CPU lacks";
  Loaded l("builtin:materials-16");
  for (bool merge : {true, false}) {
    RenderSettings s = small(RenderMode::stream, 64, 48, 8);  // 12 tiles in jobs of 4
    s.merge_tails = merge;
    const RenderOutput deferred = render(l.scene, l.bvh, s);
    s.defer_tails = false;
    const RenderOutput now = render(l.scene, l.bvh, s);
    const auto util = [](const RenderStats& st) { return double(st.lanes_active) / double(st.lanes_executed); };
    SCOPED_TRACE("merge " + std::to_string(merge));
    EXPECT_GT(deferred.stats.deferred_hits, 0u);
    EXPECT_LT(deferred.stats.deferred_again, deferred.stats.deferred_hits);
    EXPECT_EQ(now.stats.deferred_hits, 0u);
    EXPECT_LT(deferred.stats.shading_batches, now.stats.shading_batches);
    EXPECT_GT(util(deferred.stats), util(now.stats) + 0.02);
    EXPECT_GT(util(deferred.stats), 0.93);
    // Each hit is shaded once, later or not; rays are neither lost nor traced twice.
    EXPECT_EQ(deferred.stats.lanes_active, now.stats.lanes_active);
    EXPECT_EQ(deferred.stats.total_rays(), now.stats.total_rays());
    EXPECT_EQ(deferred.stats.samples_accumulated, uint64_t(64 * 48 * 8));
    EXPECT_EQ(mismatch_fraction(deferred.film, now.film, 1e-5), 0.0);
  }
}

TEST(Render, StreamBytesPerThreadUnder400KBAt2K) {
  // At 2K rays the stream itself (single-ray traversal, which has no scratch) stays under 400 KB
  // (the paper's figure); ORST adds its per-thread scratch and stays within 1 MiB (Zen 5's L2).
  // The default 8K stream with ORST stays within 3 MiB a thread.
  Loaded l("builtin:cornell");
  RenderSettings s = small(RenderMode::stream, 16, 16, 8);
  s.stream_size = 2048;
  s.traversal = StreamTraversal::single;
  const RenderStats st = render(l.scene, l.bvh, s).stats;
  EXPECT_GT(st.stream_bytes_per_thread, 2048u * 64);
  EXPECT_LT(st.stream_bytes_per_thread, 400u * 1024);
  s.traversal = StreamTraversal::automatic;
  const RenderStats orst = render(l.scene, l.bvh, s).stats;
  EXPECT_GE(orst.stream_bytes_per_thread, st.stream_bytes_per_thread);
  EXPECT_LT(orst.stream_bytes_per_thread, 1u << 20);
  const RenderStats def = render(l.scene, l.bvh, small(RenderMode::stream, 16, 16, 8)).stats;
  EXPECT_GT(def.stream_bytes_per_thread, 2 * orst.stream_bytes_per_thread);
  EXPECT_LT(def.stream_bytes_per_thread, 3u << 20);
}

TEST(Render, StreamBytesPerThreadCountTheStreamKernelsScratch) {
  Loaded l("builtin:cornell");
  RenderSettings single = small(RenderMode::stream, 16, 16, 8);
  single.traversal = StreamTraversal::single;
  const RenderStats plain = render(l.scene, l.bvh, single).stats;
  bool compared = false;
  for (StreamTraversal t : {StreamTraversal::drst, StreamTraversal::orst}) {
    RenderSettings s = small(RenderMode::stream, 16, 16, 8);
    s.traversal = t;
    const Kernel k = t == StreamTraversal::drst ? Kernel::drst : Kernel::orst;
    if (!kernel_available(k, active_isa())) continue;
    compared = true;
    // The same stream buffers plus the kernel's per-thread scratch, which holds at least one
    // ray id per ray of the 2K stream.
    EXPECT_GE(render(l.scene, l.bvh, s).stats.stream_bytes_per_thread, plain.stream_bytes_per_thread + 2048 * 4)
        << traversal_name(t);
  }
  if (!compared) GTEST_SKIP() << "no DRST or ORST kernel for ISA " << isa_name(active_isa());
}

TEST(Render, RegionMatchesTheFullFrameBitForBit) {
  // The crop's tiles and jobs are cut differently from the full frame's. 16 spp takes two
  // sample waves in a full tile; materials-16 merges and defers shading remainders, which
  // reorders finished paths; regeneration mixes waves.
  for (const char* name : {"builtin:cornell", "builtin:materials-16"}) {
    Loaded l(name);
    for (auto [spp, regen] : {std::pair{4, false}, {16, false}, {16, true}}) {
      RenderSettings s = small(RenderMode::stream, 40, 30, spp);
      s.regenerate = regen;
      const Film full = render(l.scene, l.bvh, s).film;
      s.region = Region{5, 7, 29, 30};
      const Film crop = render(l.scene, l.bvh, s).film;
      ASSERT_EQ(crop.width, 24);
      ASSERT_EQ(crop.height, 23);
      for (int y = 0; y < crop.height; ++y)
        for (int x = 0; x < crop.width; ++x)
          for (int c = 0; c < 3; ++c)
            ASSERT_EQ(crop.get(x, y)[c], full.get(x + 5, y + 7)[c])
                << name << " spp " << spp << " regenerate " << regen << " at " << x << "," << y;
    }
  }
}

TEST(Render, BadSettingsAreInputErrors) {
  Loaded l("builtin:cornell");
  RenderSettings s = small(RenderMode::stream, 8, 8, 1);
  s.stream_size = 100;
  EXPECT_THROW(render(l.scene, l.bvh, s), InputError);
  s = small(RenderMode::stream, 8, 8, 1);
  s.region = Region{0, 0, 9, 8};
  EXPECT_THROW(render(l.scene, l.bvh, s), InputError);
  s = small(RenderMode::packet, 8, 8, 1);
  s.simd_width = 4;
  EXPECT_THROW(render(l.scene, l.bvh, s), InputError);
}

}  // namespace
}  // namespace rs
