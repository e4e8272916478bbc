// Cost images: per-pixel mean node visits and triangle tests of the rays of a capture, as a
// false-colour figure (panels side by side on one scale per metric, each row with a colour
// bar and its scale) and as raw EXR channels.
//
// Scale: linear from 0 to S, S = the given scale or else the largest pixel value over all
// panels of the metric rounded up to 1, 2 or 5 x 10^k (nice_scale); values above S saturate.
// Pixels without a captured ray are grey (no_ray_colour).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "lab/capture_files.h"
#include "lab/raster.h"
#include "traverse/traverse.h"

namespace rs::lab {

constexpr Rgb no_ray_colour = {96, 96, 96};

/// Per-pixel means of one kernel's costs over the rays of each pixel.
struct CostImage {
  int width = 0, height = 0;
  std::vector<float> nodes, tris;  ///< mean per ray of the pixel (0 where rays == 0)
  std::vector<uint32_t> rays;      ///< rays of the pixel
};
/// px[i] is ray i's pixel; pixels outside width x height are refused (InputError).
CostImage cost_image(int width, int height, const std::vector<PixelSample>& px, const std::vector<RayCost>& cost);

/// Smallest 1, 2 or 5 x 10^k >= v (1 for v <= 0).
float nice_scale(float v);

struct HeatmapPanel {
  std::string label;  ///< e.g. "orst moller"
  CostImage image;
};

/// The figure: row 1 node visits, row 2 triangle tests; panels left to right; a colour bar
/// under each row labelled 0, S/2 and S. Scales <= 0 are chosen as the file comment says and
/// returned through node_scale / tri_scale.
Canvas heatmap_figure(const std::vector<HeatmapPanel>& panels, float& node_scale, float& tri_scale);

/// Layout of heatmap_figure, for tests: top-left corner of panel p's image in row r.
void heatmap_panel_origin(const std::vector<HeatmapPanel>& panels, int p, int r, int& x, int& y);

/// Writes every panel's channels LABEL.nodes, LABEL.tris (float means) and LABEL.rays to an EXR.
void write_cost_exr(const std::string& path, const std::vector<HeatmapPanel>& panels);

}  // namespace rs::lab
