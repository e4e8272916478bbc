// Public, ISA-neutral ray queries on a Bvh8: single rays and SoA ray batches (streams).
// Every call dispatches through a kernel table picked once from active_isa(), or from an
// explicit Isa so tests and benchmarks can run each variant on one machine.
#pragma once
#include <cstddef>
#include <cstdint>
#include "bvh/bvh8.h"
#include "core/ray.h"
#include "simd/isa.h"

namespace rs {

/// Traversal algorithm of a batch query. drst/orst: ordered ray-stream traversal (Barringer
/// and Akenine-Möller 2014; Fuetterling et al. 2015), AVX2 and AVX-512, streams of any length
/// (traced in chunks of at most 16K rays; 256..16K is the intended range).
enum class Kernel { single, packet8, packet16, drst, orst };
constexpr int kernel_count = 5;

/// "single", "packet8", "packet16", "drst", "orst".
const char* kernel_name(Kernel k);
/// Inverse of kernel_name; throws InputError for anything else.
Kernel parse_kernel(const char* name);

/// A batch of rays as separate arrays (SoA), all with the same length, not owned. 64-byte
/// alignment is recommended (kernels gather by id, so it is not required). t is in units of
/// dir; a hit counts for tnear <= t <= tfar (tnear >= 0).
struct RaySoA {
  const float* org_x = nullptr;
  const float* org_y = nullptr;
  const float* org_z = nullptr;
  const float* dir_x = nullptr;
  const float* dir_y = nullptr;
  const float* dir_z = nullptr;
  const float* tnear = nullptr;
  const float* tfar = nullptr;
};

/// Closest-hit results, SoA, not owned. A miss is t = +inf, u = v = 0, prim = invalid_prim
/// (shared/formats/rays-and-hits.md).
struct HitSoA {
  float* t = nullptr;
  float* u = nullptr;
  float* v = nullptr;
  uint32_t* prim = nullptr;
};

/// The work of one ray in a query, as the counting kernels report it (TraversalStats::per_ray).
/// Stack traffic is each kernel's own: the single-ray kernel descends into its nearest hit child
/// without a push, packet and stream kernels push every hit child (and pop each), and a stream
/// or packet kernel that hands a subtree to the single-ray kernel pops that entry twice (its own
/// stack, then the single-ray kernel's start entry).
struct RayCost {
  uint32_t nodes = 0;   ///< inner nodes visited
  uint32_t boxes = 0;   ///< child boxes tested: the non-empty slots of the visited nodes
  uint32_t leaves = 0;  ///< leaves visited
  uint32_t tris = 0;    ///< valid triangles tested
  uint32_t pushes = 0;  ///< traversal stack entries pushed for this ray
  uint32_t pops = 0;    ///< entries popped for it: the start entry and entries culled on pop included

  RayCost& operator+=(const RayCost& o) {
    nodes += o.nodes;
    boxes += o.boxes;
    leaves += o.leaves;
    tris += o.tris;
    pushes += o.pushes;
    pops += o.pops;
    return *this;
  }
  bool operator==(const RayCost&) const = default;
};

/// Work counters of a query, summed over its rays. Not thread-safe: use one per thread and
/// merge with +=. Passing one to a query selects the kernel's counting instantiation (compiled
/// beside the production one, which counts nothing).
struct TraversalStats {
  uint64_t rays = 0;
  uint64_t node_visits = 0;  ///< (ray, inner node) box tests of 8 children
  uint64_t leaf_visits = 0;  ///< (ray, leaf) visits
  uint64_t tri_tests = 0;    ///< (ray, valid triangle) intersection tests
  uint64_t box_tests = 0;    ///< (ray, non-empty child slot) box tests
  uint64_t stack_pushes = 0, stack_pops = 0;  ///< summed RayCost::pushes / pops
  /// Node fetches, each testing a group of rays against the node's children: one per visit
  /// for single-ray traversal (and the stream kernels' single-ray fallback), one per packet or
  /// stream group visit otherwise. node_visits / node_groups is the average number of active
  /// rays per node fetch, the SIMD utilization of packet and stream traversal.
  uint64_t node_groups = 0;
  /// Optional sink of per-ray costs: the batch queries add ray ids[i]'s RayCost to
  /// per_ray[ids[i]] (indexed like HitSoA; zero it first). Single-ray calls (intersect1,
  /// occluded1) know no id and only count totals. Not merged by +=.
  RayCost* per_ray = nullptr;

