// Generators behind make_builtin, one per file; internal to scenes/ and its tests.
#pragma once
#include "scene/scene.h"

namespace rs {

/// The Cornell box with its measured geometry, ceiling area light and camera.
Scene make_cornell_scene();

/// Identical geometry for every n; objects cycle through materials 0..n-1 and the lights use
/// one extra material at index n. Requires 1 <= n <= 256.
Scene make_materials_scene(int n);

/// Surface material k of builtin:materials-N: a pure function of k, so materials-16's
/// materials are the first 16 of materials-256's.
Material materials_scene_material(int k);

/// The showcase scene: diffuse, metal, glass, textured and procedural materials.
Scene make_default_scene();

}  // namespace rs
