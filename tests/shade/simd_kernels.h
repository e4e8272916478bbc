// The shader building blocks of simd_consistency_test.cpp as kernels over W lanes of float
// rows: run at W = 1 and 8 there and at 16 in simd_kernels_avx512.cpp (compiled for AVX-512).
#pragma once
#include <cstddef>
#include "bsdf_test_util.h"
#include "shade/shader.h"

namespace rs::test {

constexpr size_t max_kernel_rows = 16;

/// Runs kern<W>(input row pointers, output row pointers) over lanes [0, n), W at a time.
template <int W, class K>
void run_lanes(const K& kern, const float* const* in, size_t n_in, float* const* out, size_t n_out, size_t n) {
  const float* ip[max_kernel_rows];
  float* op[max_kernel_rows];
  for (size_t i = 0; i < n; i += W) {
    for (size_t r = 0; r < n_in; ++r) ip[r] = in[r] + i;
    for (size_t r = 0; r < n_out; ++r) op[r] = out[r] + i;
    kern.template operator()<W>(ip, op);
  }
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

/// in: p (3 rows); out: gradient and value noise, fbm and turbulence of 8 octaves.
struct NoiseKernel {
  template <int W> void operator()(const float* const* i, float* const* o) const {
    Vec3v<W> p = load3<W>(i, 0);
    storeu(o[0], gradient_noise<W>(p));
    storeu(o[1], value_noise<W>(p));
    storeu(o[2], fbm<W>(p, 8));
    storeu(o[3], turbulence<W>(p, 8));
  }
};

/// in: p (3 rows); out: the material's pattern mix.
struct PatternKernel {
  const MaterialDesc* m;
  template <int W> void operator()(const float* const* i, float* const* o) const {
    SurfacePoint<W> sp;
    sp.p = load3<W>(i, 0);
    storeu(o[0], pattern_mix<W>(*m, sp));
  }
};

/// in: u, v; out: the bilinear texel colour (3 rows).
struct TextureKernel {
  const TextureDesc* t;
  template <int W> void operator()(const float* const* i, float* const* o) const {
    store3<W>(o, 0, texture_bilinear<W>(*t, loadu<W>(i[0]), loadu<W>(i[1])));
  }
};

/// in: normal, wo, wi, u (3 rows each); out: eval (3), pdf, sampled wi (3), weight (3), pdf,
/// valid, delta.
struct BsdfKernel {
  const BsdfConfig* c;
  template <int W> void operator()(const float* const* i, float* const* o) const {
    Bsdf<W> b = make_test_bsdf<W>(*c);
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
  }
};

/// in: p (3), normal (3); out: the shader's BSDF albedo (3), alpha and tangent (3).
struct ShaderKernel {
  const ShadingContext* ctx;
  const MaterialDesc* m;
  template <int W> void operator()(const float* const* i, float* const* o) const {
    SurfacePoint<W> sp;
    sp.p = load3<W>(i, 0);
    sp.ns = sp.ng = sp.ngw = normalize(load3<W>(i, 3));
    sp.u = loadu<W>(i[0]);
    sp.v = loadu<W>(i[1]);
    sp.wo = sp.ns;
    Bsdf<W> b = make_bsdf<W>(*ctx, *m, sp);
    store3<W>(o, 0, b.albedo);
    storeu(o[3], b.alpha);
    store3<W>(o, 4, b.frame.s);
  }
};

/// in: prim, b1, b2 (scaled by 1/2), dir (3); out: p, ng, ns (3 each), u, v, wo (3).
struct SurfacePointKernel {
  const GeometryView* g;
  template <int W> void operator()(const float* const* i, float* const* o) const {
    vint<W> prim = to_int(loadu<W>(i[0]));
    vfloat<W> b1 = loadu<W>(i[1]) * vfloat<W>(0.5f), b2 = loadu<W>(i[2]) * vfloat<W>(0.5f);
    SurfacePoint<W> sp = surface_point<W>(*g, prim, b1, b2, load3<W>(i, 3) - Vec3v<W>(vfloat<W>(0.5f)));
    store3<W>(o, 0, sp.p);
    store3<W>(o, 3, sp.ng);
    store3<W>(o, 6, sp.ns);
    storeu(o[9], sp.u);
    storeu(o[10], sp.v);
    store3<W>(o, 11, sp.wo);
  }
};

}  // namespace rs::test

/// run_lanes<16> of each kernel (simd_kernels_avx512.cpp); call only where the CPU has AVX-512.
namespace rs::avx512 {
#define RS_SIMD_TEST_KERNELS(X) X(NoiseKernel) X(PatternKernel) X(TextureKernel) X(BsdfKernel) X(ShaderKernel) X(SurfacePointKernel)
#define RS_DECLARE_RUN(K) \
  void run_lanes(const test::K& kern, const float* const* in, size_t n_in, float* const* out, size_t n_out, size_t n);
RS_SIMD_TEST_KERNELS(RS_DECLARE_RUN)
#undef RS_DECLARE_RUN
}  // namespace rs::avx512
