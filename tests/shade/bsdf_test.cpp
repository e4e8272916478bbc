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
    Vec3 fe = b.eval_local(v1(wo), v1(wi)).lane3(0), fs = s.f.lane3(0);
    bool same = std::fabs(pe - s.pdf) <= 2e-3f * std::max(pe, 1.0f);
    for (int c = 0; c < 3; ++c) same &= std::fabs(fe[c] - fs[c]) <= 2e-3f * std::max(fe[c], 1.0f);
    if (!same) *consistent = false;
  }
  return h;
}

}  // namespace

class BsdfChiSquare : public ::testing::TestWithParam<BsdfConfig> {};

TEST_P(BsdfChiSquare, SamplingMatchesPdf) {
  const float thetas[] = {0.3f, 1.2f, 2.4f};  // 2.4: wo below the surface (back side / inside glass)
  int tests = 0, chi2_tests = 0;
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
      ++chi2_tests;
      double p = chi2_pvalue(chi2, dof);
      EXPECT_GT(p, 1e-4) << c.name << " theta " << th << ": chi2 " << chi2 << " dof " << dof;
    }
  }
  EXPECT_GT(chi2_tests, 0) << GetParam().name << ": no direction had bins to test";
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

/// Mean and standard error of a Monte Carlo estimate.
struct Estimate {
  double mean = 0, sigma = 0;
};

/// Directional albedo by Monte Carlo over sample(): mean of f*cos/pdf. For refraction the
/// radiance scaling 1/eta'^2 is undone so the result is the energy fraction.
Estimate albedo(const Bsdf<1>& b, Vec3 wo, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    BsdfSample<1> s = b.sample(v1(wo), U(rng), U(rng), U(rng));
    if (!s.valid) continue;
    double w = s.weight.x;
    if (s.wi.z * wo.z < 0.0f) {
      double etap = wo.z > 0.0f ? b.ior : 1.0 / b.ior;
      w *= etap * etap;
    }
    sum += w;
    sum2 += w * w;
  }
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n)};
}

/// The same energy fraction as a deterministic integral, independent of sample(): the
/// midpoint rule over the sphere of eval()'s f*|cos wi|, refracted directions weighted by
/// eta'^2. The cells (cos x phi, equal solid angle) have their pole on the y axis, away from
/// the plane of incidence: the lobes about -z and z (narrow in transmission) would fall in the
/// polar cells of a z-pole grid. sigma is the change from a grid of half the resolution.
Estimate quadrature_albedo(const Bsdf<1>& b, Vec3 wo) {
  const auto rule = [&](int nc) {
    const int np = 2 * nc;
    const double dc = 2.0 / nc, dp = 2.0 * M_PI / np;
    const double etap = wo.z > 0.0f ? b.ior : 1.0 / b.ior;
    double sum = 0;
    for (int i = 0; i < nc; ++i) {
      const double c = -1.0 + (i + 0.5) * dc, sn = std::sqrt(std::max(0.0, 1.0 - c * c));
      for (int j = 0; j < np; ++j) {
        const double ph = (j + 0.5) * dp;
        const Vec3 wi{float(sn * std::cos(ph)), float(c), float(sn * std::sin(ph))};
        double f = b.eval_local(v1(wo), v1(wi)).x;
        if (wi.z * wo.z < 0.0f && b.type == MaterialType::dielectric) f *= etap * etap;
        sum += f;
      }
    }
    return sum * dc * dp;
  };
  const double fine = rule(512), coarse = rule(256);
  return {fine, std::fabs(fine - coarse)};
}

