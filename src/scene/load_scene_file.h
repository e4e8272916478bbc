// Loads a scene file (.gltf, .glb, .obj). Built-in scenes (builtin:NAME) are resolved one layer
// up, by load_scene() in scenes/load_scene.h.
#pragma once
#include <string>
#include "scene/scene.h"

namespace rs {

/// Loads and finalizes the scene file at `path`. Throws InputError with a one-line message
/// naming the file and the problem for any bad input (missing file, unknown extension,
/// malformed content, empty scene). Non-fatal problems land in Scene::warnings.
Scene load_scene_file(const std::string& path);

}  // namespace rs
