// glTF 2.0 (.gltf / .glb) loader on tinygltf.
#pragma once
#include <string>
#include "scene/scene.h"

namespace rs {

/// Loads a glTF file into a Scene (not yet finalized). Throws InputError on bad input.
Scene load_gltf(const std::string& path);

}  // namespace rs
