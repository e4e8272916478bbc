// glTF 2.0 (.gltf / .glb) loader on tinygltf.
#pragma once
#include <string>
#include "scene/scene.h"

namespace rs {

/// Loads a glTF 2.0 file (JSON or GLB, sniffed from the magic) into a Scene that is not yet
/// finalized. The default scene (else scene 0, else every parentless node) is flattened to
/// world space; triangles are numbered depth-first over its nodes in order, then primitives in
/// order, then triangles in index order (TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN follow the
/// spec's corner order; points and lines are skipped with a warning). Materials keep their
/// glTF indices; primitives without one share a "default" material appended after them. The
/// first perspective camera met in that walk becomes Scene::camera. Throws InputError
/// ("<path>: <problem>") on bad input; missing or undecodable textures only add warnings.
Scene load_gltf(const std::string& path);

}  // namespace rs
