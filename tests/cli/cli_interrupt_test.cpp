// SIGINT / SIGTERM during a render and --time-limit: the image of the samples reached is
// written (spp in the header), exit code 130; a second signal quits at once.
#include <gtest/gtest.h>
#include <chrono>
#include <cmath>
#include "cli/cli_run.h"
#include "image/exr_io.h"

namespace rs::test {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Small frames and an unreachable spp: passes are short, so a signal is acted on quickly.
std::vector<std::string> endless(const std::string& out, const std::string& res = "24x16") {
  return {"render", "builtin:cornell", "--res", res, "--spp", "1000000", "--threads", "2", "-q", "-o", out};
}

/// Starts an endless render, sends sig after `after` seconds; returns the exit code. Retries
/// with a longer wait when the signal came before the handler was installed or the first
/// samples were done (a slow, loaded machine).
int interrupt_render(const std::string& out, int sig, std::string* err) {
  for (double after : {0.5, 2.0, 6.0}) {
    Child c(endless(out));
    std::this_thread::sleep_for(std::chrono::duration<double>(after));
    c.signal(sig);
    const int code = c.wait(60);
    *err = c.err();
    if (!c.killed() && err->find("before the first samples") == std::string::npos) return code;
  }
  return -1;
}

void expect_interrupted_image(int sig) {
  TempDir dir;
  const std::string out = dir.path("int.exr");
  std::string err;
  const int code = interrupt_render(out, sig, &err);
  EXPECT_EQ(code, 130) << err;
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
  ASSERT_TRUE(std::filesystem::exists(out)) << err;
  ExrMetadata meta;
  const Film f = read_exr(out, &meta);
  const int spp = int(meta.numbers["spp"]);
  EXPECT_GT(spp, 0);
  EXPECT_LT(spp, 1000000);
  EXPECT_EQ(meta.numbers["spp_requested"], 1000000);
  EXPECT_EQ(meta.numbers["sample_end"], spp);
  EXPECT_EQ(meta.numbers["interrupted"], 1);
  // No stray temporary next to the output.
  EXPECT_EQ(list_dir(dir.path("")), std::vector<std::string>{"int.exr"});
  // The image is that of the spp reached: a fresh render of that many samples agrees.
  const RunResult r = run_cli({"render", "builtin:cornell", "--res", "24x16", "--spp", std::to_string(spp), "-q",
                               "-o", dir.path("ref.exr")});
  ASSERT_EQ(r.code, 0) << r.err;
  const Film ref = read_exr(dir.path("ref.exr"));
  ASSERT_EQ(ref.rgb.size(), f.rgb.size());
  for (size_t i = 0; i < f.rgb.size(); ++i)
    ASSERT_NEAR(f.rgb[i], ref.rgb[i], 1e-5 * std::max(1.0f, std::fabs(ref.rgb[i]))) << i;
}

TEST(CliInterrupt, SigintWritesTheSamplesReachedAndExits130) { expect_interrupted_image(SIGINT); }

TEST(CliInterrupt, SigtermBehavesLikeSigint) { expect_interrupted_image(SIGTERM); }

TEST(CliInterrupt, SecondSigintExitsAtOnce) {
  TempDir dir;
  const std::string out = dir.path("never.exr");
  // One thread and a large frame: a pass takes seconds, so the first signal alone would wait.
  Child c({"render", "builtin:cornell", "--res", "1024x1024", "--spp", "1000000", "--threads", "1", "-q", "-o", out});
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  c.signal(SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(c.running()) << "the first SIGINT must not end the render at once";
  const auto t = Clock::now();
  c.signal(SIGINT);
  EXPECT_EQ(c.wait(30), 130) << c.err();
  EXPECT_FALSE(c.killed()) << "ended by the handler's _exit, not by the default action";
  EXPECT_LT(seconds_since(t), 1.0);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliTimeLimit, RendersUntilTheLimitThenWrites) {
  TempDir dir;
  const std::string out = dir.path("timed.exr");
  const auto t = Clock::now();
  const RunResult r =
      run_cli({"render", "builtin:cornell", "--res", "24x16", "--threads", "2", "--time-limit", "0.4", "-q", "-o", out});
  const double wall = seconds_since(t);
  ASSERT_EQ(r.code, 0) << r.err;
  ExrMetadata meta;
  read_exr(out, &meta);
  EXPECT_GE(meta.numbers["render_seconds"], 0.4);
  EXPECT_LT(wall, 10.0);
  EXPECT_GT(meta.numbers["spp"], 0);
  EXPECT_LT(meta.numbers["spp"], 1 << 20);  // no --spp: unbounded up to the limit
  EXPECT_EQ(meta.numbers["interrupted"], 0);
  // With --spp the budget ends the render first.
  const RunResult r2 = run_cli({"render", "builtin:cornell", "--res", "8x8", "--spp", "3", "--time-limit", "30", "-q",
                                "-o", out});
  ASSERT_EQ(r2.code, 0) << r2.err;
  read_exr(out, &meta);
  EXPECT_EQ(meta.numbers["spp"], 3);
  EXPECT_LT(meta.numbers["render_seconds"], 30);
}

}  // namespace
}  // namespace rs::test
