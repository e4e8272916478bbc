// What the reference tests share: where the scenes and references live, the manifest, the
// knobs every comparison reads, and the renders of several seeds.
#pragma once
#include <gtest/gtest.h>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>
#include "bvh/builder.h"
#include "image/exr_io.h"
#include "integrator/render.h"
#include "scenes/load_scene.h"
#include "simd/isa.h"

namespace rs::test {

inline std::string reference_dir() { return RS_REFERENCE_DIR; }
inline std::string scenes_dir() { return reference_dir() + "/scenes"; }
inline std::string refs_dir() { return reference_dir() + "/refs"; }

/// One line of scenes/manifest.txt (make_scenes.py writes it; README.md explains the columns).
struct ManifestRow {
  std::string name, lighting;
  int width = 0, height = 0, cycles_spp = 0, raystream_spp = 0;
};

inline std::vector<ManifestRow> read_manifest() {
  std::vector<ManifestRow> rows;
  std::ifstream in(scenes_dir() + "/manifest.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    ManifestRow r;
    if (ss >> r.name >> r.width >> r.height >> r.lighting >> r.cycles_spp >> r.raystream_spp) rows.push_back(r);
    else ADD_FAILURE() << "manifest.txt: bad line '" << line << "'";
  }
  return rows;
}

inline std::optional<ManifestRow> manifest_row(const std::string& name) {
  for (const ManifestRow& r : read_manifest())
    if (r.name == name) return r;
  return std::nullopt;
}

/// A whole number from the environment (experiments, README), else fallback.
inline int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}
/// RS_REFERENCE_MAX_DEPTH overrides the path depth (64, as the references) to show that a
/// changed setting fails; RS_REFERENCE_SPP_SCALE multiplies the sample counts.
inline int reference_max_depth() { return env_int("RS_REFERENCE_MAX_DEPTH", 64); }
inline int spp_scale() { return std::max(1, env_int("RS_REFERENCE_SPP_SCALE", 1)); }

/// Mean of films (same size).
inline Film mean_of(const std::vector<Film>& films) {
  Film m(films.at(0).width, films.at(0).height);
  for (const Film& f : films)
    for (size_t i = 0; i < m.rgb.size(); ++i) m.rgb[i] += f.rgb[i] / float(films.size());
  return m;
}

/// With RS_REFERENCE_DUMP=DIR, writes DIR/NAME.test.exr and DIR/NAME.ref.exr (the seed means)
/// for looking at a disagreement.
inline void dump_pair(const std::string& name, const std::vector<Film>& test, const std::vector<Film>& ref) {
  const char* dir = std::getenv("RS_REFERENCE_DUMP");
  if (!dir || !*dir) return;
  write_exr(std::string(dir) + "/" + name + ".test.exr", mean_of(test));
  write_exr(std::string(dir) + "/" + name + ".ref.exr", mean_of(ref));
}

struct LoadedScene {
  Scene scene;
  Bvh8 bvh;
  explicit LoadedScene(Scene s) : scene(std::move(s)), bvh(build_bvh8(scene.mesh)) {}
};

/// Renders of raystream's side: this many seeds (of few samples each), so that each pixel's
/// variance estimate has 7 degrees of freedom. With two seeds (one degree), blocks whose noise
/// sits in a few edge pixels get heavy-tailed z-scores; with 8 seeds and 1000+ blocks per image,
/// renders of raystream against raystream (RS_REFERENCE_SEED_BASE) stay well under 1 % (README).
constexpr int test_seeds = 8;

/// Renders with settings s at seeds base + 1 .. base + test_seeds; RS_REFERENCE_SEED_BASE sets
/// base (default 0), for measuring how often pure noise fails a comparison.
inline std::vector<Film> render_seeds(const LoadedScene& l, RenderSettings s) {
  std::vector<Film> out;
  const int base = env_int("RS_REFERENCE_SEED_BASE", 0);
  for (int k = 1; k <= test_seeds; ++k) {
    s.seed = uint32_t(base + k);
    out.push_back(render(l.scene, l.bvh, s).film);
  }
  return out;
}

inline std::vector<const Film*> pointers(const std::vector<Film>& films) {
  std::vector<const Film*> p;
  for (const Film& f : films) p.push_back(&f);
  return p;
}

/// Packet and stream modes shade 8 or 16 wide.
inline bool mode_runs_here(RenderMode m) { return m == RenderMode::single || cpu_supports(Isa::avx2); }

}  // namespace rs::test
