// PNG output (8-bit sRGB) through stb_image_write, with exposure and a tonemapping choice.
#pragma once
#include <string>
#include "image/film.h"

namespace rs {

enum class Tonemap { clamp, aces };

/// Linear -> display: scales by 2^exposure, tonemaps (clamp to [0,1], or the ACES filmic fit by
/// Narkowicz 2015), then encodes with the sRGB transfer curve.
Vec3 tonemap_pixel(Vec3 linear, Tonemap op, float exposure);
/// sRGB transfer curve (IEC 61966-2-1), input clamped to [0,1].
float linear_to_srgb(float v);
float srgb_to_linear(float v);

/// Writes film as an 8-bit RGB PNG to path as write_output does ("-" is standard output; a
/// regular file is replaced through a temporary). Throws InputError on failure.
void write_png(const std::string& path, const Film& film, Tonemap op = Tonemap::aces, float exposure = 0.0f);

}  // namespace rs
