// Single mode: the reference path tracer of the paper's "single-ray tracing with scalar shading".
// One path at a time, in a loop over its bounces: the closest hit (intersect1), the light it
// may hit, next-event estimation with one shadow ray (occluded1; traced after the next extension
// ray, which lets the shading work on either side of it overlap and sums the same), then BSDF
// sampling and Russian roulette, all with the scalar (W = 1) shaders. No stream, no sort: the
// estimator in its plainest form. It is the estimator of the SIMD shading kernel (shade.h) with
// the same random numbers per (pixel, sample, bounce, dimension), so every mode renders the same
// image up to float rounding (tests/integrator/render_test.cpp, SameImageAcrossModes).
#pragma once
#include <cstdint>
#include "bvh/bvh8.h"
#include "integrator/environment.h"
#include "integrator/job_tracer.h"
#include "integrator/ray_capture.h"
#include "scene/camera.h"
#include "shade/shade.h"
#include "shade/shading_data.h"
#include "traverse/traverse.h"

namespace rs {

/// --stats times every timed_path_interval-th path of a thread: a timer read (rdtsc) takes about
/// 23 ns on the Zen 5 machines here, and with four or five stage switches per bounce of about a
/// microsecond, timing every path would cost about a tenth of the render. The stage shares come
/// from the timed paths; a prime keeps them from lining up with tile rows or sample counts.
constexpr uint64_t timed_path_interval = 61;

class PathTracer final : public JobTracer {
 public:
  /// All references must outlive the tracer. frame_width: pixel index = y * frame_width + x.
  /// capture: where the traced rays go (--capture-rays), or null.
  PathTracer(const Bvh8& bvh, const ShadingData& shading, const Environment& env, const CameraFrame& camera,
             const ShadeConfig& cfg, int frame_width, RayCapture* capture = nullptr);

  void run(const TileJob& job, float* accum) override;

 private:
  /// Radiance of sample `sample` of pixel (x, y); Timed: charges its stages to the timers.
  template <bool Timed>
  Vec3 trace_path(int x, int y, uint32_t sample);

  const Bvh8& bvh_;
  SingleRayKernels kernels_;  ///< intersect1 / occluded1 of the active ISA
  const ShadingData& shading_;
  const Environment& env_;
  const CameraFrame& camera_;
  ShadeConfig cfg_;
  uint32_t frame_width_;
  uint64_t paths_ = 0;  ///< paths traced by this tracer (picks the timed ones)
  RayCapture* capture_;
  /// Capture: the job's rays by kind, [0] extension / camera rays by bounce, [1] shadow rays by
  /// bounce + 1 (as the tile tracer numbers them), handed to capture_ once per job.
  std::vector<std::vector<CapturedRay>> captured_[2];
};

}  // namespace rs
