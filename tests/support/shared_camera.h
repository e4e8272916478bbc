// The viewpoint of a shared test scene: ../shared/scenes/NAME/meta.json gives the author's
// camera (`camera_authored`, else `camera_bbox`), while most of the files themselves carry none,
// so load_scene() would look at an interior from outside its walls. Tests and benchmarks that
// trace camera rays (and rays bounced from their hits) use this to see what the author framed.
#pragma once
#include <filesystem>
#include <fstream>
#include <string>
#include <nlohmann/json.hpp>
#include "scenes/load_scene.h"

namespace rs::test {

/// Sets scene.camera from meta.json next to scene_file when there is one; returns whether it did.
inline bool apply_meta_camera(Scene& scene, const std::string& scene_file) {
  const std::filesystem::path meta = std::filesystem::path(scene_file).parent_path() / "meta.json";
  std::ifstream in(meta);
  if (!in) return false;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return false;
  for (const char* key : {"camera_authored", "camera_bbox"}) {
    if (!j.contains(key) || j[key].is_null()) continue;  // "camera_authored": null
    const nlohmann::json& c = j[key];
    const auto vec = [&](const char* k) { return Vec3(c[k][0].get<float>(), c[k][1].get<float>(), c[k][2].get<float>()); };
    scene.camera.eye = vec("eye");
    scene.camera.target = vec("target");
    scene.camera.up = vec("up");
    scene.camera.vfov_deg = c["vfov"].get<float>();
    scene.has_camera = true;
    return true;
  }
  return false;
}

/// load_scene() with the meta.json camera of a shared scene (builtins keep their own camera).
inline Scene load_shared_scene(const std::string& spec) {
  Scene s = load_scene(spec);
  if (spec.rfind("builtin:", 0) != 0) apply_meta_camera(s, spec);
  return s;
}

}  // namespace rs::test
