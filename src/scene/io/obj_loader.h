// Wavefront OBJ + MTL loader on tinyobjloader.
#pragma once
#include <string>
#include "scene/scene.h"

namespace rs {

/// Loads an OBJ file and its MTL files (searched next to it) into a Scene that is not yet
/// finalized. Triangles are numbered in file order: faces in order across objects and groups,
/// each polygon triangulated as tinyobjloader does with triangulate = true (a quad is split
/// along its shorter diagonal, larger polygons by ear clipping). Materials keep their MTL order;
/// faces without one share a "default" material appended after them. UVs are flipped to
/// v = 1 - v_obj (Texture rows start at the top). Throws InputError ("<path>: <problem>") on bad
/// input; a missing MTL or map_Kd only adds a warning.
Scene load_obj(const std::string& path);

}  // namespace rs
