// SAH BVH8 builder: binned SAH on centroids (Wald 2007, Embree's 32 bins), built 8-wide
// directly by repeatedly opening the largest-area child, optional spatial splits (SBVH,
// Stich, Friedrich and Dietrich 2009). Output layout: bvh/bvh8.h.
#pragma once
#include "bvh/bvh8.h"
#include "scene/scene.h"

namespace rs {

/// Builder settings. The defaults give Embree-MEDIUM-like quality.
struct BuildConfig {
  /// A node with more primitives is always split. 1..32 (a leaf holds at most 8 TriBlock4).
  /// 32 as Embree's BVH8Triangle4: with the SAH leaf test this gives Embree's tree (same
  /// node and leaf counts on the shared scenes) with 20-25% fewer nodes than 4.
  int max_leaf_size = 32;
  /// A node with this many primitives or fewer is always a leaf (clamped to max_leaf_size).
  /// With traversal_cost >= intersection_cost a node that fits one block is a leaf anyway
  /// (no split can lower its SAH cost), so values up to 4 change nothing but speed.
  int min_leaf_size = 1;
  /// SAH cost of traversing one inner node, relative to intersection_cost.
  float traversal_cost = 1.0f;
  /// SAH cost of intersecting one TriBlock4 (leaf costs are counted in blocks of 4, since
  /// the kernels test 4 triangles at once; Embree's sahBlockSize 4).
  float intersection_cost = 1.0f;
  /// Object bins per axis: min(max_bins, 4 + 0.05 n) as Embree.
  int max_bins = 32;
  /// Spatial splits (SBVH): a triangle may then be referenced by several leaves, each with a
  /// clipped box. Costs build time and memory; improves traversal on scenes with long thin
  /// or large triangles.
  bool spatial_splits = false;
  /// With spatial_splits: a spatial split is tried only where the overlap of the best object
  /// split's children exceeds alpha times the root area (Stich et al.'s alpha).
  float spatial_alpha = 1e-5f;
  /// With spatial_splits: room for at most this many references per triangle (>= 1).
  float spatial_max_growth = 1.5f;
  /// Exact SAH by sorting (full sweep) instead of binning for nodes with at most
  /// sweep_threshold primitives.
  bool full_sweep_small = false;
  int sweep_threshold = 256;
  /// Apply the SAH leaf test also to the children being split inline while a node is filled
  /// (off: Embree's rule, the test runs only when a child becomes a node of its own).
  bool sah_leaf_when_opening = false;
  /// The triangle test the leaves are laid out for (bvh/bvh8.h TriBlock4).
  TriangleTest triangle_test = TriangleTest::watertight;
  /// Baseline for quality comparisons: split at the object median of the axis with the
  /// largest centroid extent; leaves of max_leaf_size primitives. No SAH at all.
  bool median_split = false;
};

/// Builds a BVH8 over the valid triangles of mesh (valid[i] == 0 is skipped; TriBlock4::prim
/// keeps the original triangle index). Uses the current TBB arena's threads; the result is
/// identical for any thread count. Never throws for degenerate geometry (0 or 1 triangles,
/// zero-area triangles, coincident centroids, non-finite vertices: skipped); throws
/// InputError for a bad config. Thread-safe. Keeps up to 256 MiB of reference arrays and
/// 256 MiB of node scratch for the next build (touching fresh memory costs more than
/// building on some machines).
[[nodiscard]] Bvh8 build_bvh8(const TriangleMesh& mesh, const BuildConfig& cfg = {});

}  // namespace rs
