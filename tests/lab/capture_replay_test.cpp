// Ray capture: a capturing render is the normal render; its files replay through the kernels
// with the render's results bit for bit, whatever the kernel (equal-t ties go to the smaller
// triangle index in every kernel) and agree with Embree; the subsample is deterministic; compare-kernels finds no
// disagreement on it.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include "bvh/builder.h"
#include "integrator/render.h"
#include "lab/capture_files.h"
#include "lab/compare_kernels.h"
#include "lab/kernel_run.h"
#include "scenes/load_scene.h"
#include "scene/ray_file.h"
#include "traverse/oracle_compare.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

struct Loaded {
  Scene scene = load_scene("builtin:default");
  Bvh8 bvh = build_bvh8(scene.mesh);
};
const Loaded& scene() {
  static const Loaded l;
  return l;
}

RenderSettings small(RenderMode mode) {
  RenderSettings s;
  s.width = 40;
  s.height = 24;
  s.spp = 2;
  s.seed = 3;
  s.mode = mode;
  return s;
}

RenderOutput render_threads(const RenderSettings& s, int threads) {
  tbb::task_arena arena(threads);
  RenderOutput out;
  arena.execute([&] { out = render(scene().scene, scene().bvh, s); });
  return out;
}

/// A fresh folder under the temporary directory, removed when the test program ends.
fs::path temp_dir(const std::string& name) {
  static struct Cleanup {
    std::vector<fs::path> dirs;
    ~Cleanup() {
      std::error_code ec;
      for (const fs::path& d : dirs) fs::remove_all(d, ec);
    }
  } cleanup;
  const fs::path d = fs::temp_directory_path() / ("rs_lab_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  cleanup.dirs.push_back(d);
  return d;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, 4) == 0; }

/// Captures a small render into a folder (once per mode).
const lab::Capture& captured(RenderMode mode) {
  static std::map<RenderMode, lab::Capture> caps;
  if (!caps.count(mode)) {
    RenderSettings s = small(mode);
    RayCapture cap(1000000, s.seed);
    s.capture = &cap;
    render_threads(s, 2);
    const fs::path dir = temp_dir(std::string("cap_") + mode_name(mode));
    lab::write_capture(dir.string(), cap.finish(), {{"width", s.width}, {"height", s.height}});
    caps[mode] = lab::read_capture(dir.string());
  }
  return caps[mode];
}

TEST(RayCapture, CapturingRenderIsTheNormalRender) {
  const RenderSettings plain = small(RenderMode::stream);
  RenderSettings s = plain;
  RayCapture cap(1000000, s.seed);
  s.capture = &cap;
  const RenderOutput a = render_threads(plain, 2), b = render_threads(s, 2);
  ASSERT_EQ(a.film.rgb.size(), b.film.rgb.size());
  EXPECT_EQ(std::memcmp(a.film.rgb.data(), b.film.rgb.data(), a.film.rgb.size() * sizeof(float)), 0);
  EXPECT_EQ(a.stats.total_rays(), b.stats.total_rays());
  const auto kinds = cap.finish();
  uint64_t ext = 0, shadow = 0;
  for (const auto& [name, k] : kinds) {
    EXPECT_EQ(k.traced, k.rays.size()) << name << ": under the limit every ray is kept";
    (k.shadow ? shadow : ext) += k.traced;
  }
  ASSERT_TRUE(kinds.count("camera") && kinds.count("bounce1") && kinds.count("shadow1"));
  EXPECT_EQ(kinds.at("camera").traced, uint64_t(40 * 24 * 2));
  EXPECT_EQ(ext, b.stats.camera_rays + b.stats.extension_rays);
  EXPECT_EQ(shadow, b.stats.shadow_rays);
}

class CaptureReplay : public ::testing::TestWithParam<std::tuple<RenderMode, Kernel>> {};

