#include "shade/env_light.h"
#include <algorithm>
#include <cmath>
#include "core/error.h"

namespace rs {

namespace {

constexpr double pi_d = 3.14159265358979323846;

float luminance_of(const float* c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

/// Normalised CDF of n weights into cdf[0..n] (cdf[0] = 0, cdf[n] = 1); all-zero weights give
/// the uniform CDF. Returns the mean weight. Accumulated in double so long rows stay monotone.
double build_cdf(const float* w, int n, float* cdf) {
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += double(w[i]);
  double acc = 0;
  cdf[0] = 0.0f;
  for (int i = 1; i <= n; ++i) {
    acc += double(w[i - 1]);
    cdf[i] = sum > 0 ? float(acc / sum) : float(double(i) / n);
  }
  cdf[n] = 1.0f;
  return sum / n;
}

/// Pixel (x, y) and sin(theta) of direction d (need not be unit); false for a zero vector.
bool map_pixel(const EnvLightView& env, Vec3 d, int& x, int& y, float& sin_theta) {
  const float len = length(d);
  if (!(len > 0.0f)) return false;
  d = d / len;
  const float cos_theta = std::clamp(d.y, -1.0f, 1.0f);
  const float u = std::atan2(d.x, -d.z) / (2.0f * float(pi_d)) + 0.5f;
  const float v = std::acos(cos_theta) / float(pi_d);
  x = std::clamp(int(u * float(env.width)), 0, env.width - 1);
  y = std::clamp(int(v * float(env.height)), 0, env.height - 1);
  sin_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
  return true;
}

}  // namespace

Vec3 env_radiance(const EnvLightView& env, Vec3 d) {
  int x, y;
  float s;
  if (env.constant && dot(d, d) > 0.0f) return {env.rgb[0], env.rgb[1], env.rgb[2]};  // no atan2 / acos for a uniform sky
  if (!env.rgb || !map_pixel(env, d, x, y, s)) return Vec3(0.0f);
  const float* p = env.rgb + (size_t(y) * size_t(env.width) + size_t(x)) * 3;
  return {p[0], p[1], p[2]};
}

float env_pdf(const EnvLightView& env, Vec3 d) {
  int x, y;
  float sin_theta;
  if (!env.func || !(env.integral > 0.0f) || !map_pixel(env, d, x, y, sin_theta) || sin_theta <= 0.0f) return 0.0f;
  // pdf over (u, v) is func / integral; dω = 2π² sin(theta) du dv
  const float pdf_uv = env.func[size_t(y) * size_t(env.width) + size_t(x)] / env.integral;
  return pdf_uv / (2.0f * float(pi_d * pi_d) * sin_theta);
}

EnvLight::EnvLight(int width, int height, std::vector<float> rgb, float scale)
    : width_(width), height_(height), rgb_(std::move(rgb)) {
  RS_CHECK(width >= 1 && height >= 1, "environment map size");
  RS_CHECK(rgb_.size() == size_t(width) * size_t(height) * 3, "environment map pixel count");
  RS_CHECK(std::isfinite(scale) && scale >= 0.0f, "environment scale");
  for (float& v : rgb_) {
    RS_CHECK(std::isfinite(v) && v >= 0.0f, "environment map has negative or non-finite pixels");
    v *= scale;
  }
  const size_t w = size_t(width), h = size_t(height);
  func_.resize(w * h);
  conditional_.resize(h * (w + 1));
  marginal_.resize(h + 1);
  std::vector<float> row_mean(h);
  for (size_t y = 0; y < h; ++y) {
    // Rows are weighted by sin(theta) of their centre: equirectangular pixels shrink toward the poles.
    const double theta0 = pi_d * double(y) / double(h), theta1 = pi_d * double(y + 1) / double(h);
    const float sin_c = float(std::sin(pi_d * (double(y) + 0.5) / double(h)));
    const double pixel_sr = 2.0 * pi_d / double(w) * (std::cos(theta0) - std::cos(theta1));
    for (size_t x = 0; x < w; ++x) {
      const float* c = &rgb_[(y * w + x) * 3];
      func_[y * w + x] = luminance_of(c) * sin_c;
      power_ += (double(c[0]) + c[1] + c[2]) / 3.0 * pixel_sr;
    }
    row_mean[y] = float(build_cdf(&func_[y * w], width, &conditional_[y * (w + 1)]));
  }
  integral_ = build_cdf(row_mean.data(), height, marginal_.data());
}

EnvLight EnvLight::constant(Vec3 radiance) {
  // One column of 64 rows: the pdf follows sin(theta) to within a few percent away from the
  // poles, close to uniform sphere sampling, which is what a constant environment wants.
  constexpr int rows = 64;
  std::vector<float> rgb;
  rgb.reserve(rows * 3);
  for (int i = 0; i < rows; ++i) rgb.insert(rgb.end(), {radiance.x, radiance.y, radiance.z});
  EnvLight e(1, rows, std::move(rgb), 1.0f);
  e.constant_ = true;
  return e;
}

EnvLightView EnvLight::view() const {
  EnvLightView v;
  if (rgb_.empty()) return v;
  v.width = width_;
  v.height = height_;
  v.rgb = rgb_.data();
  v.func = func_.data();
  v.marginal_cdf = marginal_.data();
  v.conditional_cdf = conditional_.data();
  v.integral = float(integral_);
  v.constant = constant_;
  return v;
}

}  // namespace rs
