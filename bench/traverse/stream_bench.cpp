// Ray-stream benchmark: Mrays/s of drst and orst at stream sizes 256..16K beside our
// single-ray kernel, Embree 3 rtcIntersect1/rtcOccluded1 and its stream call
// rtcIntersect1M/rtcOccluded1M (AoS RTCRayHit, coherent and incoherent contexts), on the same
// rays in the same run (camera and diffuse: closest hit; shadow: occlusion). Every variant
// traces the whole ray set in tasks of one stream each over all threads (TBB); variants are
// interleaved within each repeat and the median is reported, with ratios to our single-ray
// kernel and to Embree. Traversal statistics come from a separate single-threaded pass.
//
//   bench_stream [--rays N] [--repeats R] [--threads T | --cpu] [--isa avx2|avx512] [--set NAME]
//                [--sizes 2048,4096] [--no-embree-1m] [--research] [--any-hit] [--spatial] [SCENE ...]
// --cpu: one thread, each variant timed by the thread's CPU time instead of wall-clock.
// --sizes: stream sizes of the stream variants; --no-embree-1m: skip rtcIntersect1M (quick runs;
// its ratio columns are then empty); --research: also every non-default DRST/ORST tuning of the
// research library (traverse/research.h) at each size; --any-hit: occlusion queries on every set
// (default: closest hit on camera and diffuse rays, occlusion on shadow rays).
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
#include <memory>
#include <string>
#include <vector>
#include "bench_common.h"
#include "bvh/builder.h"
#include "scenes/load_scene.h"
#include "support/shared_camera.h"
#include "traverse/embree_oracle.h"
#include "traverse/ray_sets.h"
#include "traverse/research.h"
#include "traverse/traverse.h"

using namespace rs;
using namespace rs::bench;
using namespace rs::test;

namespace {

std::vector<size_t> stream_sizes = {256, 1024, 2048, 4096, 8192, 16384};

struct Variant {
  std::string kernel;
  size_t stream;  ///< rays per call (0: one ray per call)
  std::function<void(size_t, size_t, TraversalStats*)> run;  ///< traces rays [b, e)
};

bool cpu_time = false;  ///< --cpu: one thread, timed by its CPU time (robust on a shared machine)

double seconds_of(const Variant& v, size_t n) {
  const size_t task = v.stream ? v.stream : 1024;
  if (cpu_time) {
    const double t0 = thread_cpu_seconds();
    for (size_t b = 0; b < n; b += task) v.run(b, std::min(n, b + task), nullptr);
    return thread_cpu_seconds() - t0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), (n + task - 1) / task,
                    [&](size_t c) { v.run(c * task, std::min(n, (c + 1) * task), nullptr); });
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Embree's stream call on rays [b, e) of a prepared AoS copy (copied per call, as a caller
/// filling its ray buffer would).
void embree_1m(RTCScene scene, const std::vector<RTCRayHit>& aos, size_t b, size_t e, bool coherent, bool occlusion) {
  thread_local std::vector<RTCRayHit> buf;
  buf.assign(aos.begin() + ptrdiff_t(b), aos.begin() + ptrdiff_t(e));
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  if (occlusion) rtcOccluded1M(scene, &ctx, &buf[0].ray, unsigned(e - b), sizeof(RTCRayHit));
  else rtcIntersect1M(scene, &ctx, buf.data(), unsigned(e - b), sizeof(RTCRayHit));
}

}  // namespace

