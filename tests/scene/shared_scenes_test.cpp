// Acceptance: every OBJ and GLB in the shared scene set loads with the triangle and material
// counts of its meta.json (materials = distinct materials used by triangles).
#include <gtest/gtest.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include "scene/load_scene.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

TEST(SharedScenes, CountsMatchMetaJson) {
  const fs::path root = RS_SCENES_DIR;
  if (!fs::is_directory(root)) GTEST_SKIP() << "no shared scenes at " << root;
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(root))
    if (e.is_directory() && fs::exists(e.path() / "meta.json")) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  ASSERT_FALSE(folders.empty());
  size_t files = 0;
  for (const fs::path& dir : folders) {
    std::ifstream in(dir / "meta.json");
    const nlohmann::json meta = nlohmann::json::parse(in);
    const size_t triangles = meta.at("triangles").get<size_t>();
    const size_t materials = meta.at("materials").get<size_t>();
    for (const char* ext : {".obj", ".glb"}) {
      const fs::path file = dir / (dir.filename().string() + ext);
      if (!fs::exists(file)) continue;  // stanford-dragon ships only the GLB
      SCOPED_TRACE(file.string());
      Scene s = load_scene(file.string());
      EXPECT_EQ(s.mesh.triangle_count(), triangles);
      EXPECT_EQ(s.used_material_count(), materials);
      for (const std::string& w : s.warnings) ADD_FAILURE() << "unexpected warning: " << w;
      ++files;
    }
  }
  EXPECT_GE(files, 2 * folders.size() - 1);
}

}  // namespace
}  // namespace rs
