// Every reference scene (scenes/, made by make_scenes.py) rendered by raystream in each mode
// agrees with Blender Cycles (refs/, rendered by render_cycles.py) within the noise of both:
// the image mean per channel within 0.5 % (and, where Cycles' closures match exactly, within
// 4 sigma), and at most 1 % of 8x8 block-channels beyond 3 sigma, sigma estimated from the
// seeds of each side (noise_compare.h).
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>
#include "noise_compare.h"
#include "reference_util.h"

namespace rs::test {
namespace {

const char* const scene_names[] = {"cornell", "lambert",  "ggx-r10",  "ggx-r30", "glass-smooth",
                                   "glass-rough", "textured", "envmap", "emitters"};

/// Scenes whose closures Cycles 3.4 only approximates (README.md): rough glass, where Cycles
/// takes the Fresnel term of the macro normal. They are held to the acceptance bounds only;
/// the others also to a mean within 4 sigma of its noise, which catches smaller errors (a
/// path depth of 8 instead of 64 darkens the Cornell box by 0.3 %, 7 sigma).
bool approximate_match(const std::string& name) { return name == "glass-rough"; }

TEST(CyclesManifest, ListsExactlyTheTestedScenes) {
  std::set<std::string> listed, tested(std::begin(scene_names), std::end(scene_names));
  for (const ManifestRow& r : read_manifest()) listed.insert(r.name);
  EXPECT_EQ(listed, tested) << "scenes/manifest.txt and scene_names disagree";
}

/// Render settings of a manifest row (lighting: sky:SCALE, env:FILE:SCALE or none).
RenderSettings settings_for(const ManifestRow& row, const Scene& scene, RenderMode mode) {
  RenderSettings s;
  s.width = row.width;
  s.height = row.height;
  s.spp = row.raystream_spp * spp_scale();
  s.max_depth = reference_max_depth();
  s.mode = mode;
  const size_t colon = row.lighting.find(':');
  const std::string kind = row.lighting.substr(0, colon);
  if (kind == "sky") {
    EXPECT_TRUE(scene.lights.empty()) << "a sky scene must have no emitters (raystream lights it only then)";
    s.env_scale = std::stof(row.lighting.substr(colon + 1));
  } else if (kind == "env") {
    const size_t second = row.lighting.find(':', colon + 1);
    s.env_map = scenes_dir() + "/" + row.lighting.substr(colon + 1, second - colon - 1);
    s.env_scale = std::stof(row.lighting.substr(second + 1));
  } else {
    EXPECT_EQ(kind, "none");
    EXPECT_FALSE(scene.lights.empty()) << "a scene without sky or map needs emitters";
  }
  return s;
}

class CyclesReference : public ::testing::TestWithParam<std::tuple<const char*, RenderMode>> {};

TEST_P(CyclesReference, AgreesWithinNoise) {
  const auto [name, mode] = GetParam();
  if (!mode_runs_here(mode)) GTEST_SKIP() << mode_name(mode) << " mode needs AVX2; " << name << " not compared";
  const std::optional<ManifestRow> row = manifest_row(name);
  ASSERT_TRUE(row) << name << " is not in scenes/manifest.txt";
  const LoadedScene l(load_scene(scenes_dir() + "/" + name + ".gltf"));
  ASSERT_TRUE(l.scene.has_camera);
  const RenderSettings s = settings_for(*row, l.scene, mode);
  const std::vector<Film> t = render_seeds(l, s);
  std::vector<Film> r;
  for (int seed : {1, 2}) {
    r.push_back(read_exr(refs_dir() + "/" + name + ".seed" + std::to_string(seed) + ".exr"));
    ASSERT_EQ(r.back().width, s.width);
    ASSERT_EQ(r.back().height, s.height);
  }
  dump_pair(std::string(name) + "." + mode_name(mode), t, r);
  // the references are half floats (render_cycles.py): 10 mantissa bits
  const ImageComparison c = compare_within_noise(pointers(t), pointers(r), 8, nullptr, 10);
  std::printf("%s, %s mode, %d spp x %d seeds (Cycles %d x 2), depth %d\n%s\n", name, mode_name(mode), s.spp,
              test_seeds, row->cycles_spp, s.max_depth, c.describe().c_str());
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_LT(std::fabs(c.relative(ch)), 0.005) << "image mean, channel " << "RGB"[ch];
    // the check must be able to see a 0.5 % difference through the noise of both sides
    EXPECT_LT(c.relative_sigma(ch), 0.005 / 4) << "too noisy to test the mean, channel " << "RGB"[ch];
    if (!approximate_match(name)) {
      EXPECT_LT(std::fabs(c.relative(ch)) / c.relative_sigma(ch), 4.0)
          << "channel " << "RGB"[ch] << ": the mean is off by more than its noise";
    }
  }
  EXPECT_LE(c.beyond_fraction(), 0.01) << c.describe();
}

std::string param_name(const ::testing::TestParamInfo<CyclesReference::ParamType>& info) {
  std::string n = std::string(std::get<0>(info.param)) + "_" + mode_name(std::get<1>(info.param));
  for (char& ch : n)
    if (ch == '-') ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Scenes, CyclesReference,
                         ::testing::Combine(::testing::ValuesIn(scene_names),
                                            ::testing::Values(RenderMode::single, RenderMode::packet,
                                                              RenderMode::stream)),
                         param_name);

}  // namespace
}  // namespace rs::test
