#include "integrator/ray_capture.h"
#include <algorithm>
#include <cstring>
#include <tuple>
#include "core/error.h"

namespace rs {

namespace {

uint64_t mix64(uint64_t x) {  // splitmix64's finalizer
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

bool key_less(const CapturedRay& a, const CapturedRay& b) {
  return std::tie(a.key, a.pixel, a.sample) < std::tie(b.key, b.pixel, b.sample);
}

}  // namespace

std::string capture_kind_name(bool shadow, uint32_t bounce) {
  if (shadow) return "shadow" + std::to_string(bounce);
  return bounce == 0 ? "camera" : "bounce" + std::to_string(bounce);
}

RayCapture::RayCapture(uint64_t limit, uint32_t seed) : limit_(limit), seed_(seed) {
  if (limit < 1) throw InputError("--capture-limit must be at least 1");
}

void RayCapture::add(bool shadow, uint32_t bounce, std::vector<CapturedRay>& rays) {
  const uint64_t kind = (uint64_t(bounce) << 1 | (shadow ? 1u : 0u)) + 1;
  for (CapturedRay& r : rays)
    r.key = mix64(mix64(mix64(uint64_t(seed_) ^ kind * 0x9e3779b97f4a7c15ull) ^ r.pixel) ^ r.sample);
  const std::string name = capture_kind_name(shadow, bounce);
  std::lock_guard<std::mutex> lock(mutex_);
  CapturedKind& k = kinds_[name];
  k.shadow = shadow;
  k.bounce = bounce;
  k.traced += rays.size();
  // bottom-`limit` keys: every ray until the limit, then a max-heap whose top is the first ray
  // to drop
  for (const CapturedRay& r : rays) {
    if (k.rays.size() < limit_) {
      k.rays.push_back(r);
      if (k.rays.size() == limit_) std::make_heap(k.rays.begin(), k.rays.end(), key_less);
    } else if (key_less(r, k.rays.front())) {
      std::pop_heap(k.rays.begin(), k.rays.end(), key_less);
      k.rays.back() = r;
      std::push_heap(k.rays.begin(), k.rays.end(), key_less);
    }
  }
}

std::map<std::string, CapturedKind> RayCapture::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [name, k] : kinds_)
    std::sort(k.rays.begin(), k.rays.end(), [](const CapturedRay& a, const CapturedRay& b) {
      return std::tie(a.pixel, a.sample) < std::tie(b.pixel, b.sample);
    });
  return std::move(kinds_);
}

}  // namespace rs
