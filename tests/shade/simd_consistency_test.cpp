// Scalar (W = 1) and SIMD (W = 8, 16) instantiations of every shader building block and BSDF
// agree lane by lane within 1e-5 relative on random inputs.
#include <gtest/gtest.h>
#include <cmath>
#include <functional>
#include <random>
#include <vector>
#include "bsdf_test_util.h"
#include "shade/shader.h"
#include "simd/isa.h"

using namespace rs;
using namespace rs::test;

namespace {

constexpr size_t N = 256;  // lanes per test (a multiple of 16)
using Table = std::vector<std::vector<float>>;

Table random_table(int rows, uint32_t seed, float lo, float hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(lo, hi);
  Table t(rows, std::vector<float>(N));
  for (auto& r : t)
    for (float& x : r) x = U(rng);
  return t;
}

/// Runs kern<W>(in pointers, out pointers) over N lanes in blocks of W.
template <int W, class K>
Table run(const K& kern, const Table& in, int n_out) {
  Table out(n_out, std::vector<float>(N, 0.0f));
  std::vector<const float*> ip(in.size());
  std::vector<float*> op(n_out);
  for (size_t i = 0; i < N; i += W) {
    for (size_t r = 0; r < in.size(); ++r) ip[r] = in[r].data() + i;
    for (int r = 0; r < n_out; ++r) op[r] = out[r].data() + i;
    kern.template operator()<W>(ip.data(), op.data());
  }
  return out;
}

void expect_same(const Table& scalar, const Table& wide, int width, const std::string& what) {
  for (size_t r = 0; r < scalar.size(); ++r)
    for (size_t i = 0; i < N; ++i) {
      float a = scalar[r][i], b = wide[r][i];
      if (std::isnan(a) && std::isnan(b)) continue;
      ASSERT_NEAR(b, a, 1e-5f * std::max(std::fabs(a), std::fabs(b)) + 1e-6f)
          << what << " W=" << width << " output " << r << " lane " << i;
    }
}

/// Compares W = 8 and W = 16 (where compiled and supported) with W = 1.
template <class K>
void check_widths(const K& kern, const Table& in, int n_out, const std::string& what) {
  Table s = run<1>(kern, in, n_out);
#if defined(__AVX2__)
  if (cpu_supports(Isa::avx2)) expect_same(s, run<8>(kern, in, n_out), 8, what);
#endif
#if defined(__AVX512F__)
  if (cpu_supports(Isa::avx512)) expect_same(s, run<16>(kern, in, n_out), 16, what);
#endif
}

template <int W> Vec3v<W> load3(const float* const* in, int r) {
  return {loadu<W>(in[r]), loadu<W>(in[r + 1]), loadu<W>(in[r + 2])};
}
template <int W> void store3(float* const* out, int r, const Vec3v<W>& v) {
  storeu(out[r], v.x);
  storeu(out[r + 1], v.y);
  storeu(out[r + 2], v.z);
}
template <int W> void store_mask(float* out, vmask<W> m) { storeu(out, select(m, vfloat<W>(1.0f), vfloat<W>(0.0f))); }

}  // namespace

TEST(ShadeSimd, NoiseMatchesScalar) {
  Table in = random_table(3, 1, -20.0f, 20.0f);
  auto kern = []<int W>(const float* const* i, float* const* o) {
    Vec3v<W> p = load3<W>(i, 0);
    storeu(o[0], gradient_noise<W>(p));
    storeu(o[1], value_noise<W>(p));
    storeu(o[2], fbm<W>(p, 8));
    storeu(o[3], turbulence<W>(p, 8));
  };
  check_widths(kern, in, 4, "noise");
}

TEST(ShadeSimd, EveryPatternMatchesScalar) {
  Table in = random_table(3, 2, -5.0f, 5.0f);
  for (int pat = 0; pat <= int(Pattern::layered); ++pat) {
    MaterialDesc m;
    m.pattern = Pattern(pat);
    m.octaves = 6;
    m.pattern_scale = 2.5f;
    auto kern = [&m]<int W>(const float* const* i, float* const* o) {
      SurfacePoint<W> sp;
      sp.p = load3<W>(i, 0);
      storeu(o[0], pattern_mix<W>(m, sp));
    };
    check_widths(kern, in, 1, "pattern " + std::to_string(pat));
  }
}

TEST(ShadeSimd, TextureBilinearMatchesScalarAndWraps) {
  std::mt19937 rng(3);
  std::vector<float> rgb(7 * 5 * 3);
  for (float& x : rgb) x = std::uniform_real_distribution<float>(0, 1)(rng);
  TextureDesc t{rgb.data(), 7, 5};
  Table in = random_table(2, 4, -3.0f, 3.0f);
  auto kern = [&t]<int W>(const float* const* i, float* const* o) {
    store3<W>(o, 0, texture_bilinear<W>(t, loadu<W>(i[0]), loadu<W>(i[1])));
  };
  check_widths(kern, in, 3, "texture");
  // wrapping: u and u + 1 give the same colour; a texel centre returns the texel
  Vec3 a = texture_bilinear<1>(t, 0.3f, 0.6f).lane3(0), b = texture_bilinear<1>(t, 1.3f, -0.4f).lane3(0);
  EXPECT_NEAR(a.x, b.x, 1e-5f);
  Vec3 c = texture_bilinear<1>(t, 2.5f / 7.0f, 1.5f / 5.0f).lane3(0);
  EXPECT_NEAR(c.y, rgb[(1 * 7 + 2) * 3 + 1], 1e-5f);
}

