#include "scene/scene.h"
#include <cmath>
#include <unordered_set>
#include "core/error.h"

namespace rs {

Bbox3 Scene::bounds() const {
  Bbox3 b;
  for (size_t i = 0; i < mesh.triangle_count(); ++i) {
    if (!mesh.valid[i]) continue;
    for (int k = 0; k < 3; ++k) b.extend(mesh.vertex(i, k));
  }
  return b;
}

size_t Scene::used_material_count() const {
  std::unordered_set<uint32_t> used;
  for (size_t i = 0; i < mesh.triangle_count(); ++i)
    if (mesh.valid[i]) used.insert(mesh.material[i]);
  return used.size();
}

void Scene::finalize() {
  const size_t n = mesh.triangle_count();
  RS_CHECK(mesh.indices.size() == 3 * n, "indices / material size mismatch");
  mesh.valid.resize(n, 1);
  size_t dropped = 0, valid_count = 0;
  for (size_t i = 0; i < n; ++i) {
    bool ok = mesh.valid[i] != 0;
    for (int k = 0; k < 3 && ok; ++k) ok = is_finite(mesh.vertex(i, k));
    if (!ok && mesh.valid[i]) ++dropped;
    mesh.valid[i] = ok;
    valid_count += ok;
  }
  if (dropped) warnings.push_back(std::to_string(dropped) + " triangles with NaN/Inf vertices dropped");
  if (valid_count == 0) throw InputError(name + ": empty scene (no valid triangles)");
  if (materials.empty()) materials.push_back(Material{});

  lights.clear();
  for (size_t i = 0; i < n; ++i) {
    if (!mesh.valid[i]) continue;
    const Material& m = materials[mesh.material[i]];
    if (!m.emissive()) continue;
    float area = 0.5f * length(geometric_normal(mesh, i));
    if (area > 0.0f && std::isfinite(area)) lights.push_back({uint32_t(i), m.emission, area});
  }

  if (!has_camera) {
    // Look at the bounds from the +z side, slightly above, far enough to frame them.
    Bbox3 b = bounds();
    Vec3 c = b.center();
    float r = 0.5f * length(b.extent());
    camera.target = c;
    camera.vfov_deg = 40.0f;
    float dist = r / std::sin(0.5f * camera.vfov_deg * 3.14159265358979f / 180.0f);
    camera.eye = c + normalize(Vec3(0.3f, 0.35f, 1.0f)) * dist;
    camera.up = {0, 1, 0};
  }
}

}  // namespace rs
