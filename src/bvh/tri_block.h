// Writing triangles into TriBlock4 leaves in the layout of each triangle test (bvh8.h).
#pragma once
#include "bvh/bvh8.h"
#include "core/vec3.h"

namespace rs {

/// Fills the slots of b with triangles v[0..n) (n <= 4; vertices v[j][0..2]) in the layout of
/// `test`, the slots from n on with zeros; prim is not touched.
void write_block(TriBlock4& b, const Vec3 (*v)[3], int n, TriangleTest test);

/// Fills slot j of b with triangle (v0, v1, v2) in the layout of `test` (prim is not touched).
void write_triangle(TriBlock4& b, int j, Vec3 v0, Vec3 v1, Vec3 v2, TriangleTest test);

/// Whether slot j of b holds exactly what write_triangle writes for (v0, v1, v2).
bool holds_triangle(const TriBlock4& b, int j, Vec3 v0, Vec3 v1, Vec3 v2, TriangleTest test);

}  // namespace rs
