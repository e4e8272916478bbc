#include "bvh/node_order.h"

namespace rs {

Bvh8Node empty_bvh8_node() {
  Bvh8Node n;
  for (int i = 0; i < 8; ++i) {
    n.lo_x[i] = n.lo_y[i] = n.lo_z[i] = inf;
    n.hi_x[i] = n.hi_y[i] = n.hi_z[i] = -inf;
    n.child[i] = bvh8_empty;
  }
  uint32_t identity = 0;
  for (int k = 0; k < 8; ++k) identity |= uint32_t(k) << (4 * k);
  for (int o = 0; o < 8; ++o) n.order[o] = identity;
  return n;
}

void set_child(Bvh8Node& node, int i, NodeRef ref, const Bbox3& b) {
  node.child[i] = ref;
  node.lo_x[i] = b.lo.x;
  node.lo_y[i] = b.lo.y;
  node.lo_z[i] = b.lo.z;
  node.hi_x[i] = b.hi.x;
  node.hi_y[i] = b.hi.y;
  node.hi_z[i] = b.hi.z;
}

void compute_child_order(Bvh8Node& node) {
  // Centers in double: lo + hi of 1e38-sized boxes would overflow in float.
  double cx[8], cy[8], cz[8];
  int filled[8], n = 0;
  for (int i = 0; i < 8; ++i) {
    if (node.child[i] == bvh8_empty) continue;
    cx[i] = double(node.lo_x[i]) + node.hi_x[i];
    cy[i] = double(node.lo_y[i]) + node.hi_y[i];
    cz[i] = double(node.lo_z[i]) + node.hi_z[i];
    filled[n++] = i;
  }
  // Octant o ^ 7 looks the opposite way: its order is o's reversed (empty slots stay last).
  for (int o = 0; o < 4; ++o) {
    double sx = (o & 1) ? -1 : 1, sy = (o & 2) ? -1 : 1, sz = (o & 4) ? -1 : 1;
    int slots[8];
    double key[8];
    for (int k = 0; k < n; ++k) {
      int i = filled[k];
      double d = sx * cx[i] + sy * cy[i] + sz * cz[i];
      int j = k;  // insertion sort, stable for equal keys
      while (j > 0 && key[j - 1] > d) {
        key[j] = key[j - 1];
        slots[j] = slots[j - 1];
        --j;
      }
      key[j] = d;
      slots[j] = i;
    }
    int m = n;
    for (int i = 0; i < 8; ++i)
      if (node.child[i] == bvh8_empty) slots[m++] = i;
    uint32_t packed = 0, reversed = 0;
    for (int k = 0; k < 8; ++k) packed |= uint32_t(slots[k]) << (4 * k);
    for (int k = 0; k < 8; ++k) reversed |= uint32_t(k < n ? slots[n - 1 - k] : slots[k]) << (4 * k);
    node.order[o] = packed;
    node.order[o ^ 7] = reversed;
  }
}

}  // namespace rs
