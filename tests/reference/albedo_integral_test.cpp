// The closures without an exact Cycles 3.4 counterpart, checked against a numerical integral
// instead: plastic (Ashikhmin-Shirley base under a Schlick GGX coat), complex-IOR conductors,
// and the rough GGX lobes at roughnesses where Cycles 3.4 differs from raystream (it uses the
// separable Smith G1 * G1 and, for rough glass, the Fresnel term of the macro normal; raystream
// uses the height-correlated G2 and the microfacet's Fresnel, as pbrt-v4; README.md).
//
// Scene: one large plane under the uniform white sky (radiance 1; the default light of a scene
// without lights) and nothing else, so every path leaves after one scattering event and a
// pixel's expected value is the directional albedo of the material at its view angle:
// reflection, plus for a dielectric interface the transmission to the sky on its other side
// (seen from outside and, with the camera under the plane, from inside the glass, where total
// internal reflection sets in). The albedo is computed here by quadrature of the BSDF's
// formulas, written independently of src/shade (double precision, the exact complex Fresnel
// equations, integration over microfacet normals), and the render of every mode is compared
// with it within its own noise (several seeds).
#include <gtest/gtest.h>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>
#include "noise_compare.h"
#include "reference_util.h"
#include "scenes/mesh_builder.h"

