// Mutation smoke test for the loaders (groundwork for a real fuzzer): truncated, bit-flipped,
// digit-mutated and random versions of small valid files must load or throw InputError, and
// nothing else (no crash, no other exception; run it under ASan/UBSan to catch bad reads).
#include <gtest/gtest.h>
#include <cstring>
#include <iterator>
#include <random>
#include <typeinfo>
#include "scenes/load_scene.h"
#include "scene_test_util.h"

namespace rs {
namespace {

using test::GltfBuilder;
using test::TempDir;

/// A small file touching most loader paths: hierarchy, TRS, normals, UVs, strip, material,
/// embedded texture, camera.
GltfBuilder rich_doc() {
  GltfBuilder b;
  const unsigned char bmp_header[] = {'B', 'M'};  // not a full image: decoding fails -> warning path
  int img = b.add_view(bmp_header, sizeof bmp_header);
  b.doc["images"] = {{{"bufferView", img}, {"mimeType", "image/png"}}};
  b.doc["textures"] = {{{"source", 0}}};
  b.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"roughnessFactor", 0.5}}},
                  {"emissiveFactor", {1, 1, 1}}});
  int pos = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
  int nrm = b.add_floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
  int uv = b.add_floats({0, 0, 1, 0, 0, 1, 1, 1}, 2);
  int idx = b.add_u8({0, 1, 2, 3});
  int mesh = b.add_mesh(pos, idx, 5, 0, nrm, uv);
  b.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}}}}};
  int child = b.add_node({{"mesh", mesh}, {"rotation", {0, 0, 0, 1}}, {"scale", {1, 2, 3}}}, false);
  b.add_node({{"mesh", mesh}, {"translation", {1, 2, 3}}, {"children", {child}}});
  b.add_node({{"camera", 0}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1}}});
  return b;
}

const char* const small_obj =
    "mtllib fuzz.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n"
    "vn 0 0 1\nvt 0 0\nvt 1 0\nvt 1 1\n"
    "o a\nusemtl red\nf 1/1/1 2/2/1 3/3/1 4/1/1\n"
    "o b\nusemtl glass\nf 1 2 5\nf -1 -2 -3 -4 -5\n";
const char* const small_mtl = "newmtl red\nKd 1 0 0\nKs 0.1 0.1 0.1\nNs 20\nnewmtl glass\nNi 1.5\nillum 7\nKe 0 0 1\n";

/// Loads path; success and InputError are fine, anything else fails the test.
void load_expecting_input_error_or_success(const std::string& path, const std::string& what) {
  try {
    Scene s = load_scene(path);
    for (size_t i = 0; i < s.mesh.indices.size(); ++i) ASSERT_LT(s.mesh.indices[i], s.mesh.positions.size()) << what;
    ASSERT_EQ(s.mesh.material.size() * 3, s.mesh.indices.size()) << what;
    for (uint32_t m : s.mesh.material) ASSERT_LT(m, s.materials.size()) << what;
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": unexpected " << typeid(e).name() << ": " << e.what();
  }
}

/// Truncations, byte mutations and random buffers of `original`, each loaded as `name`.
void fuzz_bytes(const std::vector<unsigned char>& original, const TempDir& dir, const std::string& name, uint32_t seed,
                int rounds) {
  std::mt19937 rng(seed);
  const std::string path = dir.path(name);
  for (int r = 0; r < rounds; ++r) {
    std::vector<unsigned char> b = original;
    switch (r % 4) {
      case 0:  // truncate
        b.resize(rng() % (b.size() + 1));
        break;
      case 1:  // overwrite a few bytes
        for (int k = 0, n = 1 + int(rng() % 8); k < n; ++k) b[rng() % b.size()] = uint8_t(rng());
        break;
      case 2:  // overwrite a few 32-bit words with extreme values
        for (int k = 0, n = 1 + int(rng() % 3); k < n && b.size() >= 4; ++k) {
          const uint32_t extremes[] = {0, 1, 0x7FFFFFFF, 0x80000000, 0xFFFFFFFF, 0x7FC00000 /* NaN */, uint32_t(rng())};
          uint32_t v = extremes[rng() % 7];
          std::memcpy(&b[(rng() % (b.size() - 3)) & ~size_t(3)], &v, 4);
        }
        break;
      default:  // random bytes, keeping the first 12 (magic/header) half of the time
        for (size_t i = (r & 4) ? 12 : 0; i < b.size(); ++i) b[i] = uint8_t(rng());
        b.resize(rng() % (2 * b.size() + 1));
    }
    test::write_file(path, b.data(), b.size());
    load_expecting_input_error_or_success(path, name + " round " + std::to_string(r));
  }
}

/// Mutates the numbers of a text file (JSON or OBJ): most mutants stay parseable and reach
/// the index and range checks rather than the syntax errors.
void fuzz_numbers(const std::string& original, const TempDir& dir, const std::string& name, uint32_t seed, int rounds) {
  std::mt19937 rng(seed);
  const char* const replacements[] = {"0", "-1", "3", "7", "255", "65536", "2147483648", "1e308", "nan", "-0.5", "9"};
  const std::string path = dir.path(name);
  std::vector<size_t> digits;
  for (size_t i = 0; i < original.size(); ++i)
    if (original[i] >= '0' && original[i] <= '9') digits.push_back(i);
  for (int r = 0; r < rounds; ++r) {
    std::string s = original;
    for (int k = 0, n = 1 + int(rng() % 3); k < n; ++k) {
      size_t at = digits[rng() % digits.size()];
      if (at >= s.size() || s[at] < '0' || s[at] > '9') continue;
      s.replace(at, 1, replacements[rng() % std::size(replacements)]);
    }
    test::write_file(path, s);
    load_expecting_input_error_or_success(path, name + " round " + std::to_string(r));
  }
}

TEST(LoaderFuzz, MutatedGlbOnlyLoadsOrThrowsInputError) {
  TempDir dir;
  fuzz_bytes(rich_doc().glb_bytes(), dir, "fuzz.glb", 1, 400);
}

TEST(LoaderFuzz, MutatedGltfJsonOnlyLoadsOrThrowsInputError) {
  TempDir dir;
  GltfBuilder b = rich_doc();
  std::string path = b.write_gltf(dir, "base.gltf", "base.bin");  // JSON-only mutations
  std::vector<unsigned char> bytes = test::read_bytes(path);
  fuzz_numbers(std::string(bytes.begin(), bytes.end()), dir, "fuzz.gltf", 2, 300);
  fuzz_bytes(bytes, dir, "fuzzb.gltf", 3, 100);
}

TEST(LoaderFuzz, MutatedObjOnlyLoadsOrThrowsInputError) {
  TempDir dir;
  test::write_file(dir.path("fuzz.mtl"), small_mtl);
  fuzz_numbers(small_obj, dir, "fuzz.obj", 4, 300);
  const std::string obj = small_obj;
  fuzz_bytes(std::vector<unsigned char>(obj.begin(), obj.end()), dir, "fuzzb.obj", 5, 200);
}

}  // namespace
}  // namespace rs
