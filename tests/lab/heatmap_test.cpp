// Cost images: the documented scale (linear 0..S, S nice-rounded from the largest pixel or
// given), per-pixel means, grey where no ray landed, and determinism from capture to figure.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include "bvh/builder.h"
#include "core/error.h"
#include "integrator/render.h"
#include "lab/heatmap.h"
#include "lab/kernel_run.h"
#include "scenes/load_scene.h"

namespace rs {
namespace {

using lab::HeatmapPanel;

TEST(Heatmap, NiceScale) {
  EXPECT_EQ(lab::nice_scale(0.0f), 1.0f);
  EXPECT_EQ(lab::nice_scale(3.0f), 5.0f);
  EXPECT_EQ(lab::nice_scale(7.2f), 10.0f);
  EXPECT_EQ(lab::nice_scale(10.0f), 10.0f);
  EXPECT_EQ(lab::nice_scale(12.0f), 20.0f);
  EXPECT_FLOAT_EQ(lab::nice_scale(0.3f), 0.5f);
  EXPECT_EQ(lab::nice_scale(150.0f), 200.0f);
}

TEST(Heatmap, MeansPerPixel) {
  const std::vector<lab::PixelSample> px = {{0, 0}, {0, 1}, {5, 0}};
  std::vector<RayCost> cost(3);
  cost[0].nodes = 2, cost[1].nodes = 4, cost[2].nodes = 7;
  cost[0].tris = 1, cost[1].tris = 2, cost[2].tris = 3;
  const lab::CostImage im = lab::cost_image(3, 2, px, cost);
  EXPECT_EQ(im.rays[0], 2u);
  EXPECT_FLOAT_EQ(im.nodes[0], 3.0f);
  EXPECT_FLOAT_EQ(im.tris[0], 1.5f);
  EXPECT_FLOAT_EQ(im.nodes[5], 7.0f);
  EXPECT_EQ(im.rays[1], 0u);
  EXPECT_THROW(lab::cost_image(2, 2, px, cost), InputError) << "pixel 5 lies outside a 2x2 frame";
}

/// Two 4x3 panels: panel 0 ramps 0..11 node visits, panel 1 is twice panel 0; pixel 11 of
/// panel 1 has no ray.
std::vector<HeatmapPanel> ramp_panels() {
  std::vector<HeatmapPanel> p(2);
  for (int k = 0; k < 2; ++k) {
    lab::CostImage& im = p[size_t(k)].image;
    im.width = 4, im.height = 3;
    for (int i = 0; i < 12; ++i) {
      im.nodes.push_back(float(i * (k + 1)));
      im.tris.push_back(float(i) * 0.5f);
      im.rays.push_back(k == 1 && i == 11 ? 0 : 1);
    }
    p[size_t(k)].label = k ? "two" : "one";
  }
  return p;
}

TEST(Heatmap, FigureUsesOneDocumentedScalePerMetric) {
  const std::vector<HeatmapPanel> panels = ramp_panels();
  float ns = 0.0f, ts = 0.0f;
  const lab::Canvas c = lab::heatmap_figure(panels, ns, ts);
  EXPECT_EQ(ns, 50.0f) << "largest node value 20 (panel two, pixel 10) rounds up to 50";
  EXPECT_EQ(ts, 10.0f) << "largest triangle value 5.5 rounds up to 10";
  for (int p = 0; p < 2; ++p)
    for (int r = 0; r < 2; ++r) {
      int x0, y0;
      lab::heatmap_panel_origin(panels, p, r, x0, y0);
      for (int i = 0; i < 12; ++i) {
        const lab::CostImage& im = panels[size_t(p)].image;
        const lab::Rgb want = im.rays[size_t(i)] == 0 ? lab::no_ray_colour
                                                      : lab::cost_colour((r ? im.tris : im.nodes)[size_t(i)] / (r ? ts : ns));
        EXPECT_EQ(c.get(x0 + i % 4, y0 + i / 4), want) << "panel " << p << " row " << r << " pixel " << i;
      }
    }
  // a given scale is used as is, and values above it saturate
  float ns2 = 10.0f, ts2 = 0.0f;
  const lab::Canvas c2 = lab::heatmap_figure(panels, ns2, ts2);
  int x0, y0;
  lab::heatmap_panel_origin(panels, 1, 0, x0, y0);
  EXPECT_EQ(ns2, 10.0f);
  EXPECT_EQ(c2.get(x0 + 2, y0 + 2), lab::cost_colour(1.0f)) << "20 on a 0..10 scale saturates";
  EXPECT_EQ(c2.get(x0 + 1, y0 + 0), lab::cost_colour(0.2f));
  EXPECT_NE(lab::cost_colour(0.0f), lab::cost_colour(1.0f));
}

TEST(Heatmap, DeterministicFromCaptureToFigure) {
  const Scene scene = load_scene("builtin:default");
  const Bvh8 bvh = build_bvh8(scene.mesh);
  RenderSettings s;
  s.width = 32, s.height = 18, s.spp = 2;
  RayCapture cap(1000000, 0);
  s.capture = &cap;
  render(scene, bvh, s);
  const auto kinds = cap.finish();
  const CapturedKind& cam = kinds.at("camera");
  std::vector<Ray> rays;
  std::vector<lab::PixelSample> px;
  for (const CapturedRay& r : cam.rays) rays.push_back(r.ray), px.push_back({r.pixel, r.sample});
  const lab::RayArrays soa(rays);
  std::vector<uint8_t> figures[2];
  for (int t = 0; t < 2; ++t) {
    tbb::task_arena arena(t + 1);
    std::vector<HeatmapPanel> panels;
    arena.execute([&] {
      for (Kernel k : {Kernel::single, Kernel::orst}) {
        if (!kernel_available(k, active_isa())) continue;
        std::vector<RayCost> cost(rays.size());
        lab::TraceResults res(rays.size());
        lab::trace_all(k, bvh, soa, false, res, cost.data());
        panels.push_back({kernel_name(k), lab::cost_image(s.width, s.height, px, cost)});
      }
    });
    float ns = 0, ts = 0;
    figures[t] = lab::heatmap_figure(panels, ns, ts).px;
    EXPECT_GE(ns, 1.0f);
  }
  EXPECT_EQ(figures[0], figures[1]) << "1 and 2 threads give the same figure";
}

}  // namespace
}  // namespace rs
