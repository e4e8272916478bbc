// A small 8-bit RGB canvas for the laboratory's figures (heatmaps with colour bars, bar
// charts): filled rectangles, text in stb_easy_font's built-in font, a colour map, PNG output.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rs::lab {

using Rgb = std::array<uint8_t, 3>;

struct Canvas {
  int width = 0, height = 0;
  std::vector<uint8_t> px;  ///< RGB, row-major from the top
  Canvas(int w, int h, Rgb fill);
  void set(int x, int y, Rgb c);
  Rgb get(int x, int y) const;
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);  ///< [x0, x1) x [y0, y1), clipped
  /// Text with its top-left corner at (x, y), each font pixel `scale` pixels wide.
  void text(int x, int y, const std::string& s, Rgb c, int scale = 1);
};

/// Width in pixels of text() of s at scale.
int text_width(const std::string& s, int scale = 1);
constexpr int text_height(int scale = 1) { return 8 * scale; }

/// The colour map of the cost images: 0 -> dark blue, 1 -> yellow-white (a perceptually
/// ordered ramp close to matplotlib's "inferno"); t is clamped to [0, 1].
Rgb cost_colour(float t);

/// Distinct colours for the bars of chart series i.
Rgb series_colour(int i);

/// Writes the canvas as PNG (write_output rules: "-" is standard output, files replaced
/// atomically). Throws InputError on failure.
void write_png(const std::string& path, const Canvas& c);

}  // namespace rs::lab