TEST(ShadeSimd, EveryBsdfMatchesScalar) {
  std::vector<BsdfConfig> configs = rough_configs();
  configs.push_back({"mirror", MaterialType::conductor, true, false, 0, 1.5f, Vec3(0.7f), Vec3(0.9f, 0.5f, 0.2f)});
  configs.push_back({"glass", MaterialType::dielectric, true, false, 0, 1.5f, Vec3(0.9f)});
  // rows: normal (3), wo (3), wi (3), u (3)
  Table in = random_table(9, 5, -1.0f, 1.0f);
  Table u = random_table(3, 6, 0.0f, 1.0f);
  in.insert(in.end(), u.begin(), u.end());
  for (const BsdfConfig& c : configs) {
    auto kern = [&c]<int W>(const float* const* i, float* const* o) {
      Bsdf<W> b = make_test_bsdf<W>(c);
      b.frame = Frame<W>(normalize(load3<W>(i, 0)));
      b.ng = b.frame.n;
      Vec3v<W> wo = normalize(load3<W>(i, 3)), wi = normalize(load3<W>(i, 6));
      store3<W>(o, 0, b.eval(wo, wi));
      storeu(o[3], b.pdf(wo, wi));
      BsdfSample<W> s = b.sample(wo, loadu<W>(i[9]), loadu<W>(i[10]), loadu<W>(i[11]));
      vfloat<W> z(0.0f);
      store3<W>(o, 4, select(s.valid, s.wi, Vec3v<W>(z)));
      store3<W>(o, 7, select(s.valid, s.weight, Vec3v<W>(z)));
      storeu(o[10], s.pdf);
      store_mask<W>(o[11], s.valid);
      store_mask<W>(o[12], s.delta & s.valid);
    };
    check_widths(kern, in, 13, c.name);
  }
}

TEST(ShadeSimd, ShaderBuildsSameBsdfAsScalar) {
  Table in = random_table(6, 7, -3.0f, 3.0f);
  std::vector<float> rgb(4 * 4 * 3, 0.5f);
  for (size_t k = 0; k < rgb.size(); ++k) rgb[k] = float(k % 7) / 7.0f;
  TextureDesc tex{rgb.data(), 4, 4};
  ShadingContext ctx;
  ctx.textures = &tex;
  for (Pattern p : {Pattern::none, Pattern::marble, Pattern::wood, Pattern::layered}) {
    Material mat;
    mat.type = MaterialType::plastic;
    mat.roughness = 0.4f;
    mat.pattern = p;
    mat.octaves = 5;
    mat.base_color_texture = 0;
    MaterialDesc m = make_material_desc(mat);
    auto kern = [&]<int W>(const float* const* i, float* const* o) {
      SurfacePoint<W> sp;
      sp.p = load3<W>(i, 0);
      sp.ns = sp.ng = sp.ngw = normalize(load3<W>(i, 3));
      sp.u = loadu<W>(i[0]);
      sp.v = loadu<W>(i[1]);
      sp.wo = sp.ns;
      Bsdf<W> b = make_bsdf<W>(ctx, m, sp);
      store3<W>(o, 0, b.albedo);
      storeu(o[3], b.alpha);
      store3<W>(o, 4, b.frame.s);
    };
    check_widths(kern, in, 7, "shader pattern " + std::to_string(int(p)));
  }
}

TEST(ShadeSimd, SurfacePointMatchesScalar) {
  // a small random mesh with normals and uvs
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> U(-1, 1);
  std::vector<float> pos(30 * 3), nrm(30 * 3), uv(30 * 2);
  for (float& x : pos) x = U(rng);
  for (float& x : nrm) x = U(rng);
  for (float& x : uv) x = U(rng);
  std::vector<uint32_t> idx(10 * 3);
  for (auto& i : idx) i = rng() % 30;
  GeometryView g{pos.data(), nrm.data(), uv.data(), idx.data(), nullptr};
  Table in = random_table(6, 9, 0.0f, 1.0f);
  for (size_t i = 0; i < N; ++i) in[0][i] = float(i % 10);  // prim
  auto kern = [&g]<int W>(const float* const* i, float* const* o) {
    vint<W> prim = to_int(loadu<W>(i[0]));
    vfloat<W> b1 = loadu<W>(i[1]) * vfloat<W>(0.5f), b2 = loadu<W>(i[2]) * vfloat<W>(0.5f);
    SurfacePoint<W> sp = surface_point<W>(g, prim, b1, b2, load3<W>(i, 3) - Vec3v<W>(vfloat<W>(0.5f)));
    store3<W>(o, 0, sp.p);
    store3<W>(o, 3, sp.ng);
    store3<W>(o, 6, sp.ns);
    storeu(o[9], sp.u);
    storeu(o[10], sp.v);
    store3<W>(o, 11, sp.wo);
  };
  check_widths(kern, in, 14, "surface point");
}
