// Structural checker for a BVH8 built over a mesh (used by tests and `raystream info --check`).
#pragma once
#include <string>
#include "bvh/bvh8.h"
#include "scene/scene.h"

namespace rs {

/// Returns "" if bvh is a well-formed BVH8 over mesh, else a one-line description of the
/// first problem found. Checks: nodes[0] exists; every node and block is reached exactly
/// once from the root; empty slots have ref bvh8_empty and box (+inf, -inf); no inner node
/// other than an empty scene's root is empty; each child box contains the boxes below it
/// and the vertices of its triangles; order[] of every octant is a permutation with the
/// empty slots last; block vertices equal the mesh's; every usable triangle (valid and with
/// finite vertices) is referenced and no other one is. A triangle referenced by several
/// leaves (spatial splits) must be covered by the union of their boxes (checked on sample
/// points of the triangle).
std::string validate(const Bvh8& bvh, const TriangleMesh& mesh);

}  // namespace rs
