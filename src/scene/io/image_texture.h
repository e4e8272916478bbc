// Image textures for the loaders: stb_image decoding and sRGB -> linear conversion.
#pragma once
#include <cstddef>
#include <string>
#include <vector>
#include "scene/texture.h"

namespace rs {

/// Largest texture accepted, in pixels; bigger images are refused (a warning in the loaders)
/// instead of allocating gigabytes for a hostile header.
constexpr size_t max_texture_pixels = size_t(1) << 26;

/// Decodes an 8-bit sRGB image (any format stb_image reads: PNG, JPEG, BMP, TGA, ...) held in
/// memory into out (linear RGB, row 0 at the top; alpha is dropped). Returns false and sets
/// *error (no file name) when the bytes are not a decodable image or it is too large.
bool decode_texture(const unsigned char* bytes, size_t size, Texture* out, std::string* error);

/// Reads and decodes an image file; false and *error (no file name) on failure.
bool load_texture_file(const std::string& path, Texture* out, std::string* error);

/// One image to decode: encoded bytes in memory (bytes != nullptr) or else the file `file`.
struct TextureJob {
  const unsigned char* bytes = nullptr;
  size_t size = 0;
  std::string file;
  Texture result;     ///< decoded texture when ok (result.name is left to the caller)
  std::string error;  ///< why it failed otherwise
  bool ok = false;
};

/// Runs every job, several at once on separate threads (decoding large JPEGs dominates the
/// load time of textured scenes). Never throws; failures land in each job's error.
void decode_textures(std::vector<TextureJob>* jobs);

}  // namespace rs
