// Physics of every BSDF at W = 1: sampling matches pdf (chi-square over the sphere, as pbrt's
// bsdfs_test.cpp), pdf integrates to <= 1, sample() agrees with eval()/pdf(), reciprocity,
// white furnace.
#include <gtest/gtest.h>
#include <cmath>
#include <random>
#include <vector>
#include "bsdf_test_util.h"

using namespace rs;
using namespace rs::test;

namespace {

constexpr int n_cos = 16, n_phi = 32;  // bins in (cos theta, phi): equal solid angle

int bin_of(Vec3 w) {
  float c = std::clamp(w.z, -1.0f, 1.0f);
  float phi = std::atan2(w.y, w.x);
  if (phi < 0) phi += 2.0f * pi_f;
  int i = std::min(int((c + 1.0f) * 0.5f * n_cos), n_cos - 1);
  int j = std::min(int(phi / (2.0f * pi_f) * n_phi), n_phi - 1);
  return i * n_phi + j;
}

Vec3v<1> v1(Vec3 v) { return Vec3v<1>(v); }

/// Integral of pdf(wo, .) over each bin (midpoint rule on a sub-grid).
std::vector<double> integrate_pdf(const Bsdf<1>& b, Vec3 wo) {
  constexpr int sub = 12;
  std::vector<double> out(n_cos * n_phi, 0.0);
  const double dc = 2.0 / n_cos / sub, dp = 2.0 * M_PI / n_phi / sub;
  for (int i = 0; i < n_cos * sub; ++i) {
    double c = -1.0 + (i + 0.5) * dc, s = std::sqrt(std::max(0.0, 1.0 - c * c));
    for (int j = 0; j < n_phi * sub; ++j) {
      double p = (j + 0.5) * dp;
      Vec3 wi{float(s * std::cos(p)), float(s * std::sin(p)), float(c)};
      out[(i / sub) * n_phi + j / sub] += double(b.pdf_local(v1(wo), v1(wi))) * dc * dp;
    }
  }
  return out;
}

/// Upper tail probability of chi-square(dof) at x (Wilson-Hilferty normal approximation).
double chi2_pvalue(double x, int dof) {
  double k = dof, z = (std::cbrt(x / k) - (1.0 - 2.0 / (9.0 * k))) / std::sqrt(2.0 / (9.0 * k));
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

struct Sampled {
  std::vector<double> counts;
  int n = 0;
};

Sampled sample_histogram(const Bsdf<1>& b, Vec3 wo, int n, uint32_t seed, bool* consistent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  Sampled h;
  h.counts.assign(n_cos * n_phi, 0.0);
  h.n = n;
  for (int i = 0; i < n; ++i) {
    float ul = U(rng), u1 = U(rng), u2 = U(rng);
    LobeSample<1> s = b.sample_local(v1(wo), ul, u1, u2);
    if (!s.valid || s.delta) continue;
    Vec3 wi = normalize(s.wi.lane3(0));
    h.counts[bin_of(wi)] += 1.0;
    // the sample's f and pdf are eval() and pdf() at the sampled direction
    float pe = b.pdf_local(v1(wo), v1(wi));
    Vec3 fe = b.eval_local(v1(wo), v1(wi)).lane3(0);
    if (std::fabs(pe - s.pdf) > 2e-3f * std::max(pe, 1.0f) || std::fabs(fe.x - s.f.x) > 2e-3f * std::max(fe.x, 1.0f))
      *consistent = false;
  }
  return h;
}

}  // namespace

class BsdfChiSquare : public ::testing::TestWithParam<BsdfConfig> {};

TEST_P(BsdfChiSquare, SamplingMatchesPdf) {
  const float thetas[] = {0.3f, 1.2f, 2.4f};  // 2.4: wo below the surface (back side / inside glass)
  int tests = 0;
  {
    const BsdfConfig& c = GetParam();
    Bsdf<1> b = make_test_bsdf<1>(c);
    for (float th : thetas) {
      ++tests;
      Vec3 wo = spherical(th, 0.7f);
      bool consistent = true;
      const int n = 100000;
      Sampled h = sample_histogram(b, wo, n, 1234 + tests, &consistent);
      EXPECT_TRUE(consistent) << c.name << " theta " << th << ": sample f/pdf differ from eval/pdf";
      std::vector<double> expected = integrate_pdf(b, wo);
      double total = 0;
      for (double e : expected) total += e;
      EXPECT_LE(total, 1.01) << c.name << " theta " << th << ": pdf integrates above 1";
      if (c.type == MaterialType::diffuse) {
        EXPECT_NEAR(total, 1.0, 0.01) << c.name;  // two-sided: also for wo below
      }
      // chi-square with pooling of bins below 5 expected samples
      double chi2 = 0, pool_obs = 0, pool_exp = 0;
      int dof = -1;
      for (size_t k = 0; k < expected.size(); ++k) {
        double e = expected[k] * n, o = h.counts[k];
        if (e == 0.0) {
          EXPECT_EQ(o, 0.0) << c.name << " sample in a zero-pdf bin " << k;
          continue;
        }
        if (e < 5.0) {
          pool_obs += o;
          pool_exp += e;
          continue;
        }
        chi2 += (o - e) * (o - e) / e;
        ++dof;
      }
      if (pool_exp > 5.0) {
        chi2 += (pool_obs - pool_exp) * (pool_obs - pool_exp) / pool_exp;
        ++dof;
      }
      if (dof < 1) continue;
      double p = chi2_pvalue(chi2, dof);
      EXPECT_GT(p, 1e-4) << c.name << " theta " << th << ": chi2 " << chi2 << " dof " << dof;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Lobes, BsdfChiSquare, ::testing::ValuesIn(rough_configs()),
                         [](const ::testing::TestParamInfo<BsdfConfig>& i) { return i.param.name; });

TEST(BsdfEval, ReciprocalForReflection) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (const BsdfConfig& c : rough_configs()) {
    Bsdf<1> b = make_test_bsdf<1>(c);
    for (int i = 0; i < 200; ++i) {
      Vec3 wo = spherical(std::acos(U(rng) * 0.98f + 0.02f), 2 * pi_f * U(rng));
      Vec3 wi = spherical(std::acos(U(rng) * 0.98f + 0.02f), 2 * pi_f * U(rng));
      Vec3 a = b.eval_local(v1(wo), v1(wi)).lane3(0) / wi.z;  // eval includes |cos wi|
      Vec3 r = b.eval_local(v1(wi), v1(wo)).lane3(0) / wo.z;
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(a[k], r[k], 1e-4f * std::max(1.0f, a[k])) << c.name << " pair " << i;
    }
  }
}

namespace {
/// Directional albedo by Monte Carlo over sample(): mean of f*cos/pdf. For refraction the
/// radiance scaling 1/eta'^2 is undone so the result is the energy fraction.
double albedo(const Bsdf<1>& b, Vec3 wo, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    BsdfSample<1> s = b.sample(v1(wo), U(rng), U(rng), U(rng));
    if (!s.valid) continue;
    double w = s.weight.x;
    if (s.wi.z * wo.z < 0.0f) {
      double etap = wo.z > 0.0f ? b.ior : 1.0 / b.ior;
      w *= etap * etap;
    }
    sum += w;
  }
  return sum / n;
}
}  // namespace

TEST(BsdfEnergy, WhiteFurnace) {
  using MT = MaterialType;
  const float thetas[] = {0.0f, 0.5f, 1.0f, 1.4f};
  for (float th : thetas) {
    Vec3 wo = spherical(th, 0.3f);
    // non-absorbing, lossless lobes reflect (or transmit) everything
    EXPECT_NEAR(albedo(make_test_bsdf<1>({"lambert", MT::diffuse, false, false, 1, 1.5f, Vec3(1.0f)}), wo, 2000, 1), 1.0,
                1e-5);
    EXPECT_NEAR(albedo(make_test_bsdf<1>({"mirror", MT::conductor, true, false, 0, 1.5f, Vec3(1), Vec3(1.0f)}), wo, 2000, 2),
                1.0, 1e-5);
    EXPECT_NEAR(albedo(make_test_bsdf<1>({"glass", MT::dielectric, true, false, 0, 1.5f, Vec3(1.0f)}), wo, 2000, 3), 1.0,
                1e-4);
    Vec3 inside = {wo.x, wo.y, -wo.z};
    EXPECT_NEAR(albedo(make_test_bsdf<1>({"glass", MT::dielectric, true, false, 0, 1.5f, Vec3(1.0f)}), inside, 2000, 4),
                1.0, 1e-4);
    // single-scattering microfacet lobes lose a little energy, never gain
    const int n = 40000;
    double rc = albedo(make_test_bsdf<1>({"rough_mirror", MT::conductor, false, false, 0.3f, 1.5f, Vec3(1), Vec3(1.0f)}),
                       wo, n, 5);
    EXPECT_LE(rc, 1.01) << th;
    EXPECT_GE(rc, 0.8) << th;  // GGX alpha 0.3 single scattering: ~0.88 at normal incidence
    double rg = albedo(make_test_bsdf<1>({"rough_glass", MT::dielectric, false, false, 0.3f, 1.5f, Vec3(1.0f)}), wo, n, 6);
    EXPECT_LE(rg, 1.01) << th;
    EXPECT_GE(rg, 0.85) << th;
    for (bool smooth : {false, true}) {
      double rp = albedo(make_test_bsdf<1>({"plastic", MT::plastic, smooth, false, 0.2f, 1.5f, Vec3(1.0f), Vec3(0.04f)}),
                         wo, n, 7);
      EXPECT_LE(rp, 1.01) << th << " smooth " << smooth;
      EXPECT_GE(rp, th < 1.2f ? 0.75 : 0.45) << th << " smooth " << smooth;  // the base fades at grazing
    }
  }
}

TEST(BsdfEval, DeltaLobesHaveNoDensity) {
  using MT = MaterialType;
  Vec3 wo = spherical(0.4f, 0.0f), wi = {-wo.x, -wo.y, wo.z};
  for (const BsdfConfig& c : {BsdfConfig{"mirror", MT::conductor, true}, BsdfConfig{"glass", MT::dielectric, true}}) {
    Bsdf<1> b = make_test_bsdf<1>(c);
    EXPECT_EQ(b.pdf_local(v1(wo), v1(wi)), 0.0f);
    EXPECT_EQ(b.eval_local(v1(wo), v1(wi)).x, 0.0f);
    EXPECT_TRUE(b.all_delta());
    LobeSample<1> s = b.sample_local(v1(wo), 0.01f, 0.5f, 0.5f);
    EXPECT_TRUE(s.delta);
    EXPECT_NEAR(s.wi.z, wo.z, 1e-6f);  // ul = 0.01 < Fresnel: reflection
  }
}

TEST(BsdfSampling, SmoothGlassTotalInternalReflection) {
  Bsdf<1> b = make_test_bsdf<1>({"glass", MaterialType::dielectric, true, false, 0, 1.5f, Vec3(1.0f)});
  Vec3 wo = spherical(pi_f - 1.0f, 0.0f);  // inside, 57 degrees > critical angle 41.8
  for (float ul : {0.01f, 0.5f, 0.99f}) {
    LobeSample<1> s = b.sample_local(v1(wo), ul, 0.5f, 0.5f);
    ASSERT_TRUE(s.valid);
    EXPECT_LT(s.wi.z, 0.0f);  // stays inside
    EXPECT_NEAR(s.f.x / s.pdf, 1.0f, 1e-6f);
  }
}
