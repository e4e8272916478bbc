// Scene loading entry point: a path (.gltf, .glb, .obj) or "builtin:NAME".
#pragma once
#include <string>
#include "scene/scene.h"

namespace rs {

/// Loads and finalizes a scene. Throws InputError with a one-line message naming the file and
/// the problem for any bad input (missing file, unknown extension, malformed content, empty
/// scene). Non-fatal problems land in Scene::warnings.
Scene load_scene(const std::string& spec);

}  // namespace rs