namespace rs::test {
namespace {

using Rgb = std::array<double, 3>;

// ---- BSDF formulas (local frame, z = normal), independent of src/shade ----

/// Smith Lambda of GGX for a direction with cosine mu.
double lambda(double mu, double alpha) {
  const double t2 = (1.0 - mu * mu) / (mu * mu);
  return 0.5 * (std::sqrt(1.0 + alpha * alpha * t2) - 1.0);
}

double schlick(double f0, double c) { return f0 + (1.0 - f0) * std::pow(1.0 - c, 5.0); }

/// Unpolarised reflectance of a conductor of complex index n = eta + i k, from the Fresnel
/// equations in complex arithmetic.
double fresnel_complex(double cos_i, double eta, double k) {
  const std::complex<double> n(eta, k), n2 = n * n;
  const double s2 = 1.0 - cos_i * cos_i;
  const std::complex<double> ct = std::sqrt(n2 - s2);  // n cos(theta_t)
  const std::complex<double> rs = (cos_i - ct) / (cos_i + ct);
  const std::complex<double> rp = (n2 * cos_i - ct) / (n2 * cos_i + ct);
  return 0.5 * (std::norm(rs) + std::norm(rp));
}

/// Unpolarised reflectance of a dielectric interface of relative index eta (transmitted side
/// over incident side; eta < 1 from inside glass, with total internal reflection).
double fresnel_dielectric(double cos_i, double eta) {
  const double st2 = (1.0 - cos_i * cos_i) / (eta * eta);
  if (st2 >= 1.0) return 1.0;
  const double ct = std::sqrt(1.0 - st2);
  const double rs = (cos_i - eta * ct) / (cos_i + eta * ct), rp = (eta * cos_i - ct) / (eta * cos_i + ct);
  return 0.5 * (rs * rs + rp * rp);
}

/// Directional albedo of a GGX microfacet interface for the view cosine mu_o: the integral of
/// f |cos theta_i| over all wi, written over microfacet normals m. With m drawn from the unit
/// square by the inverse CDF of D(m) cos(theta_m) (tan^2 theta_m = alpha^2 u / (1 - u)), the
/// lobes become integrands of (u, phi): reflection F(o.m) G2 (o.m) / (mu_o cos theta_m) and
/// (pbrt-v4's transmission, radiance scaled by 1/eta^2) (1 - F) G2 (o.m) / (mu_o cos theta_m
/// eta^2). Their 1 / cos theta_m ~ 1 / sqrt(1 - u) at grazing normals is removed by u = 1 - s^2
/// (weight 2 s), so the midpoint rule converges. fresnel(c) is the reflectance at o.m = c;
/// eta is the relative index of the side below (< 1 seen from inside glass), 0 = opaque.
Rgb microfacet_albedo(double mu_o, double alpha, const std::function<Rgb(double)>& fresnel, double eta, int n) {
  const double so = std::sqrt(1.0 - mu_o * mu_o);
  const double lo = lambda(mu_o, alpha);
  Rgb sum{};
  // phi in [0, pi] (the integrand is even in phi), midpoints in both coordinates
  for (int a = 0; a < n; ++a) {
    const double sq = (a + 0.5) / n, u = 1.0 - sq * sq, weight = 2.0 * sq;
    const double t2 = alpha * alpha * u / (1.0 - u);
    const double cm = 1.0 / std::sqrt(1.0 + t2), sm = std::sqrt(1.0 - cm * cm);
    for (int b = 0; b < n / 2; ++b) {
      const double phi = M_PI * (b + 0.5) / (n / 2);
      const double mx = sm * std::cos(phi), mz = cm;  // m's y does not enter: o lies in the x-z plane
      const double om = so * mx + mu_o * mz;
      if (om <= 0.0) continue;
      const double common = weight * om / (mu_o * cm);
      const Rgb f = fresnel(om);
      const double iz = 2.0 * om * mz - mu_o;  // reflected direction's z
      if (iz > 0.0) {
        const double g2 = 1.0 / (1.0 + lo + lambda(iz, alpha));
        for (int c = 0; c < 3; ++c) sum[size_t(c)] += f[size_t(c)] * g2 * common;
      }
      const double st2 = eta > 0.0 ? (1.0 - om * om) / (eta * eta) : 1.0;
      if (st2 < 1.0) {  // else opaque, or total internal reflection at this microfacet
        const double ct = std::sqrt(1.0 - st2);
        const double tz = -mu_o / eta + mz * (om / eta - ct);  // refracted direction's z
        if (tz < 0.0) {
          const double g2 = 1.0 / (1.0 + lo + lambda(-tz, alpha));
          for (int c = 0; c < 3; ++c) sum[size_t(c)] += (1.0 - f[size_t(c)]) * g2 * common / (eta * eta);
        }
      }
    }
  }
  for (double& s : sum) s /= double(n) * (n / 2);
  return sum;
}

struct Case {
  const char* name;
  Material material;
  /// Albedo at view cosine mu with quadrature resolution n.
  std::function<Rgb(double mu, int n)> albedo;
  bool below = false;  ///< camera under the plane: a dielectric seen from its inside
  /// Samples per pixel of each seed's render. Near-smooth glass needs 4: its rare long paths
  /// (internal reflection) make 1-spp block means so heavy-tailed that 1.0-1.5 % of the blocks
  /// land beyond 3 sigma at most seed bases (RS_REFERENCE_SEED_BASE 0-500), against 0.2-0.5 %
  /// at 4 spp.
  int spp = 1;
};

Material make(MaterialType type, float roughness, Vec3 base) {
  Material m;
  m.name = "m";
  m.type = type;
  m.roughness = roughness;
  m.base_color = base;
  return m;
}

const Vec3 gold_eta{0.143f, 0.374f, 1.442f}, gold_k{3.983f, 2.385f, 1.603f};
const Vec3 plastic_base{0.6f, 0.3f, 0.15f};
constexpr double plastic_f0 = 0.04;

/// Plastic: 28/(23 pi) rho (1 - F0) (1 - (1 - mu_i/2)^5) (1 - (1 - mu_o/2)^5) mu_i over the
/// hemisphere (a 1D integral, the base is isotropic) plus the Schlick coat.
Rgb plastic_albedo(double mu, int n, double roughness) {
  double s = 0;
  for (int i = 0; i < 4 * n; ++i) {
    const double mi = (i + 0.5) / (4 * n);
    s += (1.0 - std::pow(1.0 - mi / 2, 5.0)) * mi / (4 * n);
  }
  const double base = 2.0 * M_PI * 28.0 / (23.0 * M_PI) * (1.0 - plastic_f0) * (1.0 - std::pow(1.0 - mu / 2, 5.0)) * s;
  Rgb coat{};
  if (roughness == 0.0) {
    coat.fill(schlick(plastic_f0, mu));
  } else {
    coat = microfacet_albedo(mu, roughness * roughness,
                             [](double c) { return Rgb{schlick(plastic_f0, c), schlick(plastic_f0, c), schlick(plastic_f0, c)}; },
                             0.0, n);
  }
  return {base * plastic_base.x + coat[0], base * plastic_base.y + coat[1], base * plastic_base.z + coat[2]};
}

Rgb gold_fresnel(double c) {
  return {fresnel_complex(c, gold_eta.x, gold_k.x), fresnel_complex(c, gold_eta.y, gold_k.y),
          fresnel_complex(c, gold_eta.z, gold_k.z)};
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (float r : {0.0f, 0.3f, 0.6f}) {
    Material m = make(MaterialType::plastic, r, plastic_base);
    m.specular = Vec3(float(plastic_f0));
    out.push_back({r == 0 ? "plastic_smooth" : r < 0.5f ? "plastic_r30" : "plastic_r60", m,
                   [r](double mu, int n) { return plastic_albedo(mu, n, r); }});
  }
  for (float r : {0.0f, 0.3f, 0.6f}) {
    Material m = make(MaterialType::conductor, r, Vec3(1.0f));
    m.has_complex_ior = true;
    m.eta = gold_eta;
    m.k = gold_k;
    out.push_back({r == 0 ? "gold_smooth" : r < 0.5f ? "gold_r30" : "gold_r60", m, [r](double mu, int n) {
                     return r == 0 ? gold_fresnel(mu) : microfacet_albedo(mu, double(r) * r, gold_fresnel, 0.0, n);
                   }});
  }
  out.push_back({"ggx_f0_1_r60", make(MaterialType::conductor, 0.6f, Vec3(1.0f)), [](double mu, int n) {
                   return microfacet_albedo(mu, 0.36, [](double) { return Rgb{1, 1, 1}; }, 0.0, n);
                 }});
  for (float r : {0.1f, 0.3f, 0.6f})
    for (bool inside : {false, true}) {
      Material m = make(MaterialType::dielectric, r, Vec3(1.0f));
      m.ior = 1.5f;
      const double eta = inside ? 1.0 / 1.5 : 1.5;
      static const char* names[2][3] = {{"glass_r10", "glass_r30", "glass_r60"},
                                        {"glass_r10_inside", "glass_r30_inside", "glass_r60_inside"}};
      out.push_back({names[inside][r < 0.2f ? 0 : r < 0.5f ? 1 : 2], m,
                     [r, eta](double mu, int n) {
                       return microfacet_albedo(
                           mu, double(r) * r,
                           [eta](double c) { const double f = fresnel_dielectric(c, eta); return Rgb{f, f, f}; }, eta, n);
                     },
                     inside, r < 0.2f ? 4 : 1});
    }
  out.push_back({"lambert", make(MaterialType::diffuse, 1.0f, Vec3(0.5f, 0.25f, 0.75f)),
                 [](double, int) { return Rgb{0.5, 0.25, 0.75}; }});
  return out;
}

constexpr int res = 256, quadrature = 256;  // 1024 blocks

/// The plane y = 0 (200 x 200, facing +y) seen from height 1, 45 degrees down, vfov 70, or
/// from below (height -1, 45 degrees up).
Scene plane_scene(const Material& m, bool below) {
  Scene sc;
  sc.name = "albedo-plane";
  sc.materials.push_back(m);
  MeshBuilder(sc.mesh).quad({-100, 0, 100}, {200, 0, 0}, {0, 0, -200});
  sc.camera.eye = {0, below ? -1.0f : 1.0f, 0};
  sc.camera.target = {0, 0, -1};
  sc.camera.vfov_deg = 70;
  sc.has_camera = true;
  sc.finalize();
  return sc;
}

/// Albedo table over mu in [mu0, 1] and the expected image: per pixel the mean albedo over
/// 4 x 4 ray positions (the box filter), interpolated linearly in mu.
Film expected_image(const Scene& sc, const Case& k) {
  const CameraFrame cam(sc.camera, res, res);
  constexpr double mu0 = 0.1;
  constexpr int nodes = 181;
  std::vector<Rgb> table(nodes);
  for (int i = 0; i < nodes; ++i) table[size_t(i)] = k.albedo(mu0 + (1.0 - mu0) * i / (nodes - 1), quadrature);
  Film f(res, res);
  for (int y = 0; y < res; ++y)
    for (int x = 0; x < res; ++x) {
      Rgb acc{};
      for (int s = 0; s < 16; ++s) {
        const Ray r = cam.generate(float(x + (s % 4 + 0.5) / 4), float(y + (s / 4 + 0.5) / 4));
        const double mu = std::fabs(double(r.dir.y));
        EXPECT_GT(mu, mu0) << "the plane must fill the view at angles the table covers";
        const double t = (mu - mu0) / (1.0 - mu0) * (nodes - 1);
        const int i = std::min(int(t), nodes - 2);
        for (int c = 0; c < 3; ++c)
          acc[size_t(c)] += (table[size_t(i)][size_t(c)] * (i + 1 - t) + table[size_t(i + 1)][size_t(c)] * (t - i)) / 16;
      }
      f.set(x, y, Vec3(float(acc[0]), float(acc[1]), float(acc[2])));
    }
  return f;
}

TEST(AlbedoQuadrature, ConvergedAndMatchesKnownValues) {
  // Doubling the resolution changes no albedo by more than 2e-4, so the expected images are
  // exact at the level the renders can resolve.
  for (const Case& k : cases())
    for (double mu : {0.15, 0.5, 0.95}) {
      const Rgb a = k.albedo(mu, quadrature), b = k.albedo(mu, 2 * quadrature);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[size_t(c)], b[size_t(c)], 2e-4) << k.name << " mu " << mu;
    }
  // Sanity against closed forms: a lossless F = 1 lobe at normal incidence loses only what
  // G2 masks; the smooth-dielectric limit (alpha -> 0) gives R + T / eta^2.
  const Rgb tiny = microfacet_albedo(1.0, 1e-3, [](double c) { const double f = fresnel_dielectric(c, 1.5); return Rgb{f, f, f}; },
                                     1.5, 512);
  EXPECT_NEAR(tiny[0], 0.04 + 0.96 / 2.25, 1e-4);
  EXPECT_NEAR(fresnel_complex(1.0, 1.5, 0.0), 0.04, 1e-12);
  EXPECT_NEAR(fresnel_complex(0.6, 1.5, 0.0), fresnel_dielectric(0.6, 1.5), 1e-12);
}

class AlbedoIntegral : public ::testing::TestWithParam<std::tuple<int, RenderMode>> {};

TEST_P(AlbedoIntegral, PlaneUnderWhiteSkyShowsTheAlbedo) {
  const auto [index, mode] = GetParam();
  const Case k = cases()[size_t(index)];
  if (!mode_runs_here(mode)) GTEST_SKIP() << mode_name(mode) << " mode needs AVX2; " << k.name << " not compared";
  const LoadedScene l(plane_scene(k.material, k.below));
  RenderSettings s;
  s.width = s.height = res;
  s.spp = k.spp * spp_scale();
  s.max_depth = reference_max_depth();
  s.mode = mode;
  const std::vector<Film> t = render_seeds(l, s);
  const Film expected = expected_image(l.scene, k);
  const ImageComparison c = compare_within_noise(pointers(t), {&expected});
  std::printf("%s, %s mode, %d spp x %d seeds, against the quadrature\n%s\n", k.name, mode_name(mode), s.spp,
              test_seeds, c.describe().c_str());
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_LT(std::fabs(c.relative(ch)), 0.005) << "image mean, channel " << "RGB"[ch];
    // the reference is exact up to the quadrature's 2e-4 (ConvergedAndMatchesKnownValues), so
    // the mean must also agree within the render's noise
    EXPECT_LT(std::fabs(c.relative(ch)) / std::max(c.relative_sigma(ch), 2e-4), 4.0)
        << "channel " << "RGB"[ch] << ": the mean is off by more than its noise";
  }
  EXPECT_LE(c.beyond_fraction(), 0.01) << c.describe();
}

std::string case_name(const ::testing::TestParamInfo<AlbedoIntegral::ParamType>& info) {
  return std::string(cases()[size_t(std::get<0>(info.param))].name) + "_" + mode_name(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Closures, AlbedoIntegral,
                         ::testing::Combine(::testing::Range(0, int(cases().size())),
                                            ::testing::Values(RenderMode::single, RenderMode::packet,
                                                              RenderMode::stream)),
                         case_name);

}  // namespace
}  // namespace rs::test
