// Wavefront OBJ + MTL loader on tinyobjloader.
#pragma once
#include <string>
#include "scene/scene.h"

namespace rs {

/// Loads an OBJ file (and its MTL) into a Scene (not yet finalized). Throws InputError on bad input.
Scene load_obj(const std::string& path);

}  // namespace rs
