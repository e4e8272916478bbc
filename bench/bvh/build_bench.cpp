// Build-time benchmark: build_bvh8 versus Embree 3 rtcCommitScene at MEDIUM and HIGH on the
// same valid triangles, for 1 and 2 threads; median of repeats. Prints a Markdown table.
//   bench_bvh_build [--repeats N] [--threads 1,2] [--soup N] [--no-embree] [SCENE...]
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
#include "scene/load_scene.h"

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

size_t valid_count(const TriangleMesh& m) {
  size_t n = 0;
  for (size_t t = 0; t < m.indices.size() / 3; ++t) n += t >= m.valid.size() || m.valid[t];
  return n;
}

double time_ours(const TriangleMesh& m, int threads, int repeats, Bvh8Stats* stats) {
  std::vector<double> t;
  tbb::task_arena arena(threads);
  for (int r = 0; r < repeats; ++r) {
    arena.execute([&] {
      Stopwatch sw;
      Bvh8 bvh = build_bvh8(m);
      t.push_back(sw.seconds());
      if (stats && r == 0) *stats = compute_stats(bvh);
    });
  }
  return median(t);
}

double time_embree(const TriangleMesh& m, int threads, RTCBuildQuality q, int repeats) {
  std::string cfg = "threads=" + std::to_string(threads);
  RTCDevice dev = rtcNewDevice(cfg.c_str());
  std::vector<uint32_t> idx;
  for (size_t t = 0; t < m.indices.size() / 3; ++t)
    if (t >= m.valid.size() || m.valid[t]) idx.insert(idx.end(), &m.indices[3 * t], &m.indices[3 * t] + 3);
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    RTCScene scene = rtcNewScene(dev);
    rtcSetSceneBuildQuality(scene, q);
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(g, q);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m.positions.size()));
    std::memcpy(v, m.positions.data(), m.positions.size() * sizeof(Vec3));
    auto* ib = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), idx.size() / 3));
    std::memcpy(ib, idx.data(), idx.size() * sizeof(uint32_t));
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    Stopwatch sw;
    rtcCommitScene(scene);
    t.push_back(sw.seconds());
    rtcReleaseScene(scene);
  }
  rtcReleaseDevice(dev);
  return median(t);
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
  bool embree = true;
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
    } else if (a == "--soup" && i + 1 < argc) {
      soup = std::strtoull(argv[++i], nullptr, 10);
    } else {
      scenes.push_back(a);
    }
  }
  if (scenes.empty() && !soup) scenes = default_scenes();

  std::printf("| scene | tris | thr | ours ms | ours Mtris/s | Embree MEDIUM ms | Embree HIGH ms | ours/MEDIUM speed | ours/HIGH speed | SAH cost | nodes | blocks | MiB |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  auto run = [&](const std::string& name, const TriangleMesh& mesh, bool embree) {
    const size_t n = valid_count(mesh);
    for (int th : thread_counts) {
      Bvh8Stats st;
      double ours = time_ours(mesh, th, repeats, &st);
      double med = embree ? time_embree(mesh, th, RTC_BUILD_QUALITY_MEDIUM, repeats) : 0;
      double high = embree ? time_embree(mesh, th, RTC_BUILD_QUALITY_HIGH, repeats) : 0;
      std::printf("| %s | %zu | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %zu | %zu | %.1f |\n", name.c_str(), n,
                  th, ours * 1e3, n / ours * 1e-6, med * 1e3, high * 1e3, embree ? med / ours : 0.0,
                  embree ? high / ours : 0.0, st.sah_cost, st.nodes, st.blocks, st.bytes / 1048576.0);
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
