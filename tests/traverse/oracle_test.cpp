// The unit subset of the Embree oracle: every kernel variant against rtcIntersect1 /
// rtcOccluded1 (robust) on generated closed meshes, a triangle soup, scaled copies and the
// small shared scenes; plus a closed-mesh leak check. The full sets: tests/oracle (label full).
#include <gtest/gtest.h>
#include <filesystem>
#include "scenes/load_scene.h"
#include "traverse/oracle_suite.h"

namespace rs {
namespace {

constexpr size_t unit_rays = 4096;  // per set; the full suite uses >= 1M

// The stream kernels (drst, orst) are checked on these meshes by stream_oracle_test.cpp (at
// every stream size); here only where that file has no counterpart, to keep CI (and ASan) fast.
std::vector<test::KernelVariant> no_stream() { return test::kernel_variants(true, false); }

TriangleMesh scaled(TriangleMesh m, float s, Vec3 offset) {
  for (Vec3& p : m.positions) p = p * s + offset;
  return m;
}

TEST(TraverseVsEmbree, ClosedSphere) {
  const TriangleMesh m = test::closed_sphere(48, 24);
  test::run_oracle_suite("sphere", m, nullptr, test::bounds_camera(test::mesh_bounds(m)), unit_rays, 11, 0.0, true, no_stream(),
                         /*closed=*/true);
}

TEST(TraverseVsEmbree, ClosedBox) {
  const TriangleMesh m = test::closed_box(4, {-1, -2, -0.5f}, {2, 1, 0.5f});
  test::run_oracle_suite("box", m, nullptr, test::bounds_camera(test::mesh_bounds(m)), unit_rays, 12, 0.0, true, no_stream(),
                         /*closed=*/true);
}

TEST(TraverseVsEmbree, HugeAndTinyCoordinates) {
  const TriangleMesh base = test::closed_sphere(32, 16);
  for (auto [s, o] : {std::pair{1e5f, Vec3{3e5f, -1e5f, 2e5f}}, std::pair{1e-5f, Vec3{1e-5f, 2e-5f, -1e-5f}}}) {
    const TriangleMesh m = scaled(base, s, o);
    test::run_oracle_suite(s > 1 ? "sphere-huge" : "sphere-tiny", m, nullptr, test::bounds_camera(test::mesh_bounds(m)),
                           unit_rays / 4, 13, 0.0, true, test::kernel_variants(), /*closed=*/true);
  }
}

TEST(TraverseVsEmbree, SharedCornellBox) {
  const std::string path = std::string(RS_SCENES_DIR) + "/cornell-box/cornell-box.glb";
  if (!std::filesystem::exists(RS_SCENES_DIR)) GTEST_SKIP() << "no shared scenes at " << RS_SCENES_DIR;
  Scene s = load_scene(path);
  test::run_oracle_suite("cornell-box.glb", s.mesh, &s, s.camera, unit_rays, 14, 1e-3, true, no_stream());
}

// Spatial splits clip triangles into several leaves' boxes: every kernel must still find each
// hit (closed: no watertight variant may tie) and agree with Embree on a scene where they split
// many references (sponza-dabrovic: +25 % references).
TEST(TraverseVsEmbree, SpatialSplitTrees) {
  for (const auto& [name, m] : {std::pair{"sphere-sbvh", test::closed_sphere(48, 24)},
                                 std::pair{"box-sbvh", test::closed_box(4, {-1, -2, -0.5f}, {2, 1, 0.5f})}})
    test::run_oracle_suite(name, m, nullptr, test::bounds_camera(test::mesh_bounds(m)), unit_rays, 15, 0.0, true,
                           test::kernel_variants(), /*closed=*/true, /*spatial=*/true);
  const std::string path = std::string(RS_SCENES_DIR) + "/sponza-dabrovic/sponza-dabrovic.glb";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no shared scene " << path;
  Scene s = load_scene(path);
  test::run_oracle_suite("sponza-sbvh", s.mesh, &s, s.camera, unit_rays, 16, 1e-3, true, test::kernel_variants(),
                         /*closed=*/false, /*spatial=*/true);
}

TEST(TraverseVsEmbree, LeavesNoRayThroughClosedMeshes) {
  EXPECT_EQ(test::count_leaks("sphere", test::closed_sphere(96, 48), Bbox3{{-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}},
                              20000, 21), 0u);
  EXPECT_EQ(test::count_leaks("box", test::closed_box(8, {0, 0, 0}, {1, 1, 1}), Bbox3{{0.01f, 0.01f, 0.01f}, {0.99f, 0.99f, 0.99f}},
                              20000, 22), 0u);
}

}  // namespace
}  // namespace rs
