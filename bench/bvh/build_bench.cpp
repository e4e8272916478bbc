// Build-time benchmark: build_bvh8 versus Embree 3 rtcCommitScene at MEDIUM and HIGH on the
// same valid triangles, for 1 and 2 threads; median of repeats. Prints a Markdown table.
//   bench_bvh_build [--repeats N] [--threads 1,2] [--soup N] [--no-embree] [--no-spatial] [--embree-isa ISA] [SCENE...]
// --no-spatial: only our object-split build and Embree MEDIUM (the SBVH and HIGH columns read 0).
// --embree-isa avx2: Embree's device config isa=avx2 (our builder has one code path, x86-64-v3).
// SCENE is anything rs::load_scene accepts; without SCENE, the shared scenes and
// builtin:materials-100 are used (unloadable ones are reported and skipped).
#include <embree3/rtcore.h>
#include <sys/resource.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>
#include "bvh/builder.h"
#include "bvh/stats.h"
#include "bvh/test_meshes.h"
#include "core/timer.h"
#include "scenes/load_scene.h"

namespace {
using namespace rs;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double peak_rss_gib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / (1024.0 * 1024.0);
}

/// Process CPU seconds (user + system, all threads).
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Median wall and CPU seconds of repeated runs.
struct Timing {
  double wall = 0, cpu = 0;
};

size_t valid_count(const TriangleMesh& m) {
  size_t n = 0;
  for (size_t t = 0; t < m.indices.size() / 3; ++t) n += t >= m.valid.size() || m.valid[t];
  return n;
}

/// One timed build of ours; stats from the result if asked.
void run_ours(const TriangleMesh& m, const BuildConfig& cfg, tbb::task_arena& arena, std::vector<double>& t,
              std::vector<double>& c, Bvh8Stats* stats) {
  arena.execute([&] {
    double c0 = cpu_seconds();
    Stopwatch sw;
    Bvh8 bvh = build_bvh8(m, cfg);
    t.push_back(sw.seconds());
    c.push_back(cpu_seconds() - c0);
    if (stats) *stats = compute_stats(bvh);
  });
}

/// One timed rtcCommitScene of the valid triangles (idx) at quality q; only the commit is timed.
void run_embree(RTCDevice dev, const TriangleMesh& m, const std::vector<uint32_t>& idx, RTCBuildQuality q,
                std::vector<double>& t, std::vector<double>& c) {
  RTCScene scene = rtcNewScene(dev);
  rtcSetSceneBuildQuality(scene, q);
  RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(g, q);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.positions.size()));
  std::memcpy(v, m.positions.data(), m.positions.size() * sizeof(Vec3));
  auto* ib = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), idx.size() / 3));
  std::memcpy(ib, idx.data(), idx.size() * sizeof(uint32_t));
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  double c0 = cpu_seconds();
  Stopwatch sw;
  rtcCommitScene(scene);
  t.push_back(sw.seconds());
  c.push_back(cpu_seconds() - c0);
  rtcReleaseScene(scene);
}

/// Medians for ours, Embree MEDIUM, Embree HIGH and ours with spatial splits. The three builders run interleaved,
/// repeat by repeat, in one process and one Embree device ("threads=N" limits TBB globally
/// while the device lives), so warm-up effects (allocator, page cache) hit all alike.
void time_all(const TriangleMesh& m, int threads, int repeats, bool embree, bool spatial, const std::string& isa,
              Timing out[4], Bvh8Stats stats[2]) {
  std::vector<uint32_t> idx;
  for (size_t t = 0; t < m.indices.size() / 3; ++t)
    if (t >= m.valid.size() || m.valid[t]) idx.insert(idx.end(), &m.indices[3 * t], &m.indices[3 * t] + 3);
  std::string cfg = "threads=" + std::to_string(threads);
  if (!isa.empty()) cfg += ",isa=" + isa;
  RTCDevice dev = embree ? rtcNewDevice(cfg.c_str()) : nullptr;
  tbb::task_arena arena(threads);
  std::vector<double> t[4], c[4];
  BuildConfig sbvh;
  sbvh.spatial_splits = true;
  for (int r = 0; r < repeats; ++r) {
    run_ours(m, {}, arena, t[0], c[0], r == 0 ? &stats[0] : nullptr);
    if (spatial) run_ours(m, sbvh, arena, t[3], c[3], r == 0 ? &stats[1] : nullptr);
    if (!dev) continue;
    run_embree(dev, m, idx, RTC_BUILD_QUALITY_MEDIUM, t[1], c[1]);
    if (spatial) run_embree(dev, m, idx, RTC_BUILD_QUALITY_HIGH, t[2], c[2]);
  }
  if (dev) rtcReleaseDevice(dev);
  for (int k = 0; k < 4; ++k) out[k] = t[k].empty() ? Timing{} : Timing{median(t[k]), median(c[k])};
}