TEST_P(CaptureReplay, EveryKernelReplaysTheRenderExactly) {
  const auto [mode, k] = GetParam();
  if (!kernel_available(k, active_isa())) GTEST_SKIP() << kernel_name(k) << " replay not run: not available on this CPU";
  const lab::Capture& cap = captured(mode);
  ASSERT_GE(cap.files.size(), 4u);
  // every kernel finds the same hit bit for bit: one triangle test, and equal-t ties go to the
  // smaller triangle index (closer_hit), whatever order a kernel tests the triangles in
  const bool exact = true;
  for (const lab::CaptureFile& f : cap.files) {
    const std::vector<Ray> rays = read_rays(f.rays);
    ASSERT_EQ(rays.size(), f.count) << f.name;
    const lab::RayArrays soa(rays);
    lab::TraceResults res(rays.size());
    lab::trace_all(k, scene().bvh, soa, f.shadow, res);
    size_t bad = 0;
    if (f.shadow) {
      const std::vector<uint8_t> rec = read_occlusion(f.results);
      for (size_t i = 0; i < rays.size(); ++i) bad += rec[i] != res.occluded[i];
    } else {
      const std::vector<Hit> rec = read_hits(f.results);
      for (size_t i = 0; i < rays.size(); ++i) {
        const Hit h{res.t[i], res.u[i], res.v[i], res.prim[i]};
        const bool ok = exact ? rec[i].prim == h.prim && same_bits(rec[i].t, h.t) && same_bits(rec[i].u, h.u) &&
                                    same_bits(rec[i].v, h.v)
                              : lab::hits_agree(rec[i], h);
        bad += ok ? 0 : 1;
      }
    }
    EXPECT_EQ(bad, 0u) << f.name << " with " << kernel_name(k) << " (" << rays.size() << " rays)";
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, CaptureReplay,
                         ::testing::Combine(::testing::Values(RenderMode::single, RenderMode::stream),
                                            ::testing::Values(Kernel::single, Kernel::packet8, Kernel::packet16,
                                                              Kernel::drst, Kernel::orst)),
                         [](const auto& info) {
                           return std::string(mode_name(std::get<0>(info.param))) + "_" + kernel_name(std::get<1>(info.param));
                         });

TEST(RayCapture, SubsampleIsUniformAndDeterministic) {
  std::map<std::string, CapturedKind> runs[2];
  for (int t = 0; t < 2; ++t) {
    RenderSettings s = small(RenderMode::stream);
    RayCapture cap(300, s.seed);
    s.capture = &cap;
    render_threads(s, t + 1);
    runs[t] = cap.finish();
  }
  RenderSettings s = small(RenderMode::stream);
  RayCapture full_cap(1000000, s.seed);
  s.capture = &full_cap;
  render_threads(s, 2);
  const auto full = full_cap.finish();
  for (const auto& [name, k] : runs[0]) {
    const CapturedKind& k1 = runs[1].at(name);
    ASSERT_EQ(k.rays.size(), std::min<uint64_t>(300, k.traced)) << name;
    ASSERT_EQ(k.rays.size(), k1.rays.size()) << name;
    for (size_t i = 0; i < k.rays.size(); ++i) {
      ASSERT_EQ(k.rays[i].pixel, k1.rays[i].pixel) << name << " differs between 1 and 2 threads";
      ASSERT_EQ(k.rays[i].sample, k1.rays[i].sample);
      ASSERT_EQ(std::memcmp(&k.rays[i].ray, &k1.rays[i].ray, sizeof(Ray)), 0);
    }
  }
  // camera rays: 1920 traced, 300 kept, spread over the frame (not the first tiles)
  const CapturedKind& cam = runs[0].at("camera");
  ASSERT_EQ(cam.traced, 1920u);
  int rows_hit[24] = {};
  for (const CapturedRay& r : cam.rays) rows_hit[r.pixel / 40] = 1;
  int rows = 0;
  for (int y = 0; y < 24; ++y) rows += rows_hit[y];
  EXPECT_GE(rows, 20) << "a uniform subsample of 300 of 960 pixels x 2 spp reaches nearly every row";
  // every kept ray is one of the full capture's, with its result
  const CapturedKind& fb = full.at("bounce1");
  for (const CapturedRay& r : runs[0].at("bounce1").rays) {
    auto it = std::find_if(fb.rays.begin(), fb.rays.end(),
                           [&](const CapturedRay& q) { return q.pixel == r.pixel && q.sample == r.sample; });
    ASSERT_NE(it, fb.rays.end());
    EXPECT_EQ(std::memcmp(&it->ray, &r.ray, sizeof(Ray)), 0);
    EXPECT_EQ(it->hit.prim, r.hit.prim);
  }
}

TEST(CompareKernels, NoDisagreementOnASmallCapture) {
  const lab::Capture& cap = captured(RenderMode::stream);
  std::vector<lab::RayFileSpec> files;
  for (const lab::CaptureFile& f : cap.files) files.push_back({f.name, f.rays, f.results, f.shadow});
  std::vector<Kernel> kernels;
  for (Kernel k : {Kernel::single, Kernel::packet8, Kernel::packet16, Kernel::drst, Kernel::orst})
    if (kernel_available(k, active_isa())) kernels.push_back(k);
  const std::vector<lab::CompareRow> rows = lab::compare_kernels(scene().bvh, files, kernels, 1);
  ASSERT_EQ(rows.size(), files.size() * kernels.size());
  for (const lab::CompareRow& r : rows) {
    EXPECT_EQ(r.disagreements, 0u) << r.file << " " << r.kernel;
    EXPECT_EQ(r.recorded_disagreements, 0) << r.file << " " << r.kernel;
    EXPECT_GT(r.mrays, 0.0);
    EXPECT_GE(r.nodes, 1.0) << "every ray visits the root";
    if (r.kernel == std::string("single")) {
      EXPECT_DOUBLE_EQ(r.ratio, 1.0);
    }
  }
  // the CSV has one line per row plus the header
  const std::string csv = lab::rows_csv(rows);
  EXPECT_EQ(size_t(std::count(csv.begin(), csv.end(), '\n')), rows.size() + 1);
}

TEST(CompareKernels, CountsADisagreement) {
  const lab::Capture& cap = captured(RenderMode::stream);
  const lab::CaptureFile& f = cap.files[0];
  ASSERT_EQ(f.name, "camera");
  std::vector<Hit> hits = read_hits(f.results);
  size_t changed = 0;
  for (Hit& h : hits)
    if (h.prim != invalid_prim && changed < 3) h.t *= 1.5f, ++changed;
  ASSERT_EQ(changed, 3u);
  const fs::path bad = temp_dir("bad_hits");
  fs::create_directories(bad);
  write_hits((bad / "camera.hits").string(), hits);
  const std::vector<lab::CompareRow> rows =
      lab::compare_kernels(scene().bvh, {{"camera", f.rays, (bad / "camera.hits").string(), false}}, {Kernel::single}, 1);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].recorded_disagreements, 3);
  EXPECT_EQ(rows[0].disagreements, 0u);
}

