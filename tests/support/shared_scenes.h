// The third-party scene set under RS_SCENES_DIR (../shared/scenes): tests that need it skip,
// naming what is missing, or fail when RS_REQUIRE_SCENES=1 (CI, which always has the set).
#pragma once
#include <gtest/gtest.h>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace rs::test {

/// Whether RS_REQUIRE_SCENES=1 turns a missing shared scene into a failure.
inline bool scenes_required() {
  const char* v = std::getenv("RS_REQUIRE_SCENES");
  return v && std::string(v) == "1";
}

/// RS_SCENES_DIR/NAME/NAME.EXT (it may not exist).
inline std::string shared_scene_path(const std::string& name, const std::string& ext = ".glb") {
  return std::string(RS_SCENES_DIR) + "/" + name + "/" + name + ext;
}

}  // namespace rs::test

/// Ends the calling test: a skip saying `why`, or with RS_REQUIRE_SCENES=1 a failure.
#define RS_SHARED_SCENES_MISSING(why)                                                           \
  do {                                                                                          \
    if (::rs::test::scenes_required()) FAIL() << (why) << " (and RS_REQUIRE_SCENES=1)";        \
    GTEST_SKIP() << (why) << " (set RS_REQUIRE_SCENES=1 to fail instead)";                      \
  } while (0)

/// Ends the calling test as RS_SHARED_SCENES_MISSING does unless the file or folder `path` exists.
#define RS_NEED_SHARED_SCENE(path)                                                               \
  do {                                                                                           \
    const std::string rs_scene_path_ = (path);                                                   \
    if (!std::filesystem::exists(rs_scene_path_))                                                \
      RS_SHARED_SCENES_MISSING("shared scene " + rs_scene_path_ + " not found");                  \
  } while (0)