std::vector<std::string> default_scenes() {
  std::vector<std::string> out;
  const char* names[] = {"cornell-box", "modern-hall", "stanford-bunny", "sponza-dabrovic",
                         "macross-city-diorama", "cylinder-engine", "living-room-grey-white",
                         "wooden-staircase", "breakfast-room", "stanford-dragon"};
  for (const char* n : names) out.push_back(std::string(RS_SCENES_DIR) + "/" + n + "/" + n + ".glb");
  out.push_back("builtin:materials-100");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  std::vector<int> thread_counts{1, 2};
  std::vector<std::string> scenes;
  size_t soup = 0;
  bool embree = true, spatial = true;
  std::string isa;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--threads" && i + 1 < argc) {
      thread_counts.clear();
      for (const char* p = argv[++i]; *p;) {
        thread_counts.push_back(std::atoi(p));
        while (*p && *p != ',') ++p;
        if (*p) ++p;
      }
    } else if (a == "--no-embree") {
      embree = false;
    } else if (a == "--embree-isa" && i + 1 < argc) {
      isa = argv[++i];
    } else if (a == "--no-spatial") {
      spatial = false;
    } else if (a == "--soup" && i + 1 < argc) {
      soup = std::strtoull(argv[++i], nullptr, 10);
    } else {
      scenes.push_back(a);
    }
  }
  if (scenes.empty() && !soup) scenes = default_scenes();

  std::printf("| scene | tris | thr | ours ms | ours Mtris/s | Embree MEDIUM ms | ours/MEDIUM speed | CPU ms ours / MEDIUM | ours SBVH ms | Embree HIGH ms | SBVH/HIGH speed | SAH cost (SBVH) | nodes | blocks (SBVH) | MiB |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  auto run = [&](const std::string& name, const TriangleMesh& mesh, bool embree) {
    const size_t n = valid_count(mesh);
    for (int th : thread_counts) {
      Bvh8Stats st[2];
      Timing tm[4];
      time_all(mesh, th, repeats, embree, spatial, isa, tm, st);
      const Timing &ours = tm[0], &med = tm[1], &high = tm[2], &sbvh = tm[3];
      std::printf(
          "| %s | %zu | %d | %.2f | %.2f | %.2f | %.2f | %.1f / %.1f | %.2f | %.2f | %.2f | %.2f (%.2f) | %zu | %zu (%zu) | %.1f |\n",
          name.c_str(), n, th, ours.wall * 1e3, n / ours.wall * 1e-6, med.wall * 1e3, med.wall / ours.wall,
          ours.cpu * 1e3, med.cpu * 1e3, sbvh.wall * 1e3, high.wall * 1e3, high.wall / sbvh.wall, st[0].sah_cost,
          st[1].sah_cost, st[0].nodes, st[0].blocks, st[1].blocks, st[0].bytes / 1048576.0);
      std::fflush(stdout);
    }
  };
  if (soup) {
    TriangleMesh m = rs::test::random_soup(soup, 1, 1.0f, 0.002f);
    std::fprintf(stderr, "soup: peak RSS after generation %.2f GiB\n", peak_rss_gib());
    run("random-soup-" + std::to_string(soup), m, embree);
    std::fprintf(stderr, "soup: peak RSS %.2f GiB\n", peak_rss_gib());
  }
  for (const std::string& s : scenes) {
    Scene scene;
    try {
      scene = load_scene(s);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "skip %s: %s\n", s.c_str(), e.what());
      continue;
    }
    std::string name = s.rfind("builtin:", 0) == 0 ? s : std::filesystem::path(s).stem().string();
    run(name, scene.mesh, embree);
  }
  std::fprintf(stderr, "peak RSS %.2f GiB\n", peak_rss_gib());
  return 0;
}
