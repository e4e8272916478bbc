// Per-ISA TU of the research library: DRST and ORST at the non-default tunings. The extremes
// take every path the production kernels have (no stream fallback at all, or nothing but the
// fallback, no prefetch, scalar filter); the others are the sweeps of RESULTS-stream.md.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "traverse/drst_impl.h"
#include "traverse/orst_impl.h"
#include "traverse/research.h"

namespace rs::RS_ISA {

namespace {

#if defined(RS_ISA_avx512)
constexpr Isa this_isa = Isa::avx512;
#else
constexpr Isa this_isa = Isa::avx2;
#endif

constexpr DrstTuning drst_tunings[] = {
    {.min_rays = 1, .leaf_min_rays = 1, .prefetch = 0},
    {.min_rays = 64, .leaf_min_rays = 100000, .prefetch = 8},
    {.min_rays = 4, .leaf_min_rays = 8, .prefetch = 8},
    {.min_rays = 16, .leaf_min_rays = 8, .prefetch = 8},
    {.min_rays = 8, .leaf_min_rays = 16, .prefetch = 2},
};
constexpr OrstTuning orst_tunings[] = {
    {.min_rays = 1, .leaf_min_rays = 1, .vector_filter = false, .prefetch = false},
    {.min_rays = 64, .leaf_min_rays = 100000, .vector_filter = true, .prefetch = true},
    {.min_rays = 2, .leaf_min_rays = 8, .vector_filter = true, .prefetch = true},
    {.min_rays = 8, .leaf_min_rays = 8, .vector_filter = true, .prefetch = true},
    {.min_rays = 4, .leaf_min_rays = 16, .vector_filter = true, .prefetch = true},
    {.min_rays = 4, .leaf_min_rays = 4, .vector_filter = true, .prefetch = true},
};

template <size_t... I>
void add_drst(std::vector<research::StreamVariant>& out, std::index_sequence<I...>) {
  const std::string isa = isa_name(this_isa);
  (out.push_back({"drst[" + drst_tunings[I].name() + "] " + isa, Kernel::drst, this_isa,
                  drst_intersect<stream_width, drst_tunings[I]>, drst_occluded<stream_width, drst_tunings[I]>}),
   ...);
}

template <size_t... J>
void add_orst(std::vector<research::StreamVariant>& out, std::index_sequence<J...>) {
  const std::string isa = isa_name(this_isa);
  (out.push_back({"orst[" + orst_tunings[J].name() + "] " + isa, Kernel::orst, this_isa,
                  orst_intersect<stream_width, orst_tunings[J]>, orst_occluded<stream_width, orst_tunings[J]>}),
   ...);
}

}  // namespace

void add_research_variants(std::vector<research::StreamVariant>& out) {
  add_drst(out, std::make_index_sequence<std::size(drst_tunings)>{});
  add_orst(out, std::make_index_sequence<std::size(orst_tunings)>{});
}

}  // namespace rs::RS_ISA
