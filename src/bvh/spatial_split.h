// Spatial splits (SBVH, Stich, Friedrich and Dietrich 2009): binning of clipped triangle
// parts along each axis and the partition that clips straddling references into both sides.
#pragma once
#include "bvh/object_split.h"
#include "scene/scene.h"

namespace rs::bvh_detail {

/// Best spatial split of the references of info (in prims), with kind spatial, or kind none
/// when no plane separates them or the references would not fit in [info.begin, info.cap).
/// Serial; deterministic.
Split find_spatial(const PrimRef* prims, const PrimInfo& info, const TriangleMesh& mesh);

/// Applies a spatial split: references left of the plane, then those right of it, written
/// back from info.begin (the straddling ones clipped into both sides, so the range may grow
/// into the free space). Child boxes contain their triangles' parts conservatively.
void partition_spatial(PrimRef* prims, const PrimInfo& info, const Split& split, const TriangleMesh& mesh,
                       PrimInfo& left, PrimInfo& right);

}  // namespace rs::bvh_detail
