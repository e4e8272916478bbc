// Scene specs as users write them: a scene file path or builtin:NAME.
#pragma once
#include <string>
#include "scene/scene.h"

namespace rs {

/// Loads and finalizes the scene `spec` names: "builtin:NAME" (see make_builtin), else a file
/// (load_scene_file). Throws InputError with a one-line message naming the spec and the
/// problem for any bad input. Non-fatal problems land in Scene::warnings.
Scene load_scene(const std::string& spec);

}  // namespace rs
