// What a render records in its EXR header (rs.* attributes) so that `raystream merge` can put
// crops and sample slices of one frame back together, and refuse parts of different frames.
#pragma once
#include <cstdint>
#include <string>
#include "image/exr_io.h"
#include "bvh/bvh8.h"
#include "integrator/render.h"

namespace rs::cli {

/// One render's place in the full job: the frame it belongs to, its crop and its samples.
struct PartHeader {
  std::string scene, mode;
  std::string scene_hash;          ///< hex FNV-1a of everything that changes the image (see frame_hash)
  uint32_t seed = 0;
  int full_width = 0, full_height = 0;
  Region region;                   ///< pixels of the full frame this part holds (x1, y1 exclusive)
  int sample_begin = 0, spp = 0;   ///< samples [sample_begin, sample_begin + spp) of every pixel
  int spp_requested = 0;           ///< less than spp when a time limit or an interrupt stopped it
  bool interrupted = false;
  double render_seconds = 0;
  int merged_parts = 0;            ///< > 0 for the output of `merge`

  int sample_end() const { return sample_begin + spp; }
  ExrMetadata to_meta() const;
  /// Reads the attributes back; throws InputError naming path if any required one is missing.
  static PartHeader from_meta(const ExrMetadata& m, const std::string& path);
};

/// Incremental 64-bit FNV-1a.
struct Fnv1a {
  uint64_t h = 0xcbf29ce484222325ull;
  void add(const void* data, size_t n);
  void add(const std::string& s) { add(s.data(), s.size()); add("\0", 1); }
  template <class T>
  void add_value(T v) { add(&v, sizeof v); }
  std::string hex() const;
};

/// Hash of the frame a render belongs to: the scene file's bytes (or the builtin name), the
/// camera override, environment map bytes and scale, resolution, seed, max depth and mode.
/// Parts with equal hashes sample the same image, so their samples may be combined.
std::string frame_hash(const std::string& scene_spec, const std::string& camera, const RenderSettings& s,
                       TriangleTest triangle = TriangleTest::watertight);

}  // namespace rs::cli
