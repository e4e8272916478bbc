// Cancellation and the time limit act inside a pass: the pass in flight is dropped within a
// tile's work, and the image is exactly that of the passes completed before it.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <atomic>
#include "bvh/builder.h"
#include "integrator/render.h"
#include "scenes/load_scene.h"

namespace rs {
namespace {

RenderSettings cornell(int spp) {
  RenderSettings s;
  s.width = 64;
  s.height = 64;  // 16 tiles
  s.spp = spp;
  s.seed = 3;
  s.stream_size = 2048;  // the pass sizes below follow from it
  return s;
}

TEST(RenderCancel, StopsInsideTheSecondPassAndKeepsTheFirst) {
  const Scene scene = load_scene("builtin:cornell");
  const Bvh8 bvh = build_bvh8(scene.mesh);
  std::atomic<bool> cancel{false};
  const RenderSettings s = cornell(100000);
  const size_t tiles = 16;
  size_t calls = 0;
  RenderOutput out;
  tbb::task_arena arena(1);  // one tile at a time: the cancel point is exact
  arena.execute([&] {
    out = render(scene, bvh, s, [&](double, uint64_t) {
      // The first tile of the second pass is done: cancel the rest of that pass.
      if (++calls == tiles + 1) cancel = true;
    }, &cancel);
  });
  // First pass: two streams' worth of samples (2 x 2048 / 256 = 16 spp).
  EXPECT_EQ(out.stats.spp_done, 16);
  EXPECT_EQ(calls, tiles + 1) << "the tiles after the cancel must not be rendered";
  EXPECT_EQ(out.stats.samples_accumulated, uint64_t(64 * 64 * 16));
  // The image is that of a 16-spp render, bit for bit.
  RenderOutput ref;
  arena.execute([&] { ref = render(scene, bvh, cornell(16)); });
  ASSERT_EQ(ref.film.rgb.size(), out.film.rgb.size());
  for (size_t i = 0; i < ref.film.rgb.size(); ++i) ASSERT_EQ(ref.film.rgb[i], out.film.rgb[i]) << i;
}

TEST(RenderCancel, CancelBeforeTheFirstPassEndsStillGivesAFirstImage) {
  const Scene scene = load_scene("builtin:cornell");
  const Bvh8 bvh = build_bvh8(scene.mesh);
  const std::atomic<bool> cancel{true};
  const RenderOutput out = render(scene, bvh, cornell(100000), {}, &cancel);
  EXPECT_EQ(out.stats.spp_done, 16);
  EXPECT_EQ(out.stats.samples_accumulated, uint64_t(64 * 64 * 16));
}

TEST(RenderCancel, TimeLimitDropsThePassInFlight) {
  const Scene scene = load_scene("builtin:cornell");
  const Bvh8 bvh = build_bvh8(scene.mesh);
  RenderSettings s = cornell(100000);
  s.time_limit = 0.3;
  const RenderOutput out = render(scene, bvh, s);
  EXPECT_GE(out.stats.render_seconds, 0.3);
  // Whole passes only: 16, then 32 per pass.
  EXPECT_GE(out.stats.spp_done, 16);
  EXPECT_EQ((out.stats.spp_done - 16) % 32, 0) << out.stats.spp_done;
  EXPECT_EQ(out.stats.samples_accumulated, uint64_t(64 * 64) * uint64_t(out.stats.spp_done));
}

}  // namespace
}  // namespace rs
