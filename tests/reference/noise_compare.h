// Comparison of a render with a reference within their own noise. Each side is several renders
// of independent seeds: their pixel-wise spread estimates the variance of their mean, so the
// tolerance comes from the images themselves, not from a hand-picked threshold. An exact
// (noise-free) reference is one image.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>
#include "image/film.h"

namespace rs::test {

/// One channel of one block: means of test and reference, the standard deviation of their
/// difference and the z-score (difference / sigma).
struct BlockZ {
  int bx = -1, by = -1, channel = 0;
  double test = 0, ref = 0, sigma = 0, z = 0;
};

struct ImageComparison {
  std::array<double, 3> mean_test{}, mean_ref{}, mean_sigma{};  ///< sigma of mean_test - mean_ref
  size_t block_channels = 0;  ///< blocks compared times 3 channels
  size_t beyond = 0;          ///< of those, |z| > z_limit
  double z_limit = 3.0;
  BlockZ worst;               ///< largest |z|
  std::vector<BlockZ> beyond_list;  ///< the first few block-channels beyond z_limit

  double relative(int c) const { return mean_test[c] / mean_ref[c] - 1.0; }
  double relative_sigma(int c) const { return mean_sigma[c] / mean_ref[c]; }
  double beyond_fraction() const { return block_channels ? double(beyond) / double(block_channels) : 0.0; }
  std::string describe() const {
    char buf[512];
    std::string s = "image mean vs reference:";
    for (int c = 0; c < 3; ++c) {
      std::snprintf(buf, sizeof buf, " %c %+.3f%% (sigma %.3f%%)", "RGB"[c], 100 * relative(c), 100 * relative_sigma(c));
      s += buf;
    }
    std::snprintf(buf, sizeof buf,
                  "\nblocks beyond %.0f sigma: %zu of %zu block-channels (%.2f%%); worst block (%d, %d) %c: %.5g vs "
                  "%.5g, sigma %.3g, z = %+.2f",
                  z_limit, beyond, block_channels, 100 * beyond_fraction(), worst.bx, worst.by, "RGB"[worst.channel],
                  worst.test, worst.ref, worst.sigma, worst.z);
    s += buf;
    if (beyond > 1) {
      s += "\nbeyond:";
      for (const BlockZ& b : beyond_list) {
        std::snprintf(buf, sizeof buf, " (%d, %d) %c %+.1f%% z %+.1f;", b.bx, b.by, "RGB"[b.channel],
                      100 * (b.test / b.ref - 1), b.z);
        s += buf;
      }
    }
    return s;
  }
};

/// Sample mean and variance of that mean, per channel, over renders of independent seeds.
struct SeedStats {
  const std::vector<const Film*>& films;
  void at(size_t i, int c, double* mean, double* var_of_mean) const {
    const size_t n = films.size();
    double sum = 0, sq = 0;
    for (const Film* f : films) sum += double(f->rgb[3 * i + size_t(c)]);
    const double m = sum / double(n);
    for (const Film* f : films) {
      const double d = double(f->rgb[3 * i + size_t(c)]) - m;
      sq += d * d;
    }
    *mean = m;
    *var_of_mean = n > 1 ? sq / double(n - 1) / double(n) : 0.0;
  }
};

/// Compares the mean of `test` (renders of independent seeds, at least two) with the mean of
/// `ref` (two or more seeds, or one noise-free image). Each pixel's variance of the mean comes
/// from the spread of its seeds (the unbiased sample variance / number of seeds); pixels are
/// independent, so a block's variance is the sum over its pixels / n^2. Blocks are block x
/// block pixels; with a mask (one byte per pixel, 1 = compare) only masked pixels count and a
/// block needs at least 3/4 of its pixels masked. A floor on sigma of 1e-5 of the block value
/// (or of the image mean, if larger) absorbs float rounding where both sides are noise-free
/// (pixels that see only the sky, or no light at all). ref_mantissa_bits > 0 says the reference
/// was stored with that many mantissa bits (10: half float): its rounding, the same in every
/// seed where a region is noise-free, adds a uniform error of one ulp, variance ulp^2 / 12.
inline ImageComparison compare_within_noise(const std::vector<const Film*>& test, const std::vector<const Film*>& ref,
                                            int block = 8, const std::vector<uint8_t>* mask = nullptr,
                                            int ref_mantissa_bits = 0, double z_limit = 3.0) {
  ImageComparison out;
  out.z_limit = z_limit;
  const int w = test.at(0)->width, h = test.at(0)->height;
  const SeedStats ts{test}, rs{ref};
  const auto pixel = [&](int x, int y, int c, double* t, double* r, double* var) {
    const size_t i = size_t(y) * size_t(w) + size_t(x);
    double vt, vr;
    ts.at(i, c, t, &vt);
    rs.at(i, c, r, &vr);
    *var = vt + vr;
  };
  const auto in = [&](int x, int y) { return !mask || (*mask)[size_t(y) * w + x] != 0; };

  std::array<double, 3> st{}, sr{}, sv{};
  size_t n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!in(x, y)) continue;
      ++n;
      for (int c = 0; c < 3; ++c) {
        double t, r, v;
        pixel(x, y, c, &t, &r, &v);
        st[size_t(c)] += t;
        sr[size_t(c)] += r;
        sv[size_t(c)] += v;
      }
    }
  for (int c = 0; c < 3; ++c) {
    out.mean_test[size_t(c)] = n ? st[size_t(c)] / double(n) : 0.0;
    out.mean_ref[size_t(c)] = n ? sr[size_t(c)] / double(n) : 0.0;
    out.mean_sigma[size_t(c)] = n ? std::sqrt(sv[size_t(c)]) / double(n) : 0.0;
  }

  for (int by = 0; by + block <= h; by += block)
    for (int bx = 0; bx + block <= w; bx += block) {
      int m = 0;
      std::array<double, 3> bt{}, br{}, bv{};
      for (int y = by; y < by + block; ++y)
        for (int x = bx; x < bx + block; ++x) {
          if (!in(x, y)) continue;
          ++m;
          for (int c = 0; c < 3; ++c) {
            double t, r, v;
            pixel(x, y, c, &t, &r, &v);
            bt[size_t(c)] += t;
            br[size_t(c)] += r;
            bv[size_t(c)] += v;
          }
        }
      if (4 * m < 3 * block * block) continue;
      for (int c = 0; c < 3; ++c) {
        BlockZ z;
        z.bx = bx / block;
        z.by = by / block;
        z.channel = c;
        z.test = bt[size_t(c)] / m;
        z.ref = br[size_t(c)] / m;
        const double floor = 1e-5 * std::max({std::fabs(z.test), std::fabs(z.ref), out.mean_ref[size_t(c)]});
        const double ulp = ref_mantissa_bits > 0 && z.ref > 0.0 ? std::ldexp(1.0, std::ilogb(z.ref) - ref_mantissa_bits) : 0.0;
        z.sigma = std::sqrt(bv[size_t(c)] / (double(m) * m) + floor * floor + ulp * ulp / 12.0);
        const double d = z.test - z.ref;
        z.z = d == 0.0 ? 0.0 : z.sigma > 0.0 ? d / z.sigma : std::copysign(INFINITY, d);
        ++out.block_channels;
        if (std::fabs(z.z) > z_limit) {
          ++out.beyond;
          if (out.beyond_list.size() < 12) out.beyond_list.push_back(z);
        }
        if (out.worst.bx < 0 || std::fabs(z.z) > std::fabs(out.worst.z)) out.worst = z;
      }
    }
  return out;
}

}  // namespace rs::test
