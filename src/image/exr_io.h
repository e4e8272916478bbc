// OpenEXR reading and writing of Films, with render metadata in the header.
#pragma once
#include <map>
#include <string>
#include "image/film.h"

namespace rs {

/// Render metadata stored as EXR header attributes (rs.* names) and read back.
struct ExrMetadata {
  std::map<std::string, std::string> strings;  ///< e.g. "scene", "mode"
  std::map<std::string, double> numbers;       ///< e.g. "spp", "render_seconds"
};

/// Where a film sits in the full frame: the EXR display window is full_width x full_height and
/// the data window is [x0, x0 + film.width) x [y0, y0 + film.height) (a crop, for --region).
struct ExrWindow {
  int full_width = 0, full_height = 0;  ///< 0 = same as the film
  int x0 = 0, y0 = 0;
};

/// Writes film as RGB EXR (32-bit float, or half when half_float) to path as write_output does
/// ("-" is standard output; a regular file is replaced through a temporary, so an interrupted
/// write never leaves a corrupt file). Throws InputError if it cannot be written.
void write_exr(const std::string& path, const Film& film, const ExrMetadata& meta = {}, bool half_float = false,
               const ExrWindow& window = {});

/// Reads the RGB channels of an EXR file (a missing channel reads as 0; Y-only files give grey).
/// Throws InputError on unreadable or malformed files. meta and window are optional outputs.
Film read_exr(const std::string& path, ExrMetadata* meta = nullptr, ExrWindow* window = nullptr);

}  // namespace rs
