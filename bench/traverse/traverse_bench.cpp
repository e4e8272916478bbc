// Traversal benchmark: Mrays/s of every kernel (single avx2/avx512, packet8, packet16) against
// Embree 3 (default BVH8 + Moeller, non-robust, MEDIUM) rtcIntersect1/rtcOccluded1 and
// rtcIntersect8/16 with coherent and incoherent contexts, on the same rays in the same run.
// All threads (TBB), median of repeats, variants interleaved within each repeat.
//
//   bench_traverse [--rays N] [--repeats R] [--threads T] [--filter KERNEL] [--set camera|diffuse|shadow]
//                  [--max-leaf N] [--spatial] [--embree-quality medium|high] [--cpu-time] [SCENE ...]
// --spatial builds our BVH with spatial splits; compare it with --embree-quality high (Embree's
// spatial-split build), the like-for-like reference.
// --cpu-time (with --threads 1): the calling thread's CPU time instead of wall time.
// SCENE: a path or builtin:NAME; default: every shared scene (RS_SCENES_DIR) + builtin:materials-100.
#include <embree3/rtcore.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>
#include "bench_common.h"
#include "bvh/builder.h"
#include "bvh/stats.h"
#include "scene/ray_file.h"
#include "scenes/load_scene.h"
#include "support/shared_camera.h"
#include "traverse/embree_oracle.h"
#include "traverse/ray_sets.h"
#include "traverse/traverse.h"

using namespace rs;
using namespace rs::bench;
using namespace rs::test;

namespace {

constexpr size_t chunk = 1024;  // rays per parallel task (a multiple of 16)

struct Variant {
  std::string name;
  bool occlusion;
  Isa isa;  ///< ratios are to Embree's kernels of this ISA
  std::function<void(size_t, size_t)> run;  // traces rays [b, e)
};

// --cpu-time: with --threads 1 the loop runs on the calling thread, and its CPU time leaves
// out the time the thread spent descheduled (the shared machine's main noise).
bool use_cpu_time = false;

double seconds_of(const std::function<void(size_t, size_t)>& fn, size_t n) {
  const double c0 = use_cpu_time ? thread_cpu_seconds() : 0.0;
  auto t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), (n + chunk - 1) / chunk, [&](size_t c) { fn(c * chunk, std::min(n, (c + 1) * chunk)); });
  if (use_cpu_time) return thread_cpu_seconds() - c0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <int K, class RayHitK, class RayK>
void embree_packets(RTCScene scene, const RayBatch& rb, size_t b, size_t e, bool coherent, bool occlusion, float* out_t) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  for (size_t base = b; base < e; base += K) {
    alignas(64) int valid[K];
    alignas(64) RayHitK rh;
    RayK& r = [&]() -> RayK& {
      if constexpr (std::is_same_v<RayHitK, RayK>) return rh; else return rh.ray;
    }();
    for (int i = 0; i < K; ++i) {
      const size_t k = std::min(base + i, e - 1);
      valid[i] = base + i < e ? -1 : 0;
      r.org_x[i] = rb.ox[k]; r.org_y[i] = rb.oy[k]; r.org_z[i] = rb.oz[k]; r.tnear[i] = rb.tn[k];
      r.dir_x[i] = rb.dx[k]; r.dir_y[i] = rb.dy[k]; r.dir_z[i] = rb.dz[k]; r.tfar[i] = rb.tf[k];
      r.time[i] = 0.0f; r.mask[i] = 0xFFFFFFFFu; r.id[i] = 0; r.flags[i] = 0;
    }
    if constexpr (std::is_same_v<RayHitK, RayK>) {
      if constexpr (K == 8) rtcOccluded8(valid, scene, &ctx, &r); else rtcOccluded16(valid, scene, &ctx, &r);
    } else {
      for (int i = 0; i < K; ++i) rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      if constexpr (K == 8) rtcIntersect8(valid, scene, &ctx, &rh); else rtcIntersect16(valid, scene, &ctx, &rh);
    }
    (void)occlusion;
    for (int i = 0; i < K && base + i < e; ++i) out_t[base + i] = r.tfar[i];
  }
}

}  // namespace

