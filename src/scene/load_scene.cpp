#include "scene/load_scene.h"
#include <algorithm>
#include <filesystem>
#include "core/error.h"
#include "scene/io/gltf_loader.h"
#include "scene/io/obj_loader.h"
#include "scenes/builtin.h"

namespace rs {

Scene load_scene(const std::string& spec) {
  Scene scene;
  if (spec.rfind("builtin:", 0) == 0) {
    scene = make_builtin(spec.substr(8));
  } else {
    std::error_code ec;
    if (!std::filesystem::exists(spec, ec)) throw InputError(spec + ": no such file");
    if (std::filesystem::is_directory(spec, ec)) throw InputError(spec + ": is a directory, not a scene file");
    std::string ext = std::filesystem::path(spec).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".gltf" || ext == ".glb")
      scene = load_gltf(spec);
    else if (ext == ".obj")
      scene = load_obj(spec);
    else
      throw InputError(spec + ": unknown scene file extension '" + ext + "' (expected .gltf, .glb or .obj)");
  }
  scene.name = spec;
  scene.finalize();
  return scene;
}

}  // namespace rs
