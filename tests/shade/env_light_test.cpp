// Environment light distribution: the pdf integrates to 1 over the sphere, samples follow the
// pdf (chi-square over pixels), sample_env and env_pdf / env_radiance agree, all-zero rows
// and maps are handled, the 8- and 16-wide samplers match the scalar one (a width this run
// does not cover is a skip naming it), and ShadingData splits light selection between the
// environment and the area lights. A constant sky's next-event estimation is cosine-weighted
// about the surface and its pdf is the one misses weight against.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>
#include "shade/env_sample.h"
#include "shade/shading_data.h"
#include "env_draw.h"
#include "shade_scene_util.h"
#include "simd/isa.h"

using namespace rs;

namespace {

constexpr double pi = 3.14159265358979323846;

/// A w x h map with random radiance, two black rows and a bright patch.
EnvLight test_map(int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.05f, 1.0f);
  std::vector<float> rgb(size_t(w) * h * 3);
  for (float& x : rgb) x = U(rng);
  for (int y : {1, h / 2})
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) rgb[(size_t(y) * w + x) * 3 + c] = 0.0f;
  for (int c = 0; c < 3; ++c) rgb[(size_t(h / 3) * w + w / 4) * 3 + c] = 200.0f;
  return EnvLight(w, h, std::move(rgb), 2.0f);
}

Vec3 dir_of(double u, double v) {
  const double phi = (u - 0.5) * 2 * pi, theta = v * pi;
  return Vec3(float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)), float(-std::sin(theta) * std::cos(phi)));
}

/// Pixel of a direction by the documented mapping.
int pixel_of(Vec3 d, int w, int h) {
  d = normalize(d);
  const double u = std::atan2(double(d.x), double(-d.z)) / (2 * pi) + 0.5, v = std::acos(double(d.y)) / pi;
  return std::clamp(int(v * h), 0, h - 1) * w + std::clamp(int(u * w), 0, w - 1);
}

template <int W>
std::vector<EnvSample<1>> draw(const EnvLightView& view, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  std::vector<EnvSample<1>> out;
  for (int i = 0; i < n; i += W) {
    alignas(64) float a[W], b[W];
    for (int k = 0; k < W; ++k) a[k] = U(rng), b[k] = U(rng);
    EnvSample<W> s = sample_env<W>(view, loadu<W>(a), loadu<W>(b));
    for (int k = 0; k < W; ++k)
      out.push_back({Vec3v<1>(s.dir.lane3(k)), Vec3v<1>(s.radiance.lane3(k)), lane(s.pdf, k)});
  }
  return out;
}

}  // namespace

TEST(EnvLight, PdfIntegratesToOneOverTheSphere) {
  const EnvLight env = test_map(24, 12, 1);
  // Midpoint quadrature in (u, v), 8x finer than the map: dω = 2π² sin(theta) du dv.
  const int nu = 24 * 8, nv = 12 * 8;
  double sum = 0;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = (i + 0.5) / nu, v = (j + 0.5) / nv;
      sum += env.pdf(dir_of(u, v)) * 2 * pi * pi * std::sin(v * pi) / (double(nu) * nv);
    }
  EXPECT_NEAR(sum, 1.0, 1e-3);
  // Monte Carlo with uniform sphere directions: E[pdf] = 1 / 4π.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int n = 200000;
  double mc = 0;
  for (int k = 0; k < n; ++k) {
    const double z = 1 - 2 * U(rng), r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * pi * U(rng);
    mc += env.pdf(Vec3(float(r * std::cos(phi)), float(z), float(r * std::sin(phi))));
  }
  EXPECT_NEAR(mc / n * 4 * pi, 1.0, 0.03);
}

TEST(EnvLight, SamplesFollowThePdf) {
  const int w = 16, h = 8;
  const EnvLight env = test_map(w, h, 3);
  const EnvLightView view = env.view();
  const int n = 400000;
  std::vector<double> count(size_t(w) * h, 0.0);
  for (const EnvSample<1>& s : draw<1>(view, n, 4)) count[pixel_of(s.dir.lane3(0), w, h)] += 1;
  // Chi-square over pixels: expected share of a pixel = func / (integral * w * h); black rows
  // must get no samples at all.
  double chi2 = 0;
  int dof = -1;
  for (int p = 0; p < w * h; ++p) {
    const double expected = n * view.func[p] / (double(view.integral) * w * h);
    if (expected == 0.0) {
      EXPECT_EQ(count[p], 0.0) << "pixel " << p;
      continue;
    }
    ASSERT_GT(expected, 5.0);
    chi2 += (count[p] - expected) * (count[p] - expected) / expected;
    ++dof;
  }
  // mean dof, sd sqrt(2 dof): 5 sd is far beyond chance for this fixed seed
  EXPECT_LT(chi2, dof + 5.0 * std::sqrt(2.0 * dof)) << "dof " << dof;
}

