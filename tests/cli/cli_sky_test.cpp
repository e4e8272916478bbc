// `render --sky R,G,B`: a uniform environment also where the scene has lights (what Embree's
// pathtracer --ambientlight gives, for the bench comparison), and its bad values.
#include <gtest/gtest.h>
#include "cli/cli_run.h"
#include "image/exr_io.h"

namespace rs::test {
namespace {

Film render_cornell(const TempDir& dir, const std::string& name, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"render", "builtin:cornell", "--res", "24x16", "--spp", "4", "-q", "-o",
                                   dir.path(name)};
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult r = run_cli(args);
  EXPECT_EQ(r.code, 0) << describe(args, r);
  return read_exr(dir.path(name));
}

TEST(CliSky, AddsAUniformEnvironmentToASceneWithLights) {
  TempDir dir;
  const Film plain = render_cornell(dir, "plain.exr", {});
  const Film black = render_cornell(dir, "black.exr", {"--sky", "0,0,0"});
  const Film white = render_cornell(dir, "white.exr", {"--sky", "1,1,1"});
  // A black sky is no light: the same image. The box is open toward the camera, so a white
  // sky adds light seen through the opening and reflected inside.
  EXPECT_EQ(black.rgb, plain.rgb);
  EXPECT_GT(white.mean(), plain.mean() + 0.05);
}

TEST(CliSky, BadValuesExit2) {
  TempDir dir;
  const std::string o = dir.path("x.exr");
  const std::vector<std::string> base = {"render", "builtin:cornell", "--res", "8x8", "--spp", "1", "-q", "-o", o};
  const auto with = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  expect_usage_error(with({"--sky", "1,1"}), {"--sky"});
  expect_usage_error(with({"--sky", "1,-1,1"}), {"--sky"});
  expect_usage_error(with({"--sky", "nan,1,1"}), {"--sky"});
  expect_usage_error(with({"--sky", "white"}), {"--sky"});
  expect_usage_error(with({"--sky", "1,1,1", "--env", dir.path("map.exr")}), {"--sky", "--env"});
  EXPECT_FALSE(std::filesystem::exists(o));
}

}  // namespace
}  // namespace rs::test
