// Counter-based random numbers: a value is a pure function of (seed, pixel, sample, bounce,
// dimension), never of thread or call order, so every render mode draws the same numbers
// for the same path and renders do not depend on the thread count.
#pragma once
#include <cstdint>
#include "core/platform.h"

namespace rs {

/// Dimensions reserved per bounce; callers index dim in [0, dims_per_bounce).
constexpr uint32_t dims_per_bounce = 16;

/// 32-bit integer finaliser ("lowbias32", C. Wellons' hash prospector). Written with only
/// xor, logical shift and 32-bit multiply so U can be uint32_t or a SIMD vuint<W>.
template <class U>
RS_INLINE U hash32(U x) {
  x = x ^ (x >> 16);
  x = x * U(0x7feb352du);
  x = x ^ (x >> 15);
  x = x * U(0x846ca68bu);
  x = x ^ (x >> 16);
  return x;
}

/// The part of a key that is fixed for a whole path: (seed, pixel, sample), hashed once per path
/// so that each of the path's random numbers then costs one hash (rng_bits_at).
template <class U>
RS_INLINE U rng_path_key(uint32_t seed, U pixel, U sample) {
  U h = U(hash32(seed * 0x9e3779b9u + 0x632be5abu));  // uniform across lanes: hashed once, scalar
  h = hash32(h ^ pixel);
  h = hash32(h ^ sample);
  return h;
}

/// Random bits for dimension dim of bounce `bounce` of the path with key `key`. The golden-ratio
/// multiply spreads the small counter over all 32 bits before the hash mixes it with the key.
template <class U>
RS_INLINE U rng_bits_at(U key, U bounce, uint32_t dim) {
  return hash32(key ^ ((bounce * U(dims_per_bounce) + U(dim)) * U(0x9e3779b9u)));
}

/// Random bits for one (seed, pixel, sample, bounce, dim) key.
template <class U>
RS_INLINE U rng_bits(uint32_t seed, U pixel, U sample, U bounce, uint32_t dim) {
  return rng_bits_at(rng_path_key(seed, pixel, sample), bounce, dim);
}

/// Uniform float in [0, 1) from the top 24 bits.
RS_INLINE float bits_to_unit_float(uint32_t bits) { return float(bits >> 8) * 0x1p-24f; }

RS_INLINE float rng_uniform(uint32_t seed, uint32_t pixel, uint32_t sample, uint32_t bounce, uint32_t dim) {
  return bits_to_unit_float(rng_bits<uint32_t>(seed, pixel, sample, bounce, dim));
}

/// Per-path random stream: the path's key (seed, pixel, sample), bounce advanced by the integrator.
struct PathRng {
  uint32_t key;
  PathRng(uint32_t seed, uint32_t pixel, uint32_t sample) : key(rng_path_key<uint32_t>(seed, pixel, sample)) {}
  RS_INLINE float get(uint32_t bounce, uint32_t dim) const {
    return bits_to_unit_float(rng_bits_at<uint32_t>(key, bounce, dim));
  }
};

}  // namespace rs