static int bench_main(int argc, char** argv) {
  size_t n = 1 << 18;
  int repeats = 5, threads = 0;
  Isa isa = cpu_supports(Isa::avx512) ? Isa::avx512 : Isa::avx2;
  std::vector<std::string> scenes;
  std::string set_filter;
  bool embree_1m_on = true;
  bool research_on = false, any_hit = false;
  std::string isa_arg;
  CLI::App app{"Ray-stream traversal benchmark: drst/orst vs single-ray and Embree rtcIntersect1/1M"};
  app.add_option("--isa", isa_arg, "kernel ISA")->check(CLI::IsMember({"avx2", "avx512"}));
  app.add_flag("--cpu", cpu_time, "one thread, timed by its CPU time");
  app.add_flag("--no-embree-1m{false}", embree_1m_on, "skip Embree's rtcIntersect1M rows");
  app.add_flag("--research", research_on, "also the research library's DRST/ORST tunings");
  app.add_flag("--any-hit", any_hit, "occlusion queries on every ray set");
  BuildConfig build;
  app.add_flag("--spatial", build.spatial_splits, "our BVH with spatial splits (Embree's stays MEDIUM)");
  app.add_option("--sizes", stream_sizes, "stream sizes")->delimiter(',')->check(CLI::Range(1, 1 << 20));
  add_common_options(app, n, repeats, threads, set_filter, scenes);
  CLI11_PARSE(app, argc, argv);
  if (!isa_arg.empty()) isa = parse_isa(isa_arg.c_str());
  if (scenes.empty()) scenes = default_scenes();
  std::unique_ptr<tbb::global_control> gc;
  if (threads > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  std::printf("rays per set %zu, repeats %d (median), ISA %s, %s\n\n", n, repeats, isa_name(isa),
              cpu_time ? "1 thread, thread CPU time"
                       : ("wall-clock, threads " + std::to_string(threads > 0 ? threads : int(tbb::this_task_arena::max_concurrency()))).c_str());

  for (const std::string& spec : scenes) {
    Scene scene = load_shared_scene(spec);  // the meta.json camera: interiors seen from inside
    const std::string name = spec.rfind("builtin:", 0) == 0 ? spec : std::filesystem::path(spec).stem().string();
    const Bvh8 bvh = build_bvh8(scene.mesh, build);
    const EmbreeScene emb(scene.mesh, /*robust=*/false, RTC_BUILD_QUALITY_MEDIUM);
    std::vector<std::pair<std::string, RayBatch>> sets = ray_sets(scene, emb, n);

    for (auto& [set_name, rb] : sets) {
      rb.finish();
      if (rb.size() == 0 || (!set_filter.empty() && set_name != set_filter)) continue;
      const bool occl = any_hit || set_name == "shadow";
      const size_t m = rb.size();
      HitBatch hb(m);
      std::vector<uint8_t> occ(m);
      std::vector<RTCRayHit> aos(m);
      for (size_t i = 0; i < m; ++i) {
        aos[i].ray = EmbreeScene::to_rtc(rb.rays[i]);
        aos[i].hit.geomID = aos[i].hit.primID = RTC_INVALID_GEOMETRY_ID;
      }
      const RaySoA rs = rb.soa();
      std::vector<Variant> vs;
      // a stream call on rays [b, e) by id (the ids are the rays' indices); trace(ids, n, stats)
      auto stream_variant = [&](std::string name, size_t stream, auto trace) {
        vs.push_back({std::move(name), stream, [trace](size_t b, size_t e, TraversalStats* st) {
                        thread_local std::vector<uint32_t> ids;
                        ids.resize(e - b);
                        for (size_t i = b; i < e; ++i) ids[i - b] = uint32_t(i);
                        trace(ids.data(), e - b, st);
                      }});
      };
      auto ours = [&](Kernel k, size_t stream) {
        stream_variant(kernel_name(k), stream, [&, k](const uint32_t* ids, size_t n, TraversalStats* st) {
          if (occl) occluded_stream(k, isa, bvh, rs, ids, n, occ.data(), st);
          else intersect_stream(k, isa, bvh, rs, ids, n, hb.soa(), st);
        });
      };
      ours(Kernel::single, 0);
      vs.push_back({occl ? "embree Occluded1" : "embree Intersect1", 0, [&](size_t b, size_t e, TraversalStats*) {
                      if (occl)
                        for (size_t i = b; i < e; ++i) occ[i] = emb.occluded(rb.rays[i]);
                      else
                        for (size_t i = b; i < e; ++i) hb.t[i] = emb.intersect(rb.rays[i]).t;
                    }});
      const size_t first_1m = vs.size();
      for (bool coherent : {true, false})
        for (size_t s : embree_1m_on ? stream_sizes : std::vector<size_t>{})
          vs.push_back({std::string(occl ? "embree Occluded1M" : "embree Intersect1M") + (coherent ? " coh" : " incoh"), s,
                        [&, coherent](size_t b, size_t e, TraversalStats*) { embree_1m(emb.scene(), aos, b, e, coherent, occl); }});
      const size_t first_stream = vs.size();
      for (Kernel k : {Kernel::drst, Kernel::orst})
        for (size_t s : stream_sizes) ours(k, s);
      if (research_on)
        for (const research::StreamVariant& sv : research::stream_variants())
          if (sv.isa == isa)
            for (size_t s : stream_sizes)
              stream_variant(sv.name.substr(0, sv.name.rfind(' ')), s, [&, sv](const uint32_t* ids, size_t n, TraversalStats* st) {
                if (occl) sv.occluded(bvh, rs, ids, n, occ.data(), st);
                else sv.intersect(bvh, rs, ids, n, hb.soa(), st);
              });

      // time: warm-up, then repeats with the variants interleaved
      std::vector<std::vector<double>> secs(vs.size());
      for (const Variant& v : vs) seconds_of(v, std::min(m, size_t(32768)));
      for (int r = 0; r < repeats; ++r)
        for (size_t v = 0; v < vs.size(); ++v) secs[v].push_back(seconds_of(vs[v], m));
      auto median = [](std::vector<double> x) { std::sort(x.begin(), x.end()); return x[x.size() / 2]; };
      std::vector<double> mrays(vs.size());
      for (size_t v = 0; v < vs.size(); ++v) mrays[v] = double(m) / median(secs[v]) * 1e-6;

      // statistics, one thread
      std::vector<TraversalStats> stats(vs.size());
      for (size_t v : std::vector<size_t>{0}) vs[v].run(0, m, &stats[v]);
      for (size_t v = first_stream; v < vs.size(); ++v)
        for (size_t b = 0; b < m; b += vs[v].stream) vs[v].run(b, std::min(m, b + vs[v].stream), &stats[v]);

      std::printf("### %s, %s rays (%s), %zu rays\n\n", name.c_str(), set_name.c_str(),
                  occl ? "occlusion" : "closest hit", m);
      std::printf("| kernel | stream | Mrays/s | x single | x Embree 1 | x Embree 1M coh | x Embree 1M incoh | rays/node visit | nodes/ray | tris/ray |\n");
      std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
      for (size_t v = 0; v < vs.size(); ++v) {
        const Variant& x = vs[v];
        size_t si = 0;
        while (x.stream && stream_sizes[si] != x.stream) ++si;
        const bool have_1m = first_stream > first_1m;
        const double coh = have_1m ? mrays[first_1m + si] : 0.0;
        const double incoh = have_1m ? mrays[first_1m + stream_sizes.size() + si] : 0.0;
        char st[96] = " | | |";
        if (v == 0 || v >= first_stream)
          std::snprintf(st, sizeof st, " | %.1f | %.1f | %.1f |", stats[v].rays_per_node_visit(), stats[v].nodes_per_ray(),
                        stats[v].tris_per_ray());
        char ratios[96] = " | |";
        if (x.stream && have_1m) std::snprintf(ratios, sizeof ratios, " | %.2f | %.2f", mrays[v] / coh, mrays[v] / incoh);
        std::printf("| %s%s | %s | %.2f | %.2f | %.2f%s%s\n", x.kernel.c_str(), v == 0 ? std::string(" ").append(isa_name(isa)).c_str() : "",
                    x.stream ? std::to_string(x.stream).c_str() : "1", mrays[v], mrays[v] / mrays[0], mrays[v] / mrays[1],
                    ratios, st);
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  return 0;
}

int main(int argc, char** argv) { return guarded_main("bench_stream", bench_main, argc, argv); }