// The printed table's "disagree" column: the count against the first kernel, then "/recorded"
// only where recorded results were given.
TEST(CompareKernels, TableShowsRecordedDisagreementsOnlyWhenGiven) {
  const auto table = [](int64_t recorded) {
    lab::CompareRow r;
    r.file = "camera";
    r.kernel = "single";
    r.rays = 10;
    r.disagreements = 2;
    r.recorded_disagreements = recorded;
    std::FILE* f = std::tmpfile();
    lab::print_table({r}, f);
    std::rewind(f);
    std::string text;
    for (int c; (c = std::fgetc(f)) != EOF;) text += char(c);
    std::fclose(f);
    return text;
  };
  const std::string none = table(-1), three = table(3);
  EXPECT_NE(none.find(" 2\n"), std::string::npos) << none;
  EXPECT_EQ(none.find("-1"), std::string::npos) << none;
  EXPECT_NE(three.find(" 2/3\n"), std::string::npos) << three;
}

}  // namespace
}  // namespace rs

// The "agrees with Embree" column of compare-kernels lives here (Embree stays out of src/): the
// render's recorded results of every captured set against Embree's robust mode, with the oracle
// tests' tolerances (tests/traverse/oracle_compare.h).

namespace rs {
namespace {

TEST(CompareKernels, CaptureAgreesWithEmbree) {
  const lab::Capture& cap = captured(RenderMode::stream);
  const test::EmbreeScene emb(scene().scene.mesh, /*robust=*/true);
  for (const lab::CaptureFile& f : cap.files) {
    const std::vector<Ray> rays = read_rays(f.rays);
    test::SetReport rep;
    if (f.shadow) {
      const std::vector<uint8_t> ours = read_occlusion(f.results);
      std::vector<uint8_t> ref(rays.size());
      for (size_t i = 0; i < rays.size(); ++i) ref[i] = emb.occluded(rays[i]) ? 1 : 0;
      rep = test::compare_occluded(rays, ours, ref, scene().scene.mesh, emb,
                                   [&](const Ray& r) { return intersect1(scene().bvh, r); });
    } else {
      const std::vector<Hit> rec = read_hits(f.results);
      test::HitBatch ours(rays.size());
      std::vector<Hit> ref(rays.size());
      for (size_t i = 0; i < rays.size(); ++i) {
        ours.t[i] = rec[i].t, ours.u[i] = rec[i].u, ours.v[i] = rec[i].v, ours.prim[i] = rec[i].prim;
        ref[i] = emb.intersect(rays[i]);
      }
      rep = test::compare_hits(rays, ours, ref, scene().scene.mesh);
    }
    EXPECT_EQ(rep.mismatches, 0u) << f.name << ": " << rep.first;
  }
}

}  // namespace
}  // namespace rs
