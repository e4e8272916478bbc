// `render --region / --sample-range` + `merge`: crops merge to the single-run image bit for
// bit, sample slices within float rounding, and parts of different frames are refused.
#include <gtest/gtest.h>
#include <cmath>
#include <cstring>
#include "cli/cli_run.h"
#include "image/exr_io.h"

namespace rs::test {
namespace {

const std::vector<std::string> frame = {"builtin:cornell", "--res", "40x28", "--max-depth", "4", "-q"};

std::string render_part(const TempDir& dir, const std::string& name, std::vector<std::string> extra) {
  std::vector<std::string> args = {"render"};
  args.insert(args.end(), frame.begin(), frame.end());
  args.insert(args.end(), extra.begin(), extra.end());
  args.push_back("-o");
  args.push_back(dir.path(name));
  const RunResult r = run_cli(args);
  EXPECT_EQ(r.code, 0) << describe(args, r);
  return dir.path(name);
}

RunResult merge(const std::string& out, const std::vector<std::string>& parts) {
  std::vector<std::string> args = {"merge", out, "-q"};
  args.insert(args.end(), parts.begin(), parts.end());
  return run_cli(args);
}

TEST(CliMerge, FourRegionsEqualTheSingleRunBitForBit) {
  TempDir dir;
  const std::string full = render_part(dir, "full.exr", {"--spp", "6"});
  // Uneven crops that do not line up with the renderer's tiles.
  const std::vector<std::string> parts = {
      render_part(dir, "a.exr", {"--spp", "6", "--region", "0,0,17,11"}),
      render_part(dir, "b.exr", {"--spp", "6", "--region", "17,0,40,11"}),
      render_part(dir, "c.exr", {"--spp", "6", "--region", "0,11,17,28"}),
      render_part(dir, "d.exr", {"--spp", "6", "--region", "17,11,40,28"})};
  const RunResult r = merge(dir.path("merged.exr"), {parts[2], parts[0], parts[3], parts[1]});
  ASSERT_EQ(r.code, 0) << r.err;
  ExrMetadata meta;
  ExrWindow win;
  const Film a = read_exr(full), b = read_exr(dir.path("merged.exr"), &meta, &win);
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_EQ(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)), 0);
  EXPECT_EQ(win.x0, 0);
  EXPECT_EQ(win.full_width, 40);
  EXPECT_EQ(meta.numbers["spp"], 6);
  EXPECT_EQ(meta.numbers["merged_parts"], 4);
  EXPECT_EQ(meta.numbers.count("nonuniform"), 0u);
  EXPECT_GT(a.mean(), 0.0);
}

TEST(CliMerge, FourSampleSlicesEqualTheSingleRunWithinRounding) {
  TempDir dir;
  const std::string full = render_part(dir, "full.exr", {"--spp", "20"});
  const std::vector<std::string> parts = {render_part(dir, "s0.exr", {"--sample-range", "0,3"}),
                                          render_part(dir, "s1.exr", {"--sample-range", "3,10"}),
                                          render_part(dir, "s2.exr", {"--sample-range", "10,16"}),
                                          render_part(dir, "s3.exr", {"--sample-range", "16,20"})};
  const RunResult r = merge(dir.path("merged.exr"), parts);
  ASSERT_EQ(r.code, 0) << r.err;
  ExrMetadata meta;
  const Film a = read_exr(full), b = read_exr(dir.path("merged.exr"), &meta);
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  size_t bad = 0;
  double worst = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const double x = a.rgb[i], y = b.rgb[i];
    const double rel = std::fabs(x - y) / std::max({std::fabs(x), std::fabs(y), 1e-30});
    worst = std::max(worst, rel);
    bad += rel > 1e-6;
  }
  EXPECT_EQ(bad, 0u) << "worst relative difference " << worst;
  EXPECT_EQ(meta.numbers["spp"], 20);
  EXPECT_EQ(meta.numbers["sample_begin"], 0);
  EXPECT_EQ(meta.numbers["sample_end"], 20);
  // The merged slices differ from any one slice (they hold different samples).
  const Film s0 = read_exr(parts[0]);
  EXPECT_NE(std::memcmp(s0.rgb.data(), b.rgb.data(), b.rgb.size() * sizeof(float)), 0);
}

