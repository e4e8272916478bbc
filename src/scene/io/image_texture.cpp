#include "scene/io/image_texture.h"
#include <algorithm>
#include <atomic>
#include <climits>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>
#include <vector>
#include <stb_image.h>

namespace rs {

namespace {

std::string stb_reason() {
  const char* r = stbi_failure_reason();
  return std::string("cannot decode image (") + (r ? r : "unknown format") + ")";
}

}  // namespace

bool decode_texture(const unsigned char* bytes, size_t size, Texture* out, std::string* error) {
  if (size == 0 || size > size_t(INT_MAX)) {
    *error = size == 0 ? "empty image data" : "image data too large";
    return false;
  }
  // Read the header first so a hostile size never reaches the allocation.
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(bytes, int(size), &w, &h, &comp)) {
    *error = stb_reason();
    return false;
  }
  if (w <= 0 || h <= 0 || size_t(w) * size_t(h) > max_texture_pixels) {
    *error = "image too large (" + std::to_string(w) + "x" + std::to_string(h) + ")";
    return false;
  }
  unsigned char* pixels = stbi_load_from_memory(bytes, int(size), &w, &h, &comp, 3);
  if (!pixels) {
    *error = stb_reason();
    return false;
  }
  // Kept 8-bit: lookups decode through srgb8_table, to the same floats a decode here would give.
  const size_t n = size_t(w) * size_t(h);
  out->width = w;
  out->height = h;
  out->rgb.clear();
  out->srgb8.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char* p = pixels + 3 * i;
    out->srgb8[i] = uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16;
  }
  stbi_image_free(pixels);
  return true;
}

bool load_texture_file(const std::string& path, Texture* out, std::string* error) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    *error = "file not found";
    return false;
  }
  if (!std::filesystem::is_regular_file(path, ec)) {  // a FIFO or device would block or never end
    *error = "not a regular file";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open image file";
    return false;
  }
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    *error = "cannot read image file";
    return false;
  }
  return decode_texture(bytes.data(), bytes.size(), out, error);
}

void decode_textures(std::vector<TextureJob>* jobs) {
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < jobs->size();) {
      TextureJob& j = (*jobs)[i];
      try {
        j.ok = j.bytes ? decode_texture(j.bytes, j.size, &j.result, &j.error)
                       : load_texture_file(j.file, &j.result, &j.error);
      } catch (const std::exception&) {  // bad_alloc on a huge (but allowed) image
        j.ok = false;
        j.error = "out of memory decoding the image";
      }
    }
  };
  const size_t threads = std::min<size_t>(jobs->size(), std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  try {
    for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  } catch (const std::system_error&) {  // no threads available: the caller's thread does it all
  }
  work();
  for (std::thread& t : pool) t.join();
}

}  // namespace rs
