// Builtin procedural scenes, selected as builtin:NAME. Deterministic: the same name always
// gives the same triangles, materials and camera.
#pragma once
#include <string>
#include <vector>
#include "scene/scene.h"

namespace rs {

/// NAME is "cornell", "default" or "materials-N" (1 <= N <= 256). Throws InputError for an
/// unknown name. The result is not yet finalized. materials-N uses N surface materials plus
/// one light material, so it reports N + 1 distinct materials.
Scene make_builtin(const std::string& name);

/// Names accepted by make_builtin, for --help and tests ("materials-N" listed once).
std::vector<std::string> builtin_names();

}  // namespace rs
