// Vec3v<W>: a 3-vector of W lanes (SoA in registers), and Frame<W>, an orthonormal shading
// basis. W = 1 is a plain float vector, so shading code written with these is the scalar code.
#pragma once
#include "core/vec3.h"
#include "simd/vmath.h"
#include "simd/vtypes.h"

namespace rs {

template <int W>
struct Vec3v {
  vfloat<W> x, y, z;
  RS_INLINE Vec3v() = default;
  RS_INLINE Vec3v(vfloat<W> x_, vfloat<W> y_, vfloat<W> z_) : x(x_), y(y_), z(z_) {}
  /// Broadcast of a scalar vector to every lane.
  RS_INLINE explicit Vec3v(Vec3 v) : x(v.x), y(v.y), z(v.z) {}
  RS_INLINE explicit Vec3v(vfloat<W> s) : x(s), y(s), z(s) {}
  /// Lane i as a scalar Vec3.
  RS_INLINE Vec3 lane3(int i) const { return {lane(x, i), lane(y, i), lane(z, i)}; }
};

template <int W> RS_INLINE Vec3v<W> operator+(const Vec3v<W>& a, const Vec3v<W>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <int W> RS_INLINE Vec3v<W> operator-(const Vec3v<W>& a, const Vec3v<W>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <int W> RS_INLINE Vec3v<W> operator*(const Vec3v<W>& a, const Vec3v<W>& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
template <int W> RS_INLINE Vec3v<W> operator/(const Vec3v<W>& a, const Vec3v<W>& b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
template <int W> RS_INLINE Vec3v<W> operator*(const Vec3v<W>& a, vfloat<W> s) { return {a.x * s, a.y * s, a.z * s}; }
template <int W> RS_INLINE Vec3v<W> operator*(vfloat<W> s, const Vec3v<W>& a) { return a * s; }
template <int W> RS_INLINE Vec3v<W> operator-(const Vec3v<W>& a) { return {-a.x, -a.y, -a.z}; }
template <int W> RS_INLINE Vec3v<W>& operator+=(Vec3v<W>& a, const Vec3v<W>& b) { return a = a + b; }
template <int W> RS_INLINE Vec3v<W>& operator*=(Vec3v<W>& a, const Vec3v<W>& b) { return a = a * b; }

template <int W> RS_INLINE vfloat<W> dot(const Vec3v<W>& a, const Vec3v<W>& b) {
  return fmadd(a.x, b.x, fmadd(a.y, b.y, a.z * b.z));
}
template <int W> RS_INLINE Vec3v<W> cross(const Vec3v<W>& a, const Vec3v<W>& b) {
  return {fmsub(a.y, b.z, a.z * b.y), fmsub(a.z, b.x, a.x * b.z), fmsub(a.x, b.y, a.y * b.x)};
}
template <int W> RS_INLINE vfloat<W> length(const Vec3v<W>& a) { return vsqrt(dot(a, a)); }
template <int W> RS_INLINE Vec3v<W> normalize(const Vec3v<W>& a) { return a * rcp(length(a)); }
template <int W> RS_INLINE Vec3v<W> select(vmask<W> m, const Vec3v<W>& a, const Vec3v<W>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
template <int W> RS_INLINE vfloat<W> max_component(const Vec3v<W>& a) { return vmax(a.x, vmax(a.y, a.z)); }
template <int W> RS_INLINE vfloat<W> average(const Vec3v<W>& a) { return (a.x + a.y + a.z) * vfloat<W>(1.0f / 3.0f); }
template <int W> RS_INLINE vfloat<W> luminance(const Vec3v<W>& c) {
  using F = vfloat<W>;
  return fmadd(F(0.2126f), c.x, fmadd(F(0.7152f), c.y, F(0.0722f) * c.z));
}
template <int W> RS_INLINE Vec3v<W> lerp(vfloat<W> t, const Vec3v<W>& a, const Vec3v<W>& b) {
  return {vlerp<W>(t, a.x, b.x), vlerp<W>(t, a.y, b.y), vlerp<W>(t, a.z, b.z)};
}

/// Gathers three consecutive floats base[3 idx + 0..2] (an array of Vec3) per lane.
template <int W> RS_INLINE Vec3v<W> gather3(const float* base, vint<W> idx) {
  vint<W> i3 = idx * vint<W>(3);
  return {gather(base, i3), gather(base + 1, i3), gather(base + 2, i3)};
}
/// Gathers base[idx] from three separate arrays (SoA).
template <int W> RS_INLINE Vec3v<W> gather_soa(const float* const* base, vint<W> idx) {
  return {gather(base[0], idx), gather(base[1], idx), gather(base[2], idx)};
}

/// Orthonormal basis (s, t, n) around a unit normal n (Duff et al. 2017, branchless).
template <int W>
struct Frame {
  Vec3v<W> s, t, n;
  RS_INLINE Frame() = default;
  RS_INLINE explicit Frame(const Vec3v<W>& nn) : n(nn) {
    using F = vfloat<W>;
    F sign = copysign_(F(1.0f), n.z);
    F a = -rcp(sign + n.z);
    F b = n.x * n.y * a;
    s = {fmadd(sign * n.x * n.x, a, F(1.0f)), sign * b, -sign * n.x};
    t = {b, fmadd(n.y * n.y, a, sign), -n.y};
  }
  RS_INLINE Vec3v<W> to_local(const Vec3v<W>& v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
  RS_INLINE Vec3v<W> to_world(const Vec3v<W>& v) const {
    return {fmadd(v.x, s.x, fmadd(v.y, t.x, v.z * n.x)), fmadd(v.x, s.y, fmadd(v.y, t.y, v.z * n.y)),
            fmadd(v.x, s.z, fmadd(v.y, t.z, v.z * n.z))};
  }
};

}  // namespace rs
