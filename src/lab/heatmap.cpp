#include "lab/heatmap.h"
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include "core/error.h"

namespace rs::lab {

CostImage cost_image(int width, int height, const std::vector<PixelSample>& px, const std::vector<RayCost>& cost) {
  if (px.size() != cost.size()) throw InputError("heatmap: pixel list and rays differ in length");
  CostImage im;
  im.width = width;
  im.height = height;
  const size_t n = size_t(width) * size_t(height);
  std::vector<double> sn(n, 0.0), st(n, 0.0);
  im.rays.assign(n, 0);
  for (size_t i = 0; i < px.size(); ++i) {
    if (px[i].pixel >= n)
      throw InputError("heatmap: ray " + std::to_string(i) + " belongs to pixel " + std::to_string(px[i].pixel) +
                       ", outside the " + std::to_string(width) + "x" + std::to_string(height) + " frame");
    sn[px[i].pixel] += cost[i].nodes;
    st[px[i].pixel] += cost[i].tris;
    ++im.rays[px[i].pixel];
  }
  im.nodes.assign(n, 0.0f);
  im.tris.assign(n, 0.0f);
  for (size_t p = 0; p < n; ++p)
    if (im.rays[p]) {
      im.nodes[p] = float(sn[p] / im.rays[p]);
      im.tris[p] = float(st[p] / im.rays[p]);
    }
  return im;
}

float nice_scale(float v) {
  if (!(v > 0.0f)) return 1.0f;
  const double e = std::pow(10.0, std::floor(std::log10(double(v))));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * e >= double(v) * (1.0 - 1e-9)) return float(m * e);
  return float(10.0 * e);
}

namespace {

constexpr int margin = 10, gap = 10, label_h = 22, bar_h = 14, bar_text_h = 30;
constexpr Rgb background = {255, 255, 255}, ink = {0, 0, 0};

int row_height(int h) { return label_h + h + 6 + bar_h + bar_text_h; }

std::string fmt(float v) {
  char b[32];
  if (v >= 100.0f || v == std::floor(v)) std::snprintf(b, sizeof b, "%.0f", double(v));
  else std::snprintf(b, sizeof b, "%.1f", double(v));
  return b;
}

}  // namespace

void heatmap_panel_origin(const std::vector<HeatmapPanel>& panels, int p, int r, int& x, int& y) {
  const int w = panels[0].image.width, h = panels[0].image.height;
  x = margin + p * (w + gap);
  y = margin + r * row_height(h) + label_h;
}

Canvas heatmap_figure(const std::vector<HeatmapPanel>& panels, float& node_scale, float& tri_scale) {
  if (panels.empty()) throw InputError("heatmap: nothing to draw");
  const int w = panels[0].image.width, h = panels[0].image.height;
  for (const HeatmapPanel& p : panels)
    if (p.image.width != w || p.image.height != h) throw InputError("heatmap: panels of different sizes");
  const int np = int(panels.size());
  const int fig_w = std::max(2 * margin + np * w + (np - 1) * gap, 2 * margin + 360);
  Canvas c(fig_w, 2 * margin + 2 * row_height(h), background);
  float* scales[2] = {&node_scale, &tri_scale};
  const char* titles[2] = {"node visits per ray (mean per pixel)", "triangle tests per ray (mean per pixel)"};
  for (int r = 0; r < 2; ++r) {
    float& s = *scales[r];
    if (!(s > 0.0f)) {
      float mx = 0.0f;
      for (const HeatmapPanel& p : panels)
        for (float v : r == 0 ? p.image.nodes : p.image.tris) mx = std::max(mx, v);
      s = nice_scale(mx);
    }
    for (int p = 0; p < np; ++p) {
      int x0, y0;
      heatmap_panel_origin(panels, p, r, x0, y0);
      const CostImage& im = panels[size_t(p)].image;
      const std::vector<float>& v = r == 0 ? im.nodes : im.tris;
      c.text(x0, y0 - label_h + 4, panels[size_t(p)].label, ink, 2);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const size_t i = size_t(y) * size_t(w) + size_t(x);
          c.set(x0 + x, y0 + y, im.rays[i] ? cost_colour(v[i] / s) : no_ray_colour);
        }
    }
    // colour bar across the row, 0 .. S
    const int bx0 = margin, bx1 = fig_w - margin, by = margin + r * row_height(h) + label_h + h + 6;
    for (int x = bx0; x < bx1; ++x) {
      const Rgb col = cost_colour(float(x - bx0) / float(bx1 - 1 - bx0));
      c.fill_rect(x, by, x + 1, by + bar_h, col);
    }
    const float ticks[3] = {0.0f, 0.5f * s, s};
    for (int k = 0; k < 3; ++k) {
      const int tx = bx0 + int(std::lround(float(k) * 0.5f * float(bx1 - 1 - bx0)));
      c.fill_rect(tx, by + bar_h, tx + 1, by + bar_h + 4, ink);
      const std::string t = fmt(ticks[k]);
      const int tw = text_width(t);
      c.text(std::clamp(tx - tw / 2, 0, fig_w - tw), by + bar_h + 5, t, ink);
    }
    c.text(bx0 + (bx1 - bx0) / 2 - text_width(titles[r]) / 2, by + bar_h + 17, titles[r], ink);
  }
  return c;
}

void write_cost_exr(const std::string& path, const std::vector<HeatmapPanel>& panels) {
  if (panels.empty()) return;
  const int w = panels[0].image.width, h = panels[0].image.height;
  Imf::Header header(w, h);
  Imf::FrameBuffer fb;
  std::vector<std::vector<float>> rays;
  rays.reserve(panels.size());
  for (const HeatmapPanel& p : panels) {
    std::string base = p.label;
    std::replace(base.begin(), base.end(), ' ', '_');
    header.channels().insert(base + ".nodes", Imf::Channel(Imf::FLOAT));
    header.channels().insert(base + ".tris", Imf::Channel(Imf::FLOAT));
    header.channels().insert(base + ".rays", Imf::Channel(Imf::FLOAT));
    rays.emplace_back(p.image.rays.begin(), p.image.rays.end());
    const size_t xs = sizeof(float), ys = sizeof(float) * size_t(w);
    fb.insert(base + ".nodes", Imf::Slice(Imf::FLOAT, (char*)p.image.nodes.data(), xs, ys));
    fb.insert(base + ".tris", Imf::Slice(Imf::FLOAT, (char*)p.image.tris.data(), xs, ys));
    fb.insert(base + ".rays", Imf::Slice(Imf::FLOAT, (char*)rays.back().data(), xs, ys));
  }
  try {
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(h);
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot write EXR (" + e.what() + ")");
  }
}

}  // namespace rs::lab
