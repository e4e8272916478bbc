// Full oracle sets for the traversal kernels (CTest label full; minutes on 2 cores): every
// shared scene and the builtins, >= 1M rays per set (RS_ORACLE_RAYS overrides), and 10M rays
// through closed meshes (RS_LEAK_RAYS overrides). Same checks as tests/traverse/oracle_test.cpp.
#include <gtest/gtest.h>
#include <cstdlib>
#include <filesystem>
#include "scenes/load_scene.h"
#include "traverse/oracle_suite.h"

namespace rs {
namespace {

size_t env_size(const char* name, size_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? size_t(std::stoull(v)) : fallback;
}

const size_t full_rays = env_size("RS_ORACLE_RAYS", size_t(1) << 20);

class SharedSceneVsEmbree : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedSceneVsEmbree, AgreesOnAllRaySets) {
  const std::string spec = GetParam();
  if (spec.rfind("builtin:", 0) != 0 && !std::filesystem::exists(spec)) GTEST_SKIP() << spec << " not found";
  Scene s = load_scene(spec);
  test::run_oracle_suite(std::filesystem::path(spec).stem().string(), s.mesh, &s, s.camera, full_rays, 101);
}

std::vector<std::string> scene_specs() {
  std::vector<std::string> out = {"builtin:cornell", "builtin:default", "builtin:materials-100"};
  const std::string dir = RS_SCENES_DIR;
  for (const char* n : {"breakfast-room", "cornell-box", "cylinder-engine", "living-room-grey-white", "macross-city-diorama",
                        "modern-hall", "sponza-dabrovic", "stanford-bunny", "stanford-dragon", "wooden-staircase"})
    out.push_back(dir + "/" + n + "/" + n + ".glb");
  return out;
}

INSTANTIATE_TEST_SUITE_P(Scenes, SharedSceneVsEmbree, ::testing::ValuesIn(scene_specs()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = std::filesystem::path(i.param).stem().string();
                           if (i.param.rfind("builtin:", 0) == 0) n = "builtin_" + i.param.substr(8);
                           for (char& c : n)
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// Spatial-split trees (`--bvh spatial`) on the scenes where they split the most references.
TEST(SpatialSplitTreesVsEmbree, AgreeOnAllRaySets) {
  for (const char* n : {"sponza-dabrovic", "cylinder-engine", "macross-city-diorama"}) {
    const std::string spec = std::string(RS_SCENES_DIR) + "/" + n + "/" + n + ".glb";
    if (!std::filesystem::exists(spec)) GTEST_SKIP() << spec << " not found";
    Scene s = load_scene(spec);
    test::run_oracle_suite(std::string(n) + "-sbvh", s.mesh, &s, s.camera, full_rays, 104, 1e-3, true,
                           test::kernel_variants(), /*closed=*/false, /*spatial=*/true);
  }
}

TEST(ClosedMeshVsEmbree, GeneratedMeshesAgreeOnAllRaySets) {
  const TriangleMesh sphere = test::closed_sphere(256, 128);
  test::run_oracle_suite("sphere", sphere, nullptr, test::bounds_camera(test::mesh_bounds(sphere)), full_rays, 102, 0.0, true,
                         test::kernel_variants(), /*closed=*/true);
  const TriangleMesh box = test::closed_box(16, {-1, -2, -0.5f}, {2, 1, 0.5f});
  test::run_oracle_suite("box", box, nullptr, test::bounds_camera(test::mesh_bounds(box)), full_rays, 103, 0.0, true,
                         test::kernel_variants(), /*closed=*/true);
}

TEST(ClosedMeshVsEmbree, TenMillionRaysNeverLeak) {
  const size_t n = env_size("RS_LEAK_RAYS", 10'000'000);
  EXPECT_EQ(test::count_leaks("sphere", test::closed_sphere(512, 256), Bbox3{{-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}}, n, 31), 0u);
  EXPECT_EQ(test::count_leaks("box", test::closed_box(32, {0, 0, 0}, {1, 1, 1}), Bbox3{{0.001f, 0.001f, 0.001f}, {0.999f, 0.999f, 0.999f}},
                              n, 32), 0u);
}

}  // namespace
}  // namespace rs
