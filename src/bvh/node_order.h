// Helpers for filling Bvh8Node: empty nodes and the per-octant near-to-far child order.
#pragma once
#include "bvh/bvh8.h"

namespace rs {

/// A node with all 8 slots empty: child bvh8_empty, box (+inf, -inf), identity order.
Bvh8Node empty_bvh8_node();

/// Sets child slot i to ref with box b.
void set_child(Bvh8Node& node, int i, NodeRef ref, const Bbox3& b);

/// Fills node.order[octant] for all 8 octants: non-empty slots sorted by the projection of
/// their box centers onto the octant's direction (+-1, +-1, +-1) (ties by slot), then the
/// empty slots in slot order.
void compute_child_order(Bvh8Node& node);

/// Slot at position k (0 = nearest) of order[octant].
constexpr int order_slot(uint32_t order, int k) { return int((order >> (4 * k)) & 15u); }

}  // namespace rs