static int bench_main(int argc, char** argv) {
  size_t n = 1 << 20;
  int repeats = 5, threads = 0;
  std::vector<std::string> scenes;
  std::string filter, set_filter;
  BuildConfig build;
  CLI::App app{"Traversal benchmark: our kernels against Embree rtcIntersect1/8/16 on the same rays"};
  app.add_option("--filter", filter, "only kernels whose name contains this");
  app.add_option("--max-leaf", build.max_leaf_size, "BVH leaf size limit")->check(CLI::Range(1, 32));
  app.add_flag("--spatial", build.spatial_splits, "build with spatial splits");
  RTCBuildQuality embree_quality = RTC_BUILD_QUALITY_MEDIUM;
  app.add_option("--embree-quality", embree_quality, "Embree's build: medium (its default, binned SAH) or high (spatial splits)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, RTCBuildQuality>{{"medium", RTC_BUILD_QUALITY_MEDIUM},
                                                                                 {"high", RTC_BUILD_QUALITY_HIGH}}));
  app.add_option("--triangle", build.triangle_test, "our triangle test: watertight or moller")
      ->transform(CLI::CheckedTransformer(std::map<std::string, TriangleTest>{{"watertight", TriangleTest::watertight},
                                                                              {"moller", TriangleTest::moller}}));
  app.add_flag("--cpu-time", use_cpu_time, "the calling thread's CPU time (needs --threads 1)");
  bool single_pass = false;
  std::string dump_dir, ref_filter;
  app.add_option("--ref-filter", ref_filter, "only the Embree references whose name contains this (the others' ratios read 0)");
  app.add_option("--dump-rays", dump_dir, "also write each set as DIR/<scene>-<set>.rays (for peer kernels, e.g. tinybvh-bench)");
  app.add_flag("--single-pass", single_pass, "trace each set once per variant, no warm-up or checks (instruction counts under callgrind)");
  add_common_options(app, n, repeats, threads, set_filter, scenes);
  CLI11_PARSE(app, argc, argv);
  if (scenes.empty()) scenes = default_scenes();
  std::unique_ptr<tbb::global_control> gc;
  if (use_cpu_time && threads != 1) {
    std::fprintf(stderr, "--cpu-time needs --threads 1\n");
    return 2;
  }
  if (threads > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);

  std::printf("| scene | rays | kernel | Mrays/s (median) | x Embree default | x Embree robust | Mrays/s (best) | nodes/ray | tris/ray |\n"
              "|---|---|---|---:|---:|---:|---:|---:|---:|\n");
  // Embree per ISA: "isa=avx2" forces its AVX2 kernels; the AVX-512 row uses its own choice.
  std::vector<Isa> isas{Isa::avx2};
  if (cpu_supports(Isa::avx512)) isas.push_back(Isa::avx512);
  for (const std::string& spec : scenes) {
    Scene scene = load_shared_scene(spec);  // the meta.json camera: interiors seen from inside
    const std::string name = std::filesystem::path(spec).stem().string();
    const Bvh8 bvh = build_bvh8(scene.mesh, build);
    // emb[isa][robust]
    std::unique_ptr<EmbreeScene> emb[3][2];
    for (Isa isa : isas)
      for (int robust = 0; robust < 2; ++robust)
        emb[int(isa)][robust] = std::make_unique<EmbreeScene>(scene.mesh, robust != 0, embree_quality,
                                                              isa == Isa::avx2 ? "isa=avx2" : nullptr);
    const EmbreeScene& native = *emb[int(isas.back())][0];
    std::vector<std::pair<std::string, RayBatch>> sets = ray_sets(scene, native, n);
    for (auto& set : sets) {
      // named references, not a structured binding: lambdas below capture rb, which clang 14
      // does not allow for bindings (C++20 does; GCC accepts it)
      const auto& set_name = set.first;
      auto& rb = set.second;
      rb.finish();
      if (!dump_dir.empty()) write_rays(dump_dir + "/" + name + "-" + set_name + ".rays", rb.rays);
      if (rb.size() == 0 || (!set_filter.empty() && set_name != set_filter)) continue;
      const size_t m = rb.size();
      HitBatch hb(m);
      std::vector<uint8_t> occ(m);
      std::vector<float> tout(m);
      const RaySoA rs = rb.soa();
      std::vector<Variant> vs;
      // references first: Embree default and robust, closest and any hit, per ISA
      for (Isa isa : isas)
        for (int robust = 0; robust < 2; ++robust) {
          const EmbreeScene& e = *emb[int(isa)][robust];
          const std::string label = std::string("embree ") + isa_name(isa) + (robust ? " robust" : "");
          vs.push_back({label + " Intersect1", false, isa, [&](size_t b, size_t en) {
                          for (size_t i = b; i < en; ++i) tout[i] = e.intersect(rb.rays[i]).t;
                        }});
          vs.push_back({label + " Occluded1", true, isa, [&](size_t b, size_t en) {
                          for (size_t i = b; i < en; ++i) occ[i] = e.occluded(rb.rays[i]);
                        }});
        }
      size_t n_refs = vs.size();
      auto ours = [&](const char* label, Kernel k, Isa isa) {
        if (!kernel_available(k, isa)) return;
        vs.push_back({std::string(label), false, isa, [&, k, isa](size_t b, size_t e) {
                        HitSoA h = hb.soa();
                        RaySoA r{rs.org_x + b, rs.org_y + b, rs.org_z + b, rs.dir_x + b, rs.dir_y + b, rs.dir_z + b,
                                 rs.tnear + b, rs.tfar + b};
                        intersect_stream(k, isa, bvh, r, nullptr, e - b, HitSoA{h.t + b, h.u + b, h.v + b, h.prim + b});
                      }});
        vs.push_back({std::string(label) + " occl", true, isa, [&, k, isa](size_t b, size_t e) {
                        RaySoA r{rs.org_x + b, rs.org_y + b, rs.org_z + b, rs.dir_x + b, rs.dir_y + b, rs.dir_z + b,
                                 rs.tnear + b, rs.tfar + b};
                        occluded_stream(k, isa, bvh, r, nullptr, e - b, occ.data() + b);
                      }});
      };
      for (bool coherent : {false, true}) {
        const std::string ctx = coherent ? " coherent" : " incoherent";
        const Isa isa = isas.back();
        vs.push_back({"embree Intersect8" + ctx, false, isa, [&, coherent](size_t b, size_t e) {
                        embree_packets<8, RTCRayHit8, RTCRay8>(native.scene(), rb, b, e, coherent, false, tout.data());
                      }});
        if (isa == Isa::avx512)
          vs.push_back({"embree Intersect16" + ctx, false, isa, [&, coherent](size_t b, size_t e) {
                          embree_packets<16, RTCRayHit16, RTCRay16>(native.scene(), rb, b, e, coherent, false, tout.data());
                        }});
      }
      if (isas.back() == Isa::avx512)
        vs.push_back({"embree Occluded16 incoherent", true, Isa::avx512, [&](size_t b, size_t e) {
                        embree_packets<16, RTCRay16, RTCRay16>(native.scene(), rb, b, e, false, true, tout.data());
                      }});
      for (Kernel k : {Kernel::single, Kernel::packet8, Kernel::packet16, Kernel::drst, Kernel::orst})
        for (Isa isa : isas) ours((std::string(kernel_name(k)) + " " + isa_name(isa)).c_str(), k, isa);

      if (!ref_filter.empty()) {
        std::vector<Variant> kept;
        for (size_t v = 0; v < n_refs; ++v)
          if (vs[v].name.find(ref_filter) != std::string::npos) kept.push_back(vs[v]);
        const size_t kept_refs = kept.size();
        kept.insert(kept.end(), vs.begin() + ptrdiff_t(n_refs), vs.end());
        n_refs = kept_refs;
        vs = kept;
      }
      if (!filter.empty()) {
        // keep the Embree single-ray references (ratios) plus the matching variants
        std::vector<Variant> kept(vs.begin(), vs.begin() + ptrdiff_t(n_refs));
        for (size_t v = n_refs; v < vs.size(); ++v)
          if (vs[v].name.find(filter) != std::string::npos) kept.push_back(vs[v]);
        vs = kept;
      }
      std::vector<std::vector<double>> secs(vs.size());
      if (single_pass) {
        for (size_t v = 0; v < vs.size(); ++v) seconds_of(vs[v].run, m);
        continue;
      }
      for (size_t v = 0; v < vs.size(); ++v) seconds_of(vs[v].run, std::min(m, size_t(65536)));  // warm up
      for (int r = 0; r < repeats; ++r)
        for (size_t v = 0; v < vs.size(); ++v) secs[v].push_back(seconds_of(vs[v].run, m));
      auto median = [](std::vector<double> x) { std::sort(x.begin(), x.end()); return x[x.size() / 2]; };
      // fraction of rays occluded per occlusion variant (on stderr: a check that the
      // kernels being compared do the same work)
      for (size_t v = 0; v < vs.size(); ++v) {
        if (!vs[v].occlusion || vs[v].name.find("Occluded16") != std::string::npos) continue;
        std::fill(occ.begin(), occ.end(), uint8_t(0));
        seconds_of(vs[v].run, m);
        size_t k = 0;
        for (uint8_t o : occ) k += o != 0;
        std::fprintf(stderr, "%s %s %s: %.4f occluded\n", name.c_str(), set_name.c_str(), vs[v].name.c_str(), double(k) / double(m));
      }
      TraversalStats st_i, st_o;
      for (size_t b = 0; b < m; b += chunk) {
        const size_t e = std::min(m, b + chunk);
        HitSoA h = hb.soa();
        RaySoA r{rs.org_x + b, rs.org_y + b, rs.org_z + b, rs.dir_x + b, rs.dir_y + b, rs.dir_z + b, rs.tnear + b, rs.tfar + b};
        intersect_stream(Kernel::single, bvh, r, nullptr, e - b, HitSoA{h.t + b, h.u + b, h.v + b, h.prim + b}, &st_i);
        occluded_stream(Kernel::single, bvh, r, nullptr, e - b, occ.data() + b, &st_o);
      }
      auto best = [](const std::vector<double>& x) { return *std::min_element(x.begin(), x.end()); };
      // reference seconds: [isa][robust][occlusion]
      double ref[3][2][2] = {};
      for (size_t v = 0; v < n_refs; ++v)
        ref[int(vs[v].isa)][vs[v].name.find("robust") != std::string::npos][vs[v].occlusion] = median(secs[v]);
      for (size_t v = 0; v < vs.size(); ++v) {
        const double s = median(secs[v]);
        const bool single = vs[v].name.rfind("single", 0) == 0;
        const TraversalStats& st = vs[v].occlusion ? st_o : st_i;
        char nodes[32] = "", tris[32] = "";
        if (single) {
          std::snprintf(nodes, sizeof nodes, "%.1f", st.nodes_per_ray());
          std::snprintf(tris, sizeof tris, "%.1f", st.tris_per_ray());
        }
        const int i = int(vs[v].isa), o = vs[v].occlusion;
        std::printf("| %s | %s | %s | %.2f | %.2f | %.2f | %.2f | %s | %s |\n", name.c_str(), set_name.c_str(),
                    vs[v].name.c_str(), double(m) / s * 1e-6, ref[i][0][o] / s, ref[i][1][o] / s,
                    double(m) / best(secs[v]) * 1e-6, nodes, tris);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}

int main(int argc, char** argv) { return guarded_main("bench_traverse", bench_main, argc, argv); }