TEST(CliMerge, RegionsTimesSlicesAndMergedPartsMergeAgain) {
  TempDir dir;
  const std::string full = render_part(dir, "full.exr", {"--spp", "8"});
  const std::string l0 = render_part(dir, "l0.exr", {"--region", "0,0,20,28", "--sample-range", "0,5"});
  const std::string l1 = render_part(dir, "l1.exr", {"--region", "0,0,20,28", "--sample-range", "5,8"});
  const std::string r0 = render_part(dir, "r0.exr", {"--region", "20,0,40,28", "--sample-range", "0,8"});
  ASSERT_EQ(merge(dir.path("left.exr"), {l0, l1}).code, 0);
  const RunResult r = merge(dir.path("all.exr"), {dir.path("left.exr"), r0});
  ASSERT_EQ(r.code, 0) << r.err;
  const Film a = read_exr(full), b = read_exr(dir.path("all.exr"));
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  for (size_t i = 0; i < a.rgb.size(); ++i)
    ASSERT_NEAR(a.rgb[i], b.rgb[i], 1e-6 * std::max(std::fabs(a.rgb[i]), 1e-30f)) << i;
}

TEST(CliMerge, RefusesPartsThatDoNotBelongTogether) {
  TempDir dir;
  const std::string base = render_part(dir, "base.exr", {"--sample-range", "0,2"});
  const std::string seed = render_part(dir, "seed.exr", {"--sample-range", "2,4", "--seed", "7"});
  const std::string over = render_part(dir, "over.exr", {"--sample-range", "1,3"});
  const std::string crop_over = render_part(dir, "crop.exr", {"--sample-range", "1,2", "--region", "30,20,40,28"});
  const std::string crop_ok = render_part(dir, "crop_ok.exr", {"--sample-range", "2,3", "--region", "30,20,40,28"});
  std::vector<std::string> args = {"render", "builtin:cornell", "--res", "40x30", "--max-depth", "4", "-q",
                                   "--sample-range", "2,4", "-o", dir.path("res.exr")};
  ASSERT_EQ(run_cli(args).code, 0);
  args = {"render", "builtin:cornell", "--res", "40x28", "--max-depth", "5", "-q", "--sample-range", "2,4", "-o",
          dir.path("depth.exr")};
  ASSERT_EQ(run_cli(args).code, 0);
  // An OBJ scene: the hash covers the file's bytes, not its name.
  const std::string quad = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n";
  write_file(dir.path("quad.obj"), quad);
  write_file(dir.path("same.obj"), quad);
  write_file(dir.path("moved.obj"), "v -1 -1 0\nv 1 -1 0\nv 1 1 0.5\nv -1 1 0\nf 1 2 3 4\n");
  for (const char* name : {"quad", "same", "moved"}) {
    args = {"render", dir.path(std::string(name) + ".obj"), "--res", "40x28", "-q", "--sample-range",
            std::string(name) == "quad" ? "0,2" : "2,4", "-o", dir.path(std::string(name) + ".exr")};
    ASSERT_EQ(run_cli(args).code, 0) << name;
  }
  write_exr(dir.path("foreign.exr"), Film(40, 28));

  std::string out = dir.path("out.exr");
  auto refused = [&](const std::vector<std::string>& parts, const std::vector<std::string>& fragments) {
    std::vector<std::string> a = {"merge", out};
    a.insert(a.end(), parts.begin(), parts.end());
    expect_usage_error(a, fragments);
    EXPECT_FALSE(std::filesystem::exists(out));
  };
  refused({base, seed}, {"seed.exr", "scene hash"});
  refused({base, dir.path("depth.exr")}, {"depth.exr", "scene hash"});
  refused({base, dir.path("quad.exr")}, {"quad.exr", "scene hash"});
  refused({dir.path("quad.exr"), dir.path("moved.exr")}, {"moved.exr", "scene hash"});
  EXPECT_EQ(merge(dir.path("quads.exr"), {dir.path("quad.exr"), dir.path("same.exr")}).code, 0);
  refused({base, dir.path("res.exr")}, {"res.exr", "resolution", "40x30"});
  refused({base, over}, {"over.exr", "overlaps", "[1, 2)"});
  refused({base, crop_over}, {"crop.exr", "overlaps"});
  refused({base, base}, {"overlaps"});
  refused({base, dir.path("foreign.exr")}, {"foreign.exr", "not a raystream render part"});
  refused({base, dir.path("missing.exr")}, {"missing.exr"});
  // Same pixels, other samples: fine (that crop then holds more samples; merge warns).
  const RunResult r = merge(out, {base, crop_ok});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("2 to 3 spp"), std::string::npos) << r.err;
  ExrMetadata meta;
  read_exr(out, &meta);
  EXPECT_EQ(meta.numbers["nonuniform"], 1);
  const std::string merged = out;
  out = dir.path("out2.exr");
  refused({merged, over}, {"different sample sets"});
}

}  // namespace
}  // namespace rs::test
