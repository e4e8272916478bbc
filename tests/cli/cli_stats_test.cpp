// `render --stats` and `info --json` as a user reads them: every documented field, totals that
// add up, and the tail-merge and tail-defer counters with and without --no-tail-merge and
// --no-tail-defer.
#include <gtest/gtest.h>
#include <cmath>
#include <nlohmann/json.hpp>
#include "cli/cli_run.h"
#include "simd/isa.h"

namespace rs::test {
namespace {

nlohmann::json render_stats(const TempDir& dir, const std::string& name, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"render", "builtin:materials-16", "--res", "32x32", "--spp", "8", "--threads", "2",
                                   "-q", "--stats", dir.path(name), "-o", dir.path(name + ".exr")};
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult r = run_cli(args);
  EXPECT_EQ(r.code, 0) << describe(args, r);
  return nlohmann::json::parse(slurp(dir.path(name)));
}

}  // namespace

TEST(CliStats, RenderStatsHoldEveryFieldAndAddUp) {
  TempDir dir;
  const nlohmann::json deferred = render_stats(dir, "deferred.json", {});
  const nlohmann::json merged = render_stats(dir, "merged.json", {"--no-tail-defer"});
  const nlohmann::json plain = render_stats(dir, "plain.json", {"--no-tail-merge", "--no-tail-defer"});
  for (const nlohmann::json* jp : {&deferred, &merged, &plain}) {
    const nlohmann::json& j = *jp;
    SCOPED_TRACE(j.dump());
    EXPECT_EQ(j.at("scene"), "builtin:materials-16");
    EXPECT_EQ(j.at("mode"), "stream");
    // the default traversal: ORST where the ISA has stream kernels (not under RS_FORCE_ISA=scalar)
    EXPECT_EQ(j.at("traversal"), rs::active_isa() == rs::Isa::scalar ? "single" : "orst");
    EXPECT_TRUE(j.at("simd_width") == 8 || j.at("simd_width") == 16);
    EXPECT_EQ(j.at("width"), 32);
    EXPECT_EQ(j.at("height"), 32);
    EXPECT_EQ(j.at("spp"), 8);
    EXPECT_EQ(j.at("threads"), 2);
    EXPECT_EQ(j.at("stream_size"), 8192);
    EXPECT_EQ(j.at("regenerate"), true);  // the default
    const double seconds = j.at("render_seconds");
    EXPECT_GT(seconds, 0.0);
    // CPU time of the render: at most its 2 threads for its wall time (plus clock granularity)
    const double cpu = j.at("render_cpu_seconds");
    EXPECT_GT(cpu, 0.0);
    EXPECT_LE(cpu, 2.0 * seconds + 0.01);
    const nlohmann::json& rays = j.at("rays");
    EXPECT_EQ(rays.at("camera"), 32 * 32 * 8);
    const uint64_t total = rays.at("total");
    EXPECT_EQ(total, uint64_t(rays.at("camera")) + uint64_t(rays.at("extension")) + uint64_t(rays.at("shadow")));
    EXPECT_NEAR(double(j.at("mrays_per_second")), double(total) / seconds * 1e-6, 1e-9 * double(total));
    const nlohmann::json& sh = j.at("shading");
    const uint64_t active = sh.at("lanes_active"), executed = sh.at("lanes_executed");
    EXPECT_GT(active, 0u);
    EXPECT_LE(active, executed);
    EXPECT_DOUBLE_EQ(double(sh.at("simd_utilization")), double(active) / double(executed));
    EXPECT_GE(uint64_t(sh.at("batches")), uint64_t(sh.at("merged_batches")));
    EXPECT_EQ(executed % uint64_t(j.at("simd_width")), 0u);
    double stage_sum = 0;
    for (const char* k :
         {"ray_generation", "intersection", "sorting", "shading", "shadow_intersection", "accumulation"}) {
      const double t = j.at("time_breakdown_seconds").at(k);
      EXPECT_GE(t, 0.0) << k;
      stage_sum += t;
    }
    EXPECT_GT(stage_sum, 0.0);
    // default ORST at 8K rays: stream buffers + ORST's scratch, 2.1-2.8 MB, within 3 MiB a thread
    EXPECT_LT(uint64_t(j.at("stream_bytes_per_thread")), 3u << 20);
    // A tile row (2 tiles) is one job: 32 x 16 pixels x 8 samples x RGB floats.
    EXPECT_EQ(uint64_t(j.at("sample_buffer_bytes_per_thread")), 32u * 16 * 8 * 3 * 4);
    EXPECT_EQ(j.at("samples_accumulated"), 32 * 32 * 8);
  }
  // The same paths shaded; merging and deferring only fill the SIMD calls better.
  for (const nlohmann::json* jp : {&deferred, &merged}) {
    EXPECT_EQ(jp->at("shading").at("lanes_active"), plain.at("shading").at("lanes_active"));
    EXPECT_EQ(jp->at("rays").at("total"), plain.at("rays").at("total"));
  }
  EXPECT_GT(uint64_t(deferred.at("shading").at("deferred_hits")), 0u);
  EXPECT_LT(uint64_t(deferred.at("shading").at("deferred_again")), uint64_t(deferred.at("shading").at("deferred_hits")));
  EXPECT_EQ(uint64_t(merged.at("shading").at("deferred_again")), 0u);
  EXPECT_EQ(uint64_t(merged.at("shading").at("deferred_hits")), 0u);
  EXPECT_EQ(uint64_t(plain.at("shading").at("deferred_hits")), 0u);
  EXPECT_LT(uint64_t(deferred.at("shading").at("lanes_executed")),
            uint64_t(merged.at("shading").at("lanes_executed")));
  EXPECT_GT(uint64_t(merged.at("shading").at("merged_batches")), 0u);
  EXPECT_EQ(uint64_t(plain.at("shading").at("merged_batches")), 0u);
  EXPECT_LT(uint64_t(merged.at("shading").at("lanes_executed")), uint64_t(plain.at("shading").at("lanes_executed")));
}

TEST(CliStats, InfoCountsShaderKinds) {
  const std::vector<std::string> args = {"info", "builtin:materials-16", "--json"};
  const RunResult r = run_cli(args);
  ASSERT_EQ(r.code, 0) << describe(args, r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // 16 materials cycle through 8 shader recipes; materials of one recipe differ in colours and
  // roughness (one kind) unless their patterns or octave counts differ.
  const int kinds = j.at("shader_kinds"), table = j.at("material_table");
  EXPECT_GE(kinds, 8);
  EXPECT_LT(kinds, table);
}

}  // namespace rs::test
