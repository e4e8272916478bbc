// CLI argument errors and bad inputs at the command line: exit code 2 and one line on stderr
// naming the problem; render writes exactly the outputs it was asked for.
#include <gtest/gtest.h>
#include "cli/cli_run.h"
#include "image/exr_io.h"

namespace rs::test {
namespace {

const std::vector<std::string> small = {"render", "builtin:cornell", "--res", "24x16", "--spp", "2", "-q"};

std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

TEST(CliArgs, UnknownFlagsAndSubcommandsExit2) {
  expect_usage_error({}, {"subcommand"});
  expect_usage_error({"paint"});
  expect_usage_error(with(small, {"--bogus"}), {"--bogus"});
  expect_usage_error({"info", "builtin:cornell", "--frobnicate"}, {"--frobnicate"});
  expect_usage_error({"merge", "out.exr"}, {"parts"});
}

TEST(CliArgs, BadValuesExit2) {
  TempDir dir;
  const std::string o = dir.path("x.exr");
  expect_usage_error(with(small, {"-o", o, "--spp", "0"}), {"--spp"});
  expect_usage_error(with(small, {"-o", o, "--spp", "many"}), {"--spp"});
  expect_usage_error(with(small, {"-o", o, "--res", "0x10"}), {"--res"});
  expect_usage_error(with(small, {"-o", o, "--res", "20000x10"}), {"--res"});
  expect_usage_error(with(small, {"-o", o, "--res", "64"}), {"--res"});
  expect_usage_error(with(small, {"-o", o, "--mode", "fast"}), {"--mode"});
  expect_usage_error(with(small, {"-o", o, "--camera", "1,2,3"}), {"--camera"});
  expect_usage_error(with(small, {"-o", o, "--region", "1,2,3"}), {"--region"});
  expect_usage_error(with(small, {"-o", o, "--region", "0,0,a,4"}), {"--region"});
  expect_usage_error(with(small, {"-o", o, "--region", "8,8,4,12"}), {"--region", "x0 < x1"});
  expect_usage_error(with(small, {"-o", o, "--region", "0,0,25,16"}), {"--region", "24x16"});
  expect_usage_error(with(small, {"-o", o, "--region", "-1,0,4,4"}), {"--region"});
  expect_usage_error({"render", "builtin:cornell", "-o", o, "--sample-range", "4,4"}, {"--sample-range"});
  expect_usage_error({"render", "builtin:cornell", "-o", o, "--sample-range", "4"}, {"--sample-range"});
  expect_usage_error(with(small, {"-o", o, "--sample-range", "0,4"}), {"--sample-range", "--spp"});
  expect_usage_error(with(small, {"-o", o, "--time-limit", "-1"}), {"--time-limit"});
  expect_usage_error(with(small, {"-o", o, "--time-limit", "soon"}), {"--time-limit"});
  expect_usage_error(small, {"no output"});
  EXPECT_FALSE(std::filesystem::exists(o));
}

TEST(CliArgs, HelpExitsZeroWithExamples) {
  for (const char* sub : {"render", "info", "merge"}) {
    const RunResult r = run_cli({sub, "--help"});
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Examples"), std::string::npos) << sub << ": " << r.out;
  }
}

TEST(CliBadInput, EachClassExits2WithOneLine) {
  TempDir dir;
  const std::string o = dir.path("x.exr");
  auto both = [&](const std::string& scene, const std::vector<std::string>& fragments) {
    expect_usage_error({"info", scene}, fragments);
    expect_usage_error({"render", scene, "--res", "8x8", "--spp", "1", "-q", "-o", o}, fragments);
  };
  both(dir.path("missing.glb"), {"missing.glb", "no such file"});
  write_file(dir.path("scene.ply"), "ply\n");
  both(dir.path("scene.ply"), {"scene.ply", "extension"});
  both(dir.path(""), {"directory"});

  GltfBuilder g;
  g.add_node({{"mesh", g.add_triangle_mesh()}});
  const std::vector<unsigned char> glb = g.glb_bytes();
  write_file(dir.path("truncated.glb"), glb.data(), glb.size() / 2);
  both(dir.path("truncated.glb"), {"truncated.glb"});
  write_file(dir.path("random.gltf"), "\x93\x11\xfe\x00garbage\x7f{{[", 14);
  both(dir.path("random.gltf"), {"random.gltf"});
  write_file(dir.path("json.gltf"), "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [");
  both(dir.path("json.gltf"), {"json.gltf"});
  write_file(dir.path("empty.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  both(dir.path("empty.obj"), {"empty.obj"});
  write_file(dir.path("badindex.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  both(dir.path("badindex.obj"), {"badindex.obj"});
  EXPECT_FALSE(std::filesystem::exists(o));
}

// A glTF accessor claiming 2^31 elements over a 36-byte buffer is refused from the declared
// sizes, before anything of that size is allocated.
TEST(CliBadInput, HugeDeclaredAccessorIsRefusedBeforeAllocating) {
  TempDir dir;
  GltfBuilder g;
  const int pos = g.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  g.doc["accessors"][size_t(pos)]["count"] = uint64_t(1) << 31;
  g.add_node({{"mesh", g.add_mesh(pos)}});
  g.write_gltf(dir, "huge.gltf");
  g.write_glb(dir, "huge.glb");
  for (const char* name : {"huge.gltf", "huge.glb"}) {
    const std::string p = dir.path(name);
    // Allocating 2^31 positions (24 GiB) would fail as out-of-memory (exit 3), not exit 2.
    expect_usage_error({"info", p}, {name, "2147483648"});
    expect_usage_error({"render", p, "--res", "8x8", "--spp", "1", "-q", "-o", dir.path("o.exr")}, {name, "2147483648"});
  }
}

TEST(CliResourceLimits, FramebufferAndBvhBeyondMemoryAreRefused) {
  TempDir dir;
  const std::string o = dir.path("x.exr");
  RunResult r = run_cli({"render", "builtin:cornell", "--res", "4096x4096", "-q", "-o", o}, "", {"RS_MAX_MEMORY=64M"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("4096x4096 framebuffer needs"), std::string::npos) << r.err;
  EXPECT_EQ(line_count(r.err), 1u) << r.err;
  // A region only needs its own pixels.
  r = run_cli({"render", "builtin:cornell", "--res", "4096x4096", "--region", "0,0,16,16", "--spp", "1", "-q", "-o", o},
              "", {"RS_MAX_MEMORY=64M"});
  EXPECT_EQ(r.code, 0) << r.err;
  r = run_cli({"render", "builtin:cornell", "--res", "4x4", "--spp", "1", "-q", "-o", o}, "", {"RS_MAX_MEMORY=2K"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("BVH of"), std::string::npos) << r.err;
  r = run_cli({"render", "builtin:cornell", "--res", "4x4", "-q", "-o", o}, "", {"RS_MAX_MEMORY=lots"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("RS_MAX_MEMORY"), std::string::npos) << r.err;
}

TEST(CliRender, WritesExactlyTheNamedOutputs) {
  TempDir dir;
  const RunResult r = run_cli(with(small, {"-o", "image.exr", "--png", "image.png"}), dir.path(""));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(list_dir(dir.path("")), (std::vector<std::string>{"image.exr", "image.png"}));
  const RunResult r2 = run_cli(with(small, {"-o", "only.png"}), dir.path(""));
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(list_dir(dir.path("")), (std::vector<std::string>{"image.exr", "image.png", "only.png"}));
}

TEST(CliRender, HeaderRecordsFrameRegionSamplesAndHash) {
  TempDir dir;
  const std::string o = dir.path("crop.exr");
  const RunResult r = run_cli({"render", "builtin:cornell", "--res", "24x16", "--region", "4,2,20,10", "--sample-range",
                               "3,5", "-q", "-o", o});
  ASSERT_EQ(r.code, 0) << r.err;
  ExrMetadata meta;
  ExrWindow win;
  const Film f = read_exr(o, &meta, &win);
  EXPECT_EQ(f.width, 16);
  EXPECT_EQ(f.height, 8);
  EXPECT_EQ(win.full_width, 24);
  EXPECT_EQ(win.full_height, 16);
  EXPECT_EQ(win.x0, 4);
  EXPECT_EQ(win.y0, 2);
  EXPECT_EQ(meta.numbers["spp"], 2);
  EXPECT_EQ(meta.numbers["sample_begin"], 3);
  EXPECT_EQ(meta.numbers["sample_end"], 5);
  EXPECT_EQ(meta.numbers["full_width"], 24);
  EXPECT_EQ(meta.numbers["region_x1"], 20);
  EXPECT_EQ(meta.numbers["interrupted"], 0);
  EXPECT_EQ(meta.strings["scene_hash"].size(), 16u);
}

}  // namespace
}  // namespace rs::test
