// What the reference tests share: where the scenes and references live, the manifest, the
// settings every comparison renders with, and the two-seed render.
#pragma once
#include <gtest/gtest.h>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>
#include "bvh/builder.h"
#include "integrator/render.h"
#include "scene/load_scene.h"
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

inline const char* mode_label(RenderMode m) { return mode_name(m); }

struct LoadedScene {
  Scene scene;
  Bvh8 bvh;
  explicit LoadedScene(Scene s) : scene(std::move(s)), bvh(build_bvh8(scene.mesh)) {}
};

/// Renders of raystream's side: this many seeds, so that each pixel's variance estimate has 3
/// degrees of freedom (two seeds give one, and blocks whose noise sits in a few edge pixels
/// then get heavy-tailed z-scores).
constexpr int test_seeds = 4;

/// Renders with settings s at seeds 1 .. test_seeds.
inline std::vector<Film> render_seeds(const LoadedScene& l, RenderSettings s) {
  std::vector<Film> out;
  for (int k = 1; k <= test_seeds; ++k) {
    s.seed = uint32_t(k);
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