TEST(EnvLight, SampleAgreesWithPdfAndRadiance) {
  const EnvLight env = test_map(32, 16, 5);
  const EnvLightView view = env.view();
  int mismatched = 0;
  const std::vector<EnvSample<1>> samples = draw<1>(view, 20000, 6);
  for (const EnvSample<1>& s : samples) {
    const Vec3 d = s.dir.lane3(0);
    ASSERT_NEAR(length(d), 1.0f, 1e-5f);
    ASSERT_GT(s.pdf, 0.0f);
    // A sample on a pixel edge can map back into the neighbour pixel; count those.
    const float p = env.pdf(d);
    const bool same = std::fabs(p - s.pdf) <= 2e-3f * s.pdf && env.radiance(d).y == s.radiance.y;
    mismatched += !same;
  }
  EXPECT_LT(mismatched, int(samples.size() / 1000));
}

TEST(EnvLight, ZeroRowsAndBlackMapsAreHandled) {
  std::vector<float> rgb(4 * 3 * 3, 0.0f);
  const EnvLight black(4, 3, rgb);
  EXPECT_TRUE(black.black());
  EXPECT_EQ(black.pdf(Vec3(0, 1, 0.2f)), 0.0f);
  EXPECT_EQ(black.radiance_integral(), 0.0f);
  EXPECT_TRUE(EnvLight().black());
  EXPECT_EQ(EnvLight().radiance(Vec3(1, 0, 0)).x, 0.0f);
  // one lit pixel: every sample lands on it
  for (int c = 0; c < 3; ++c) rgb[(1 * 4 + 2) * 3 + c] = 1.0f;
  const EnvLight one(4, 3, rgb);
  for (const EnvSample<1>& s : draw<1>(one.view(), 1000, 7)) {
    ASSERT_EQ(pixel_of(s.dir.lane3(0), 4, 3), 1 * 4 + 2);
    ASSERT_EQ(s.radiance.x, 1.0f);
  }
}

TEST(EnvLight, ConstantIsNearlyUniformAndIntegratesItsRadiance) {
  const EnvLight env = EnvLight::constant(Vec3(0.5f, 1.0f, 1.5f));
  EXPECT_NEAR(env.radiance_integral(), 4 * pi, 1e-3 * 4 * pi);  // average radiance 1 over 4π sr
  EXPECT_EQ(env.radiance(Vec3(0.3f, -0.9f, 0.1f)).z, 1.5f);
  // away from the poles the pdf is within a few percent of uniform 1 / 4π
  for (double v : {0.1, 0.3, 0.5, 0.8}) EXPECT_NEAR(env.pdf(dir_of(0.37, v)) * 4 * pi, 1.0, 0.05) << v;
}

