// Scalar (W = 1) and SIMD (W = 8, 16) instantiations of every shader building block and BSDF
// agree lane by lane within 1e-5 relative on random inputs. One test case per SIMD ISA: one
// this run does not cover (the CPU, or RS_FORCE_ISA) is a skip naming it.
#include <gtest/gtest.h>
#include <cmath>
#include <random>
#include <vector>
#include "simd/isa.h"
#include "simd_kernels.h"
#include "support/isa_variants.h"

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

/// Runs kern over N lanes at the width of isa (16: the AVX-512 copy).
template <class K>
Table run(Isa isa, const K& kern, const Table& in, int n_out) {
  Table out(n_out, std::vector<float>(N, 0.0f));
  std::vector<const float*> ip;
  std::vector<float*> op;
  for (const auto& r : in) ip.push_back(r.data());
  for (auto& r : out) op.push_back(r.data());
  switch (isa) {
    case Isa::scalar: run_lanes<1>(kern, ip.data(), ip.size(), op.data(), op.size(), N); break;
    case Isa::avx2: run_lanes<8>(kern, ip.data(), ip.size(), op.data(), op.size(), N); break;
    case Isa::avx512: avx512::run_lanes(kern, ip.data(), ip.size(), op.data(), op.size(), N); break;
  }
  return out;
}

/// Compares kern at the width of the test's ISA with W = 1, every output and lane.
template <class K>
void check_width(Isa isa, const K& kern, const Table& in, int n_out, const std::string& what) {
  const Table s = run(Isa::scalar, kern, in, n_out), w = run(isa, kern, in, n_out);
  for (size_t r = 0; r < s.size(); ++r)
    for (size_t i = 0; i < N; ++i) {
      float a = s[r][i], b = w[r][i];
      if (std::isnan(a) && std::isnan(b)) continue;
      ASSERT_NEAR(b, a, 1e-5f * std::max(std::fabs(a), std::fabs(b)) + 1e-6f)
          << what << " " << isa_name(isa) << " output " << r << " lane " << i;
    }
}

class ShadeSimd : public PerIsa {};
INSTANTIATE_TEST_SUITE_P(Isa, ShadeSimd, RS_SIMD_ISAS, isa_param_name);

}  // namespace

TEST_P(ShadeSimd, NoiseMatchesScalar) {
  Table in = random_table(3, 1, -20.0f, 20.0f);
  check_width(GetParam(), NoiseKernel{}, in, 4, "noise");
}

TEST_P(ShadeSimd, EveryPatternMatchesScalar) {
  Table in = random_table(3, 2, -5.0f, 5.0f);
  for (int pat = 0; pat <= int(Pattern::layered); ++pat) {
    MaterialDesc m;
    m.pattern = Pattern(pat);
    m.octaves = 6;
    m.pattern_scale = 2.5f;
    check_width(GetParam(), PatternKernel{&m}, in, 1, "pattern " + std::to_string(pat));
  }
}

TEST_P(ShadeSimd, TextureBilinearMatchesScalarAndWraps) {
  std::mt19937 rng(3);
  std::vector<float> rgb(7 * 5 * 3);
  for (float& x : rgb) x = std::uniform_real_distribution<float>(0, 1)(rng);
  TextureDesc t{rgb.data(), 7, 5};
  Table in = random_table(2, 4, -3.0f, 3.0f);
  check_width(GetParam(), TextureKernel{&t}, in, 3, "texture");
  // wrapping: u and u + 1 give the same colour; a texel centre returns the texel
  Vec3 a = texture_bilinear<1>(t, 0.3f, 0.6f).lane3(0), b = texture_bilinear<1>(t, 1.3f, -0.4f).lane3(0);
  EXPECT_NEAR(a.x, b.x, 1e-5f);
  Vec3 c = texture_bilinear<1>(t, 2.5f / 7.0f, 1.5f / 5.0f).lane3(0);
  EXPECT_NEAR(c.y, rgb[(1 * 7 + 2) * 3 + 1], 1e-5f);
}

TEST_P(ShadeSimd, EightBitSrgbTextureLooksUpAsItsFloatDecode) {
  // The same texels as 8-bit sRGB and decoded to floats up front: bit-identical lookups, at
  // every width (so keeping image textures 8-bit changes no image).
  std::mt19937 rng(4);
  std::vector<uint32_t> srgb8(7 * 5);
  std::vector<float> rgb;
  for (uint32_t& c : srgb8) {
    c = rng() & 0xFFFFFFu;
    for (int k = 0; k < 3; ++k) rgb.push_back(srgb8_table()[(c >> (8 * k)) & 255u]);
  }
  const TextureDesc as_float{rgb.data(), 7, 5};
  const TextureDesc as_byte{nullptr, 7, 5, srgb8.data(), srgb8_table()};
  std::uniform_real_distribution<float> U(-3.0f, 3.0f);
  for (int i = 0; i < 500; ++i) {
    const float u = U(rng), v = U(rng);
    const Vec3 a = texture_bilinear<1>(as_float, u, v).lane3(0), b = texture_bilinear<1>(as_byte, u, v).lane3(0);
    ASSERT_EQ(a.x, b.x) << u << " " << v;
    ASSERT_EQ(a.y, b.y);
    ASSERT_EQ(a.z, b.z);
  }
  Table in = random_table(2, 4, -3.0f, 3.0f);
  check_width(GetParam(), TextureKernel{&as_byte}, in, 3, "8-bit texture");
  EXPECT_NEAR(srgb8_table()[128], 0.2158605f, 1e-6f);
  EXPECT_EQ(srgb8_table()[255], 1.0f);
}

TEST_P(ShadeSimd, EveryBsdfMatchesScalar) {
  std::vector<BsdfConfig> configs = rough_configs();
  configs.push_back({"mirror", MaterialType::conductor, true, false, 0, 1.5f, Vec3(0.7f), Vec3(0.9f, 0.5f, 0.2f)});
  configs.push_back({"glass", MaterialType::dielectric, true, false, 0, 1.5f, Vec3(0.9f)});
  // rows: normal (3), wo (3), wi (3), u (3)
  Table in = random_table(9, 5, -1.0f, 1.0f);
  Table u = random_table(3, 6, 0.0f, 1.0f);
  in.insert(in.end(), u.begin(), u.end());
  for (const BsdfConfig& c : configs) {
    check_width(GetParam(), BsdfKernel{&c}, in, 13, c.name);
  }
}

TEST_P(ShadeSimd, ShaderBuildsSameBsdfAsScalar) {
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
    check_width(GetParam(), ShaderKernel{&ctx, &m}, in, 7, "shader pattern " + std::to_string(int(p)));
  }
}

TEST_P(ShadeSimd, SurfacePointMatchesScalar) {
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
  check_width(GetParam(), SurfacePointKernel{&g}, in, 14, "surface point");
}
