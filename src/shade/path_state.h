// SoA streams shared by the stream integrator and the shading kernels: the per-path state, the
// ray+hit stream that shade() reads, and the extension / shadow / finished streams it appends.
// Views are plain pointers (no ownership); PathBuffers etc. own 64-byte aligned storage.
#pragma once
#include <cstddef>
#include <cstdint>
#include "core/aligned.h"

namespace rs {

/// Slack every output stream needs beyond its last appended element: the AVX2 pack-store
/// writes all 8 lanes, so capacity must be >= (number of appends) + compress_slack.
constexpr size_t compress_slack = 16;

/// Per-path state, indexed by path slot. It stays in place across bounces: shade() reads it
/// through the ray's `path` field and updates it with scatters.
struct PathStateSoA {
  float* throughput[3];  ///< RGB path throughput (products of f*cos/pdf, Russian-roulette compensated)
  float* radiance[3];    ///< RGB radiance gathered so far; shade() adds MIS-weighted emission of hit lights
  uint32_t* pixel;       ///< pixel index (RNG key; also where the integrator splats)
  uint32_t* sample;      ///< sample index within the pixel (RNG key)
  uint32_t* bounce;      ///< scattering events so far: 0 at the camera ray's hit (RNG key)
  /// Solid-angle pdf of the BSDF sample that generated the current ray, for MIS on hitting a
  /// light. 0 = camera ray or delta lobe: emission is then added with weight 1.
  float* prev_pdf;
  /// For a constant environment: the pdf with which next-event estimation at the previous
  /// vertex would have sampled the current ray's direction (env_cosine_pdf), for MIS when the
  /// ray escapes; it depends on that vertex's normal, so the shading kernel stores it. Unused
  /// for maps, whose pdf the miss computes from the direction.
  float* env_pdf;
};

/// Rays with their closest hits (input of shade()), indexed by ray id. Directions need not be
/// normalised; t is in units of dir (Embree / shared/formats convention).
struct RayHitSoA {
  const float* org[3];
  const float* dir[3];
  const float* t;
  const float* u;         ///< barycentric of vertex 1
  const float* v;         ///< barycentric of vertex 2
  const uint32_t* prim;   ///< triangle, invalid_prim for a miss (misses are never shaded)
  const uint32_t* path;   ///< path slot in PathStateSoA
};

/// Output ray stream (extension rays): normalised dir, origin already offset off the surface,
/// so the integrator traces them with tnear = 0, tfar = inf. `count` grows with each append.
struct RayStreamOut {
  float* org[3];
  float* dir[3];
  uint32_t* path;
  size_t count = 0;
  size_t capacity = 0;  ///< including compress_slack
};

/// Output shadow rays: normalised dir, tfar = distance to the light point (shortened by a
/// relative epsilon), tnear = 0. If the ray is NOT occluded the integrator adds contrib to
/// radiance[path]. contrib already includes throughput, BSDF, light emission and MIS weight.
struct ShadowStreamOut {
  float* org[3];
  float* dir[3];
  float* tfar;
  float* contrib[3];
  uint32_t* path;
  size_t count = 0;
  size_t capacity = 0;  ///< including compress_slack
};

/// Path slots whose path ended in this call (absorbed, Russian roulette, max depth, invalid
/// sample). Their shadow rays of this bounce may still be pending: resolve the shadow stream
/// first, then splat radiance of the finished paths.
struct FinishedOut {
  uint32_t* path;
  size_t count = 0;
  size_t capacity = 0;  ///< including compress_slack
};

/// Output streams of a shade call; counts grow with appends, capacities must fit + slack.
struct ShadeOutputs {
  RayStreamOut ext;
  ShadowStreamOut shadow;
  FinishedOut finished;
};

/// Owning storage for n paths.
struct PathBuffers {
  aligned_vector<float> throughput[3], radiance[3], prev_pdf, env_pdf;
  aligned_vector<uint32_t> pixel, sample, bounce;
  void resize(size_t n);
  PathStateSoA view();
};

/// Owning storage for a ray+hit stream of n rays (the integrator fills rays, traversal the hits).
struct RayHitBuffers {
  aligned_vector<float> org[3], dir[3], t, u, v;
  aligned_vector<uint32_t> prim, path;
  void resize(size_t n);
  RayHitSoA view() const;
};

/// Owning storage for the three output streams, each for up to n appends (+ slack).
struct ShadeOutBuffers {
  aligned_vector<float> ext_org[3], ext_dir[3];
  aligned_vector<uint32_t> ext_path;
  aligned_vector<float> sh_org[3], sh_dir[3], sh_tfar, sh_contrib[3];
  aligned_vector<uint32_t> sh_path;
  aligned_vector<uint32_t> fin_path;
  ShadeOutputs out;  ///< views into the storage above, passed to shade()
  ShadeOutBuffers() = default;
  ShadeOutBuffers(ShadeOutBuffers&&) = default;  // vector moves keep their storage: views stay valid
  ShadeOutBuffers& operator=(ShadeOutBuffers&&) = default;
  ShadeOutBuffers(const ShadeOutBuffers&) = delete;  // a copy's views would point into the original
  ShadeOutBuffers& operator=(const ShadeOutBuffers&) = delete;
  /// Allocates for n appends per stream and sets counts to 0.
  void resize(size_t n);
  /// Sets all counts to 0 (keeps storage).
  void clear() { out.ext.count = out.shadow.count = out.finished.count = 0; }
};

}  // namespace rs
