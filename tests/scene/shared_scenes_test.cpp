// Acceptance: every OBJ and GLB in the shared scene set loads with the triangle and material
// counts of its meta.json (materials = distinct materials used by triangles). One test per
// file, so CTest can run them in parallel and a failure names the file.
#include <gtest/gtest.h>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include "scenes/load_scene.h"
#include "support/shared_scenes.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

/// Every <folder>/<folder>.{obj,glb} next to a meta.json; {""} when the set is absent.
std::vector<std::string> shared_scene_files() {
  std::vector<std::string> files;
  std::error_code ec;
  const fs::path root = RS_SCENES_DIR;
  if (fs::is_directory(root, ec))
    for (const auto& e : fs::directory_iterator(root, ec)) {
      if (!e.is_directory() || !fs::exists(e.path() / "meta.json")) continue;
      for (const char* ext : {".obj", ".glb"}) {
        fs::path f = e.path() / (e.path().filename().string() + ext);
        if (fs::exists(f)) files.push_back(f.string());  // stanford-dragon ships only the GLB
      }
    }
  std::sort(files.begin(), files.end());
  if (files.empty()) files.push_back("");
  return files;
}

class SharedScenes : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedScenes, CountsMatchMetaJson) {
  if (GetParam().empty()) RS_SHARED_SCENES_MISSING(std::string("no shared scene files in ") + RS_SCENES_DIR);
  const fs::path file = GetParam();
  std::ifstream in(file.parent_path() / "meta.json");
  const nlohmann::json meta = nlohmann::json::parse(in);
  Scene s = load_scene(file.string());
  EXPECT_EQ(s.mesh.triangle_count(), meta.at("triangles").get<size_t>());
  EXPECT_EQ(s.used_material_count(), meta.at("materials").get<size_t>());
  // The set is clean: no missing textures, no dropped triangles, nothing skipped.
  for (const std::string& w : s.warnings) ADD_FAILURE() << "unexpected warning: " << w;
}

std::string file_test_name(const ::testing::TestParamInfo<std::string>& info) {
  if (info.param.empty()) return "none";
  std::string name = fs::path(info.param).filename().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Files, SharedScenes, ::testing::ValuesIn(shared_scene_files()), file_test_name);

}  // namespace
}  // namespace rs
