#include "scene/load_scene_file.h"
#include <algorithm>
#include <filesystem>
#include "core/error.h"
#include "scene/io/gltf_loader.h"
#include "scene/io/obj_loader.h"

namespace rs {

Scene load_scene_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a scene file");
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  Scene scene;
  if (ext == ".gltf" || ext == ".glb")
    scene = load_gltf(path);
  else if (ext == ".obj")
    scene = load_obj(path);
  else
    throw InputError(path + ": unknown scene file extension '" + ext + "' (expected .gltf, .glb or .obj)");
  scene.name = path;
  scene.finalize();
  return scene;
}

}  // namespace rs
