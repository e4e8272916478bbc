// The laboratory's commands end to end through the built binary: render --capture-rays, trace
// --counters, heatmap (the same bytes twice) and compare-kernels (exit 0, one CSV row per kernel
// and set), and their one-line errors.
#include <gtest/gtest.h>
#include <unistd.h>
#include <filesystem>
#include <nlohmann/json.hpp>
#include "cli/cli_run.h"
#include "simd/isa.h"

namespace rs {
namespace {

namespace fs = std::filesystem;
using test::run_cli;

struct Workdir {
  fs::path dir = fs::temp_directory_path() / ("rs_lab_cli_" + std::to_string(::getpid()));
  Workdir() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Workdir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string operator/(const std::string& f) const { return (dir / f).string(); }
};

TEST(LabCli, CaptureCountHeatmapCompare) {
  const Workdir w;
  const std::string cap = w / "cap";
  const std::vector<std::string> render = {"render", "builtin:default", "--res", "32x18", "--spp", "2", "--capture-rays", cap, "-q"};
  const test::RunResult r = run_cli(render);
  ASSERT_EQ(r.code, 0) << test::describe(render, r);
  const nlohmann::json info = nlohmann::json::parse(test::slurp(cap + "/capture.json"));
  EXPECT_EQ(info["kernel"], active_isa() == Isa::scalar ? "single" : "orst");  // the default: auto
  EXPECT_EQ(info["width"], 32);
  ASSERT_GE(info["files"].size(), 3u);
  EXPECT_EQ(info["files"][0]["name"], "camera");
  EXPECT_EQ(info["files"][0]["count"], 32 * 18 * 2);

  const std::vector<std::string> trace = {"trace", "builtin:default", "--rays", cap + "/bounce1.rays", "--kernel", "single",
                                          "-o", w / "b1.hits", "--counters", w / "b1.json"};
  ASSERT_EQ(run_cli(trace).code, 0);
  EXPECT_EQ(test::slurp(w / "b1.hits"), test::slurp(cap + "/bounce1.hits")) << "the render's kernel replays exactly";
  const nlohmann::json c = nlohmann::json::parse(test::slurp(w / "b1.json"));
  EXPECT_EQ(c["rays"], info["files"][1]["count"]);
  EXPECT_GE(c["nodes"]["mean"].get<double>(), 1.0);
  EXPECT_LE(c["nodes"]["p50"].get<int>(), c["nodes"]["p90"].get<int>());
  EXPECT_LE(c["nodes"]["p99"].get<int>(), c["nodes"]["max"].get<int>());
  uint64_t hist = 0;
  for (const auto& n : c["histograms"]["tris"]["counts"]) hist += n.get<uint64_t>();
  EXPECT_EQ(hist, c["rays"].get<uint64_t>());

  std::string png[2];
  for (int i = 0; i < 2; ++i) {
    const std::string out = w / (std::string("h") + std::to_string(i) + ".png");
    const std::vector<std::string> heat = {"heatmap", "builtin:default", "--capture", cap, "--kind", "bounce1", "-o", out,
                                           "--threads", std::to_string(i + 1)};
    ASSERT_EQ(run_cli(heat).code, 0);
    png[i] = test::slurp(out);
  }
  ASSERT_GT(png[0].size(), 8u);
  EXPECT_EQ(png[0].substr(1, 3), "PNG");
  EXPECT_EQ(png[0], png[1]) << "heatmaps are deterministic";

  const std::vector<std::string> cmp = {"compare-kernels", "builtin:default", "--rays", cap, "--repeat", "1", "--csv", w / "c.csv"};
  const test::RunResult rc = run_cli(cmp);
  EXPECT_EQ(rc.code, 0) << test::describe(cmp, rc);
  EXPECT_NE(rc.out.find("disagreements: 0"), std::string::npos) << rc.out;
  EXPECT_GT(test::line_count(test::slurp(w / "c.csv")), info["files"].size());

  test::expect_usage_error({"heatmap", "builtin:default", "--capture", cap, "--kind", "bounce99", "-o", w / "x.png"},
                           {"bounce99"});
  test::expect_usage_error({"compare-kernels", "builtin:default", "--rays", w / "nothing"}, {"nothing"});
  test::expect_usage_error({"render", "builtin:default", "--capture-rays", w / "b1.hits", "-q"}, {"not a folder"});
}

}  // namespace
}  // namespace rs
