// The .rays / .hits / .occl interchange files of `raystream trace`
// (../shared/formats/rays-and-hits.md): little-endian, magic + uint64 count + records.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "core/ray.h"

namespace rs {

/// Reads a .rays file. Throws InputError on a missing file, bad magic, or a size that does
/// not match the declared count (truncated or trailing bytes).
std::vector<Ray> read_rays(const std::string& path);
void write_rays(const std::string& path, const std::vector<Ray>& rays);

/// Closest-hit results (.hits), one per ray in order; misses have t = +inf, u = v = 0, prim = invalid_prim.
std::vector<Hit> read_hits(const std::string& path);
void write_hits(const std::string& path, const std::vector<Hit>& hits);

/// Occlusion results (.occl): 1 = occluded, 0 = not.
std::vector<uint8_t> read_occlusion(const std::string& path);
void write_occlusion(const std::string& path, const std::vector<uint8_t>& occluded);

}  // namespace rs