  TraversalStats& operator+=(const TraversalStats& o) {
    rays += o.rays;
    node_visits += o.node_visits;
    leaf_visits += o.leaf_visits;
    tri_tests += o.tri_tests;
    box_tests += o.box_tests;
    stack_pushes += o.stack_pushes;
    stack_pops += o.stack_pops;
    node_groups += o.node_groups;
    return *this;
  }
  /// The RayCost of the work counted since `before` (a copy of this taken earlier).
  RayCost cost_since(const TraversalStats& before) const {
    return {uint32_t(node_visits - before.node_visits), uint32_t(box_tests - before.box_tests),
            uint32_t(leaf_visits - before.leaf_visits), uint32_t(tri_tests - before.tri_tests),
            uint32_t(stack_pushes - before.stack_pushes), uint32_t(stack_pops - before.stack_pops)};
  }
  /// Adds c to the totals.
  void add(const RayCost& c) {
    node_visits += c.nodes;
    box_tests += c.boxes;
    leaf_visits += c.leaves;
    tri_tests += c.tris;
    stack_pushes += c.pushes;
    stack_pops += c.pops;
  }
  /// Counts c for ray `id`: into the totals and, when set, into per_ray[id].
  void charge(uint32_t id, const RayCost& c) {
    add(c);
    if (per_ray) per_ray[id] += c;
  }
  /// Adds c to per_ray[id] only (work already in the totals, e.g. a cost_since delta).
  void charge_ray(uint32_t id, const RayCost& c) {
    if (per_ray) per_ray[id] += c;
  }
  double nodes_per_ray() const { return rays ? double(node_visits) / double(rays) : 0.0; }
  double leaves_per_ray() const { return rays ? double(leaf_visits) / double(rays) : 0.0; }
  double tris_per_ray() const { return rays ? double(tri_tests) / double(rays) : 0.0; }
  /// Active rays per node fetch (0 without any).
  double rays_per_node_visit() const { return node_groups ? double(node_visits) / double(node_groups) : 0.0; }
};

/// Closest hit of one ray, with the BVH's triangle test (Bvh8::triangle_test). Thread-safe;
/// bvh is only read.
[[nodiscard]] Hit intersect1(const Bvh8& bvh, const Ray& ray);
[[nodiscard]] Hit intersect1(Isa isa, const Bvh8& bvh, const Ray& ray, TraversalStats* stats = nullptr);
/// Whether any triangle is hit with tnear <= t <= tfar.
[[nodiscard]] bool occluded1(const Bvh8& bvh, const Ray& ray);
[[nodiscard]] bool occluded1(Isa isa, const Bvh8& bvh, const Ray& ray, TraversalStats* stats = nullptr);

/// The single-ray kernels of one ISA as plain function pointers, for a caller that traces one ray
/// at a time in its hot loop (single mode): resolved once, they skip the per-call table lookup
/// and CPU check of intersect1 / occluded1. Throws InputError if the CPU lacks isa.
using Intersect1Fn = void (*)(const Bvh8&, const Ray&, Hit&, TraversalStats*);
using Occluded1Fn = bool (*)(const Bvh8&, const Ray&, TraversalStats*);
struct SingleRayKernels {
  Intersect1Fn intersect1 = nullptr;
  Occluded1Fn occluded1 = nullptr;
  [[nodiscard]] Hit intersect(const Bvh8& bvh, const Ray& ray) const {
    Hit hit;
    intersect1(bvh, ray, hit, nullptr);
    return hit;
  }
  [[nodiscard]] bool occluded(const Bvh8& bvh, const Ray& ray) const { return occluded1(bvh, ray, nullptr); }
};
SingleRayKernels single_ray_kernels(Isa isa);

/// Traces rays ids[0..count) of `rays` (ids == nullptr means 0..count-1) and writes the result
/// of ray ids[i] at index ids[i] of `hits`. Runs on the calling thread only (split a large
/// batch across threads yourself; distinct ids may be traced concurrently). packet16 needs
/// AVX-512 and packet8 AVX2 (else InputError); drst/orst need AVX2 (not on Isa::scalar).
void intersect_stream(Kernel kernel, const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                      const HitSoA& hits, TraversalStats* stats = nullptr);
void intersect_stream(Kernel kernel, Isa isa, const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids,
                      size_t count, const HitSoA& hits, TraversalStats* stats = nullptr);
/// As intersect_stream for the any-hit query; occluded[ids[i]] = 1 if occluded, else 0.
void occluded_stream(Kernel kernel, const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                     uint8_t* occluded, TraversalStats* stats = nullptr);
void occluded_stream(Kernel kernel, Isa isa, const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids,
                     size_t count, uint8_t* occluded, TraversalStats* stats = nullptr);

/// Whether `kernel` has an implementation for `isa` (tests and benches skip the others).
bool kernel_available(Kernel kernel, Isa isa);

/// Bytes the calling thread's scratch buffers of `kernel` on `isa` hold (capacity; the stream
/// kernels keep theirs per thread between calls), 0 for kernels without scratch.
size_t kernel_scratch_bytes(Kernel kernel, Isa isa);

}  // namespace rs
