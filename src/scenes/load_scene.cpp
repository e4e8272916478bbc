#include "scenes/load_scene.h"
#include "scene/load_scene_file.h"
#include "scenes/builtin.h"

namespace rs {

Scene load_scene(const std::string& spec) {
  if (spec.rfind("builtin:", 0) != 0) return load_scene_file(spec);
  Scene scene = make_builtin(spec.substr(8));
  scene.name = spec;
  scene.finalize();
  return scene;
}

}  // namespace rs
