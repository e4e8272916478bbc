// Baseline dispatch of the public traversal API to the per-ISA kernel tables.
#include "traverse/traverse.h"
#include <cstring>
#include <string>
#include "core/error.h"
#include "traverse/kernel_table.h"
#include "traverse/scratch_vectors.h"

// the one out-of-line copy of the shared scratch vector types (scratch_vectors.h)
template class std::vector<uint32_t, rs::AlignedAllocator<uint32_t, 64>>;
template class std::vector<uint8_t, rs::AlignedAllocator<uint8_t, 64>>;
template class std::vector<float, rs::AlignedAllocator<float, 64>>;

namespace rs {

namespace {

struct Tables {
  KernelTable by_isa[3];
  Tables() {
    register_scalar_kernels(by_isa[int(Isa::scalar)]);
    // Filling a table runs no ISA code, so it is safe even where the CPU lacks the ISA;
    // table() refuses to hand such a table out.
    avx2::fill_kernel_table(by_isa[int(Isa::avx2)]);
    avx512::fill_kernel_table(by_isa[int(Isa::avx512)]);
  }
};

const KernelTable& table(Isa isa) {
  static const Tables tables;
  if (!cpu_supports(isa)) throw InputError(std::string("traversal: ISA ") + isa_name(isa) + " not supported by this CPU");
  return tables.by_isa[int(isa)];
}

[[noreturn]] void unavailable(Kernel k, Isa isa) {
  throw InputError(std::string("kernel ") + kernel_name(k) + " is not available for ISA " + isa_name(isa));
}

}  // namespace

const char* kernel_name(Kernel k) {
  switch (k) {
    case Kernel::single: return "single";
    case Kernel::packet8: return "packet8";
    case Kernel::packet16: return "packet16";
    case Kernel::drst: return "drst";
    case Kernel::orst: return "orst";
  }
  return "?";
}

Kernel parse_kernel(const char* name) {
  for (int k = 0; k < kernel_count; ++k)
    if (std::strcmp(name, kernel_name(Kernel(k))) == 0) return Kernel(k);
  throw InputError(std::string("unknown kernel '") + name + "' (expected single, packet8, packet16, drst or orst)");
}

size_t kernel_scratch_bytes(Kernel kernel, Isa isa) {
  const ScratchBytesFn fn = cpu_supports(isa) ? table(isa).scratch_bytes[int(kernel)] : nullptr;
  return fn ? fn() : 0;
}

bool kernel_available(Kernel kernel, Isa isa) {
  return cpu_supports(isa) && table(isa).intersect[int(kernel)] != nullptr;
}

Hit intersect1(Isa isa, const Bvh8& bvh, const Ray& ray, TraversalStats* stats) {
  Hit hit;
  table(isa).intersect1(bvh, ray, hit, stats);
  return hit;
}
Hit intersect1(const Bvh8& bvh, const Ray& ray) { return intersect1(active_isa(), bvh, ray); }

bool occluded1(Isa isa, const Bvh8& bvh, const Ray& ray, TraversalStats* stats) {
  return table(isa).occluded1(bvh, ray, stats);
}
bool occluded1(const Bvh8& bvh, const Ray& ray) { return occluded1(active_isa(), bvh, ray); }

SingleRayKernels single_ray_kernels(Isa isa) {
  const KernelTable& t = table(isa);
  return {t.intersect1, t.occluded1};
}

void intersect_stream(Kernel kernel, Isa isa, const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                      const HitSoA& hits, TraversalStats* stats) {
  IntersectStreamFn fn = table(isa).intersect[int(kernel)];
  if (!fn) unavailable(kernel, isa);
  fn(bvh, rays, ids, count, hits, stats);
}
void intersect_stream(Kernel kernel, const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                      const HitSoA& hits, TraversalStats* stats) {
  intersect_stream(kernel, active_isa(), bvh, rays, ids, count, hits, stats);
}

void occluded_stream(Kernel kernel, Isa isa, const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                     uint8_t* occluded, TraversalStats* stats) {
  OccludedStreamFn fn = table(isa).occluded[int(kernel)];
  if (!fn) unavailable(kernel, isa);
  fn(bvh, rays, ids, count, occluded, stats);
}
void occluded_stream(Kernel kernel, const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                     uint8_t* occluded, TraversalStats* stats) {
  occluded_stream(kernel, active_isa(), bvh, rays, ids, count, occluded, stats);
}

}  // namespace rs