/// White-furnace albedo of a GGX mirror with F = 1 from the textbook formulas in double
/// precision (Heitz 2014: D = a^2 / (pi ((a^2 - 1) cos^2 + 1)^2), height-correlated Smith
/// G2 = 1 / (1 + Lambda(wo) + Lambda(wi)), f cos = D G2 / (4 cos_o)), midpoint rule over the
/// hemisphere; no code of the renderer involved.
double ggx_albedo_reference(double alpha, Vec3 wo) {
  const double a2 = alpha * alpha;
  const auto lambda = [&](double c) { return 0.5 * (std::sqrt(1.0 + a2 * (1.0 - c * c) / (c * c)) - 1.0); };
  const int nc = 1024, np = 2048;
  const double dc = 1.0 / nc, dp = 2.0 * M_PI / np, co = wo.z;
  double sum = 0;
  for (int i = 0; i < nc; ++i) {
    const double ci = (i + 0.5) * dc, sn = std::sqrt(1.0 - ci * ci);
    for (int j = 0; j < np; ++j) {
      const double ph = (j + 0.5) * dp;
      const double hx = sn * std::cos(ph) + wo.x, hy = sn * std::sin(ph) + wo.y, hz = ci + co;
      const double ch2 = hz * hz / (hx * hx + hy * hy + hz * hz);
      const double q = (a2 - 1.0) * ch2 + 1.0, d = a2 / (M_PI * q * q);
      sum += d / (1.0 + lambda(co) + lambda(ci)) / (4.0 * co);
    }
  }
  return sum * dc * dp;
}

}  // namespace

TEST(BsdfEnergy, WhiteFurnace) {
  using MT = MaterialType;
  const float thetas[] = {0.0f, 0.5f, 1.0f, 1.4f};
  for (float th : thetas) {
    Vec3 wo = spherical(th, 0.3f);
    // non-absorbing, lossless lobes reflect (or transmit) everything
    EXPECT_NEAR(albedo(make_test_bsdf<1>({"lambert", MT::diffuse, false, false, 1, 1.5f, Vec3(1.0f)}), wo, 2000, 1).mean,
                1.0, 1e-5);
    EXPECT_NEAR(
        albedo(make_test_bsdf<1>({"mirror", MT::conductor, true, false, 0, 1.5f, Vec3(1), Vec3(1.0f)}), wo, 2000, 2).mean,
        1.0, 1e-5);
    EXPECT_NEAR(albedo(make_test_bsdf<1>({"glass", MT::dielectric, true, false, 0, 1.5f, Vec3(1.0f)}), wo, 2000, 3).mean,
                1.0, 1e-4);
    Vec3 inside = {wo.x, wo.y, -wo.z};
    EXPECT_NEAR(
        albedo(make_test_bsdf<1>({"glass", MT::dielectric, true, false, 0, 1.5f, Vec3(1.0f)}), inside, 2000, 4).mean,
        1.0, 1e-4);
    // Lobes that lose energy (single-scattering microfacets, the plastic base): sampling
    // agrees with the integral of eval() within 5 standard errors (+ the integral's error),
    // and neither exceeds 1. The GGX mirror is also held to the textbook integral.
    const int n = 40000;
    struct Case {
      BsdfConfig c;
      double delta;  ///< albedo of a delta lobe, which eval() leaves out
    };
    const double schlick = 0.04 + 0.96 * std::pow(1.0 - double(wo.z), 5.0);  // smooth plastic's coat
    const Case cases[] = {
        {{"rough_mirror", MT::conductor, false, false, 0.3f, 1.5f, Vec3(1), Vec3(1.0f)}, 0.0},
        {{"rough_glass", MT::dielectric, false, false, 0.3f, 1.5f, Vec3(1.0f)}, 0.0},
        {{"plastic", MT::plastic, false, false, 0.2f, 1.5f, Vec3(1.0f), Vec3(0.04f)}, 0.0},
        {{"plastic_smooth", MT::plastic, true, false, 0.2f, 1.5f, Vec3(1.0f), Vec3(0.04f)}, schlick},
    };
    uint32_t seed = 5;
    for (const Case& k : cases) {
      SCOPED_TRACE(k.c.name + " theta " + std::to_string(th));
      const Bsdf<1> b = make_test_bsdf<1>(k.c);
      const Estimate mc = albedo(b, wo, n, seed++);
      const Estimate q = quadrature_albedo(b, wo);
      const double ref = q.mean + k.delta;
      EXPECT_NEAR(mc.mean, ref, 5.0 * mc.sigma + q.sigma + 1e-5);
      EXPECT_LE(ref, 1.0 + q.sigma);
      EXPECT_LE(mc.mean, 1.0 + 5.0 * mc.sigma);
      if (k.c.name == "rough_mirror") {
        EXPECT_NEAR(q.mean, ggx_albedo_reference(0.3, wo), q.sigma + 1e-4);
      }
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
