// Ray capture (render --capture-rays): the rays a render traces, with the results the render's
// kernel found, collected per kind and bounce ("camera", "bounce1".., "shadow1"..). Each kind
// keeps a uniform subsample of at most `limit` rays: the rays with the smallest keys, a hash of
// (seed, kind, pixel, sample), so the sample does not depend on threads or tiling. Writing the
// files is the caller's (lab/capture_files.h).
#pragma once
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>
#include "core/ray.h"

namespace rs {

/// One traced ray as the render traced it, and where it came from.
struct CapturedRay {
  uint64_t key = 0;  ///< subsample key (smallest kept)
  Ray ray;
  Hit hit;                ///< closest-hit rays
  uint8_t occluded = 0;   ///< shadow rays
  uint32_t pixel = 0;     ///< y * frame width + x
  uint32_t sample = 0;
};

/// The rays of one kind: the kept subsample and how many rays the render traced of it.
struct CapturedKind {
  bool shadow = false;
  uint32_t bounce = 0;  ///< 0 = camera rays; shadow rays: the vertex's bounce + 1
  uint64_t traced = 0;
  std::vector<CapturedRay> rays;  ///< while capturing: unordered, a max-heap on key once full; finish() sorts
};

/// "camera", "bounceB" or "shadowB".
std::string capture_kind_name(bool shadow, uint32_t bounce);

class RayCapture {
 public:
  /// limit: rays kept per kind (>= 1).
  RayCapture(uint64_t limit, uint32_t seed);

  /// Adds rays of one kind; thread-safe. Sets each ray's key.
  void add(bool shadow, uint32_t bounce, std::vector<CapturedRay>& rays);

  /// The kinds, each sorted by (pixel, sample), keyed by name. Call once capturing is over.
  std::map<std::string, CapturedKind> finish();

  uint64_t limit() const { return limit_; }
  uint32_t seed() const { return seed_; }

 private:
  uint64_t limit_;
  uint32_t seed_;
  std::mutex mutex_;
  std::map<std::string, CapturedKind> kinds_;
};

}  // namespace rs
