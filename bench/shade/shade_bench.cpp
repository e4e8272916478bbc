// Shading throughput in million shading points per second: scalar (W = 1), AVX2 (8) and
// AVX-512 (16), on streams in material-sorted order (shade() per counting-sort range) and in
// random order (shade_mixed: one masked pass per distinct material in each batch), for cheap
// and expensive (many noise octaves) shaders. Plus counting sort vs std::sort per ray.
#include <benchmark/benchmark.h>
#include <algorithm>
#include <memory>
#include <numeric>
#include <random>
#include "shade/counting_sort.h"
#include "shade/shade.h"
#include "shade/shader.h"
#include "shade/shade_scene_util.h"
#include "shader_eval.h"

using namespace rs;

namespace {

constexpr size_t stream_size = 4096;  // rays per local stream (the paper uses 2K-8K)
constexpr int material_count = 32;

/// 32 materials of one cost class. Cheap: constants, no pattern. Expensive: layered / marble /
/// wood / turbulence patterns with 8 octaves (the Conference scene's "complex procedural shaders").
std::vector<Material> materials(bool expensive) {
  std::vector<Material> m(material_count);
  const MaterialType types[] = {MaterialType::diffuse, MaterialType::plastic, MaterialType::conductor,
                                MaterialType::diffuse};
  const Pattern pats[] = {Pattern::layered, Pattern::marble, Pattern::wood, Pattern::turbulence};
  for (int i = 0; i < material_count; ++i) {
    m[i].type = types[i % 4];
    m[i].roughness = 0.3f + 0.02f * float(i);
    m[i].base_color = Vec3(0.2f + 0.02f * float(i), 0.5f, 0.7f);
    if (expensive) {
      m[i].pattern = pats[(i / 4) % 4];
      m[i].octaves = 8;
      m[i].pattern_scale = 1.5f + 0.1f * float(i);
    }
  }
  return m;
}

struct Fixture {
  Scene scene;
  std::unique_ptr<ShadingData> sd;
  RayHitBuffers rays;
  PathBuffers init, paths;
  ShadeOutBuffers out;
  MaterialSorter sorter;
  std::vector<uint32_t> random_ids;
  explicit Fixture(bool expensive) : scene(test::make_material_scene(materials(expensive), 16)) {
    sd = std::make_unique<ShadingData>(scene);
    test::make_hits(scene, stream_size, 7, rays, init);
    paths = init;
    out.resize(stream_size);
    sorter.sort(rays.prim.data(), stream_size, sd->context().geom.material, sd->context().material_count);
    random_ids.resize(stream_size);
    std::iota(random_ids.begin(), random_ids.end(), 0u);  // make_hits picks prims at random
  }
  void reset() {
    for (int c = 0; c < 3; ++c) std::copy(init.throughput[c].begin(), init.throughput[c].end(), paths.throughput[c].begin());
    std::copy(init.bounce.begin(), init.bounce.end(), paths.bounce.begin());
    out.clear();
  }
};

Fixture& fixture(bool expensive) {
  static Fixture cheap(false), exp(true);
  return expensive ? exp : cheap;
}

const Isa isa_of[] = {Isa::scalar, Isa::avx2, Isa::avx512};

void BM_Shade(benchmark::State& state) {
  const Isa isa = isa_of[state.range(0)];
  const bool expensive = state.range(1) != 0, sorted = state.range(2) == 0;
  if (!cpu_supports(isa)) {
    state.SkipWithError("CPU lacks this ISA");
    return;
  }
  Fixture& f = fixture(expensive);
  const ShadingContext& ctx = f.sd->context();
  ShadeConfig cfg;
  ShadeStats stats;
  PathStateSoA pv = f.paths.view();
  RayHitSoA rv = f.rays.view();
  for (auto _ : state) {
    f.reset();
    if (sorted) {
      for (uint32_t m = 0; m < ctx.material_count; ++m)
        shade(isa, ctx, cfg, m, f.sorter.ids() + f.sorter.begin(m), f.sorter.end(m) - f.sorter.begin(m), rv, pv,
              f.out.out, stats);
    } else {
      shade_mixed(isa, ctx, cfg, f.random_ids.data(), stream_size, rv, pv, f.out.out, stats);
    }
    benchmark::DoNotOptimize(f.out.out.ext.count);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(stream_size));
  state.counters["Mpts/s"] =
      benchmark::Counter(double(stream_size) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["simd_util"] = stats.utilization();
  state.SetLabel(std::string(isa_name(isa)) + (expensive ? "/expensive" : "/cheap") + (sorted ? "/sorted" : "/random"));
}
BENCHMARK(BM_Shade)->ArgsProduct({{0, 1, 2}, {0, 1}, {0, 1}})->ArgNames({"isa", "expensive", "random"})
    ->Unit(benchmark::kMicrosecond);

void BM_Shader(benchmark::State& state) {
  const int w = int(state.range(0));
  const bool expensive = state.range(1) != 0;
  if ((w == 16 && !cpu_supports(Isa::avx512)) || (w == 8 && !cpu_supports(Isa::avx2))) {
    state.SkipWithError("CPU lacks this ISA");
    return;
  }
  Fixture& f = fixture(expensive);
  std::vector<float> sink(4096 + 16);
  RayHitSoA rv = f.rays.view();
  for (auto _ : state) {
    if (w == 16) avx512::eval_shaders(f.sd->context(), f.sorter, rv, sink.data());
    if (w == 8) bench::eval_shaders<8>(f.sd->context(), f.sorter, rv, sink.data());
    if (w == 1) bench::eval_shaders<1>(f.sd->context(), f.sorter, rv, sink.data());
    benchmark::DoNotOptimize(sink.data());
  }
  state.counters["Mpts/s"] =
      benchmark::Counter(double(stream_size) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Shader)->ArgsProduct({{1, 8, 16}, {0, 1}})->ArgNames({"width", "expensive"})->Unit(benchmark::kMicrosecond);

std::vector<uint32_t> random_keys(size_t n, uint32_t num_keys) {
  std::mt19937 rng(1);
  std::vector<uint32_t> k(n);
  for (auto& x : k) x = rng() % num_keys;
  return k;
}

void BM_CountingSort(benchmark::State& state) {
  const size_t n = size_t(state.range(0));
  const uint32_t nk = 65;  // 64 materials + misses
  auto keys = random_keys(n, nk);
  std::vector<uint32_t> ids(n), offsets(nk + 1), counts(nk);
  for (auto _ : state) {
    counting_sort(keys.data(), n, nk, ids.data(), offsets.data(), counts.data());
    benchmark::DoNotOptimize(ids.data());
  }
  state.counters["ns/ray"] = benchmark::Counter(double(n) * 1e-9, benchmark::Counter::kIsIterationInvariantRate |
                                                                        benchmark::Counter::kInvert);
}
BENCHMARK(BM_CountingSort)->Arg(2048)->Arg(4096)->Arg(8192)->Arg(16384);

void BM_StdSort(benchmark::State& state) {
  const size_t n = size_t(state.range(0));
  auto keys = random_keys(n, 65);
  std::vector<uint64_t> kv(n);  // (key, id) packed: the usual way to sort ids by key
  for (auto _ : state) {
    for (size_t i = 0; i < n; ++i) kv[i] = (uint64_t(keys[i]) << 32) | i;
    std::sort(kv.begin(), kv.end());
    benchmark::DoNotOptimize(kv.data());
  }
  state.counters["ns/ray"] = benchmark::Counter(double(n) * 1e-9, benchmark::Counter::kIsIterationInvariantRate |
                                                                        benchmark::Counter::kInvert);
}
BENCHMARK(BM_StdSort)->Arg(2048)->Arg(4096)->Arg(8192)->Arg(16384);

}  // namespace

BENCHMARK_MAIN();