TEST(EnvLight, ConstantSkyNeeIsCosineWeightedAboutTheSurface) {
  const EnvLight env = EnvLight::constant(Vec3(0.5f, 1.0f, 1.5f));
  EnvLightView view = env.view();
  ASSERT_TRUE(view.constant);
  view.select_prob = 0.4f;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (const Vec3 up_raw : {Vec3(0, 1, 0), Vec3(0, 0, -1), Vec3(0.3f, -0.5f, 0.81f)}) {
    const Vec3 up = normalize(up_raw);
    const Vec3v<1> upv(up);
    const int n = 200000;
    double sum_cos = 0, sum_cos2 = 0, sum_side = 0;
    const Vec3 side = normalize(cross(up, Vec3(0.6f, 0.7f, 0.2f)));  // a tangent: azimuths must average out
    for (int k = 0; k < n; ++k) {
      const EnvSample<1> s = sample_env_nee<1>(view, upv, U(rng), U(rng));
      const Vec3 d = s.dir.lane3(0);
      ASSERT_NEAR(length(d), 1.0f, 1e-5f);
      const float c = dot(d, up);
      ASSERT_GE(c, 0.0f) << "a sample below the surface";
      ASSERT_EQ(s.radiance.lane3(0).z, 1.5f);
      // the pdf the miss of a BSDF-sampled ray uses for MIS is the one the sample was drawn with
      ASSERT_NEAR(env_cosine_pdf<1>(view, upv, s.dir), s.pdf * view.select_prob, 2e-5f) << k;
      sum_cos += c, sum_cos2 += double(c) * c, sum_side += dot(d, side);
    }
    // cosine-weighted: E[cos] = 2/3, E[cos^2] = 1/2, E[tangent component] = 0 (sd of each mean < 1e-3)
    EXPECT_NEAR(sum_cos / n, 2.0 / 3.0, 4e-3);
    EXPECT_NEAR(sum_cos2 / n, 0.5, 4e-3);
    EXPECT_NEAR(sum_side / n, 0.0, 6e-3);
    EXPECT_EQ(env_cosine_pdf<1>(view, upv, Vec3v<1>(-up)), 0.0f);  // never sampled below
  }
  // a map is still importance-sampled from its luminance, whatever the normal
  const EnvLight map = test_map(16, 8, 12);
  const EnvSample<1> a = sample_env_nee<1>(map.view(), Vec3v<1>(Vec3(0, 1, 0)), 0.3f, 0.6f);
  const EnvSample<1> b = sample_env<1>(map.view(), 0.3f, 0.6f);
  EXPECT_EQ(a.dir.lane3(0).x, b.dir.lane3(0).x);
  EXPECT_EQ(a.pdf, b.pdf);
}

class EnvLightWide : public test::PerIsa {};
INSTANTIATE_TEST_SUITE_P(Isa, EnvLightWide, RS_SIMD_ISAS, test::isa_param_name);

TEST_P(EnvLightWide, SamplersMatchScalar) {
  const EnvLight env = test_map(37, 19, 8);
  const EnvLightView view = env.view();
  constexpr size_t n = 4096;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  std::vector<float> a(n), b(n);
  for (size_t i = 0; i < n; ++i) a[i] = U(rng), b[i] = U(rng);
  std::vector<float> d1(3 * n), r1(n), p1(n), dw(3 * n), rw(n), pw(n);
  test::draw_env<1>(view, a.data(), b.data(), n, d1.data(), r1.data(), p1.data());
  if (GetParam() == Isa::avx512)
    avx512::draw_env(view, a.data(), b.data(), n, dw.data(), rw.data(), pw.data());
  else
    test::draw_env<8>(view, a.data(), b.data(), n, dw.data(), rw.data(), pw.data());
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(dw[3 * i + c], d1[3 * i + c], 1e-5f) << "sample " << i;
    ASSERT_NEAR(pw[i], p1[i], 1e-5f * p1[i]) << "sample " << i;
    ASSERT_EQ(rw[i], r1[i]) << "sample " << i;
  }
  EXPECT_GT(*std::max_element(p1.begin(), p1.end()), 0.0f);  // the samples are not all empty
}

TEST(EnvLight, ShadingDataSplitsSelectionBetweenEnvironmentAndAreaLights) {
  Scene scene = test::make_material_scene(test::test_materials());
  const ShadingData plain(scene);
  EXPECT_EQ(plain.context().env.select_prob, 0.0f);
  const EnvLight env = EnvLight::constant(Vec3(1.0f));
  const ShadingData both(scene, &env);
  const float p = both.context().env.select_prob;
  EXPECT_GE(p, 0.25f);
  EXPECT_LE(p, 0.75f);
  // area pdfs carry the probability of picking an area light at all, so BSDF-hit MIS stays right
  const uint32_t light_material = uint32_t(scene.materials.size() - 1);
  EXPECT_FLOAT_EQ(both.context().materials[light_material].light_pdf_area,
                  plain.context().materials[light_material].light_pdf_area * (1.0f - p));
  EXPECT_FLOAT_EQ(both.context().lights.pdf_area[0], plain.context().lights.pdf_area[0] * (1.0f - p));
  // a black environment is never sampled; without area lights the environment always is
  const EnvLight black = EnvLight::constant(Vec3(0.0f));
  EXPECT_EQ(ShadingData(scene, &black).context().env.select_prob, 0.0f);
  EXPECT_EQ(env_select_prob(0.0, 1.0, 1.0), 1.0f);
  EXPECT_EQ(env_select_prob(1.0, 0.0, 1.0), 0.0f);
  EXPECT_NEAR(env_select_prob(1.0, 1.0, 1.0), 0.5f, 1e-6f);
}
