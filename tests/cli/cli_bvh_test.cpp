// `render --bvh object|spatial`: the tree changes the speed, not the hits, so the two builds
// render the same image bit for bit in every mode and with either triangle test.
#include <gtest/gtest.h>
#include <cstring>
#include <nlohmann/json.hpp>
#include "cli/cli_run.h"
#include "image/exr_io.h"
#include "simd/isa.h"

namespace rs::test {
namespace {

Film render_with(const TempDir& dir, const std::string& mode, const std::string& triangle, const std::string& bvh) {
  const std::string name = mode + "-" + triangle + "-" + bvh;
  const std::vector<std::string> args = {"render", "builtin:default", "--res", "40x28", "--spp", "2", "--max-depth", "4",
                                         "--mode", mode, "--triangle", triangle, "--bvh", bvh, "-q", "--stats",
                                         dir.path(name + ".json"), "-o", dir.path(name + ".exr")};
  const RunResult r = run_cli(args);
  EXPECT_EQ(r.code, 0) << describe(args, r);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.path(name + ".json"))).at("bvh"), bvh);
  return read_exr(dir.path(name + ".exr"));
}

TEST(CliBvh, SpatialSplitsRenderTheSameImage) {
  TempDir dir;
  // the scene's spatial-split tree is another tree: some triangles are referenced twice
  const RunResult info = run_cli({"info", "builtin:default", "--bvh", "spatial", "--json"});
  ASSERT_EQ(info.code, 0) << info.err;
  const nlohmann::json j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j.at("bvh").at("build"), "spatial");
  EXPECT_GT(j.at("bvh").at("triangles_referenced").get<size_t>(), j.at("triangles").get<size_t>());
  std::vector<std::string> modes = {"single", "stream"};
  if (rs::active_isa() != rs::Isa::scalar) modes.push_back("packet");  // packets need SIMD (RS_FORCE_ISA=scalar)
  for (const std::string& mode : modes)
    for (const std::string triangle : {"watertight", "moller"}) {
      SCOPED_TRACE(mode + " " + triangle);
      const Film a = render_with(dir, mode, triangle, "object"), b = render_with(dir, mode, triangle, "spatial");
      ASSERT_EQ(a.rgb.size(), b.rgb.size());
      EXPECT_GT(a.mean(), 0.0);
      EXPECT_EQ(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)), 0);
    }
}

TEST(CliBvh, UnknownBuildIsAUsageError) {
  TempDir dir;
  expect_usage_error({"render", "builtin:cornell", "--bvh", "sbvh", "-o", dir.path("x.exr")}, {"--bvh"});
  expect_usage_error({"trace", "builtin:cornell", "--rays", dir.path("none.rays"), "--bvh", "median", "-o",
                      dir.path("x.hits")},
                     {"--bvh"});
  EXPECT_FALSE(std::filesystem::exists(dir.path("x.exr")));
}

}  // namespace
}  // namespace rs::test
