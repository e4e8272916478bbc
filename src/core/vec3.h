// Small scalar vector types used by every layer (kernels included, so everything is RS_INLINE).
#pragma once
#include <cmath>
#include <algorithm>
#include "core/platform.h"

namespace rs {

struct Vec2 {
  float x = 0, y = 0;
};

struct Vec3 {
  float x = 0, y = 0, z = 0;
  constexpr Vec3() = default;
  constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
  constexpr explicit Vec3(float s) : x(s), y(s), z(s) {}
  RS_INLINE float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  RS_INLINE float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

RS_INLINE Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
RS_INLINE Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
RS_INLINE Vec3 operator*(Vec3 a, Vec3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
RS_INLINE Vec3 operator/(Vec3 a, Vec3 b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
RS_INLINE Vec3 operator*(Vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
RS_INLINE Vec3 operator*(float s, Vec3 a) { return a * s; }
RS_INLINE Vec3 operator/(Vec3 a, float s) { return a * (1.0f / s); }
RS_INLINE Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
RS_INLINE Vec3& operator+=(Vec3& a, Vec3 b) { return a = a + b; }
RS_INLINE Vec3& operator-=(Vec3& a, Vec3 b) { return a = a - b; }
RS_INLINE Vec3& operator*=(Vec3& a, Vec3 b) { return a = a * b; }
RS_INLINE Vec3& operator*=(Vec3& a, float s) { return a = a * s; }
RS_INLINE bool operator==(Vec3 a, Vec3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

RS_INLINE float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
RS_INLINE Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
RS_INLINE float length(Vec3 a) { return std::sqrt(dot(a, a)); }
RS_INLINE Vec3 normalize(Vec3 a) { return a / length(a); }
RS_INLINE Vec3 min(Vec3 a, Vec3 b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
RS_INLINE Vec3 max(Vec3 a, Vec3 b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
RS_INLINE float max_component(Vec3 a) { return std::max(a.x, std::max(a.y, a.z)); }
RS_INLINE bool is_finite(Vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }
RS_INLINE float luminance(Vec3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

}  // namespace rs
