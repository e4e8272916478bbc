// Test helpers for the scene loaders: a per-test temp folder, file writers and a tiny glTF
// builder (JSON via nlohmann, binary data as a base64 data URI, an external .bin or a GLB).
#pragma once
#include <gtest/gtest.h>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include <unistd.h>
#include "core/error.h"

namespace rs::test {

using nlohmann::json;

/// A fresh folder for the running test, removed at destruction.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("rs_scene_") + std::to_string(::getpid()) + "_" +
                       (info ? std::string(info->test_suite_name()) + "_" + info->name() : "x");
    for (char& c : name)
      if (c == '/') c = '_';
    dir_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string path(const std::string& file) const { return (dir_ / file).string(); }

 private:
  std::filesystem::path dir_;
};

inline void write_file(const std::string& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), std::streamsize(size));
  ASSERT_TRUE(out.good()) << path;
}
inline void write_file(const std::string& path, const std::string& text) { write_file(path, text.data(), text.size()); }

inline std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline std::string base64(const std::vector<unsigned char>& d) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  for (size_t i = 0; i < d.size(); i += 3) {
    uint32_t v = uint32_t(d[i]) << 16 | (i + 1 < d.size() ? uint32_t(d[i + 1]) << 8 : 0) |
                 (i + 2 < d.size() ? uint32_t(d[i + 2]) : 0);
    s += t[(v >> 18) & 63];
    s += t[(v >> 12) & 63];
    s += i + 1 < d.size() ? t[(v >> 6) & 63] : '=';
    s += i + 2 < d.size() ? t[v & 63] : '=';
  }
  return s;
}

/// prefix + n + suffix (spelled out: GCC 12 warns falsely on "literal" + std::string chains).
inline std::string numbered(const char* prefix, uint64_t n, const char* suffix) {
  std::string s(prefix);
  s += std::to_string(n);
  s += suffix;
  return s;
}

/// Runs f and expects an InputError whose message names `file` (its path or file name).
template <class F>
void expect_input_error(F&& f, const std::string& file, const std::string& fragment = "") {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << file;
  } catch (const InputError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find(std::filesystem::path(file).filename().string()), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "message must be one line: " << msg;
    if (!fragment.empty()) {
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
  }
}

/// Builds a glTF document: one binary buffer, accessors over it, meshes, nodes, one scene.
class GltfBuilder {
 public:
  json doc = {{"asset", {{"version", "2.0"}}}};
  std::vector<unsigned char> bin;

  GltfBuilder() {
    doc["scenes"] = json::array({json{{"nodes", json::array()}}});
    doc["scene"] = 0;
  }

  /// Appends raw bytes as a new bufferView (4-byte aligned); returns its index.
  int add_view(const void* data, size_t size) {
    while (bin.size() % 4) bin.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
    const auto* p = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), p, p + size);
    doc["bufferViews"].push_back(v);
    return int(doc["bufferViews"].size()) - 1;
  }
  int add_accessor(int view, int component_type, size_t count, const char* type) {
    doc["accessors"].push_back({{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}});
    return int(doc["accessors"].size()) - 1;
  }
  /// VEC3 (or VEC2 with comps = 2) float attribute.
  int add_floats(const std::vector<float>& v, int comps = 3) {
    return add_accessor(add_view(v.data(), v.size() * 4), 5126, v.size() / size_t(comps), comps == 3 ? "VEC3" : "VEC2");
  }
  int add_u8(const std::vector<uint8_t>& v) { return add_accessor(add_view(v.data(), v.size()), 5121, v.size(), "SCALAR"); }
  int add_u16(const std::vector<uint16_t>& v) { return add_accessor(add_view(v.data(), v.size() * 2), 5123, v.size(), "SCALAR"); }
  int add_u32(const std::vector<uint32_t>& v) { return add_accessor(add_view(v.data(), v.size() * 4), 5125, v.size(), "SCALAR"); }

  /// A mesh with one primitive; returns the mesh index.
  int add_mesh(int position, int indices = -1, int mode = -1, int material = -1, int normal = -1, int uv = -1) {
    json p = {{"attributes", {{"POSITION", position}}}};
    if (indices >= 0) p["indices"] = indices;
    if (mode >= 0) p["mode"] = mode;
    if (material >= 0) p["material"] = material;
    if (normal >= 0) p["attributes"]["NORMAL"] = normal;
    if (uv >= 0) p["attributes"]["TEXCOORD_0"] = uv;
    doc["meshes"].push_back({{"primitives", json::array({p})}});
    return int(doc["meshes"].size()) - 1;
  }
  /// A node (extra fields merged in); root = listed in the scene.
  int add_node(json node, bool root = true) {
    doc["nodes"].push_back(node);
    int i = int(doc["nodes"].size()) - 1;
    if (root) doc["scenes"][0]["nodes"].push_back(i);
    return i;
  }
  int add_material(json m) {
    doc["materials"].push_back(m);
    return int(doc["materials"].size()) - 1;
  }
  /// One unit triangle (z = 0) mesh: POSITION accessor first, then the u16 indices; returns
  /// the mesh index.
  int add_triangle_mesh(int material = -1) {
    const int pos = add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
    const int idx = add_u16({0, 1, 2});
    return add_mesh(pos, idx, -1, material);
  }

  /// Writes .gltf with the buffer inline (base64) or as `bin_name` next to it.
  std::string write_gltf(const TempDir& dir, const std::string& name, const std::string& bin_name = "") {
    json d = doc;
    if (!bin.empty()) {
      std::string uri = "data:application/octet-stream;base64," + base64(bin);
      if (!bin_name.empty()) {
        write_file(dir.path(bin_name), bin.data(), bin.size());
        uri = bin_name;
      }
      d["buffers"] = json::array({json{{"byteLength", bin.size()}, {"uri", uri}}});
    }
    std::string path = dir.path(name);
    write_file(path, d.dump());
    return path;
  }
  /// The GLB container bytes (JSON chunk + BIN chunk).
  std::vector<unsigned char> glb_bytes() const {
    json d = doc;
    if (!bin.empty()) d["buffers"] = json::array({json{{"byteLength", bin.size()}}});
    std::string js = d.dump();
    while (js.size() % 4) js += ' ';
    const size_t bin_padded = (bin.size() + 3) / 4 * 4;
    const size_t total = 12 + 8 + js.size() + (bin.empty() ? 0 : 8 + bin_padded);
    std::vector<unsigned char> out(total, 0);
    auto put_u32 = [&](size_t at, uint32_t v) { std::memcpy(out.data() + at, &v, 4); };  // x86: little-endian
    std::memcpy(out.data(), "glTF", 4);
    put_u32(4, 2);
    put_u32(8, uint32_t(total));
    put_u32(12, uint32_t(js.size()));
    put_u32(16, 0x4E4F534A);
    std::memcpy(out.data() + 20, js.data(), js.size());
    if (!bin.empty()) {
      const size_t at = 20 + js.size();
      put_u32(at, uint32_t(bin_padded));
      put_u32(at + 4, 0x004E4942);
      std::memcpy(out.data() + at + 8, bin.data(), bin.size());
    }
    return out;
  }
  std::string write_glb(const TempDir& dir, const std::string& name) const {
    std::vector<unsigned char> bytes = glb_bytes();
    std::string path = dir.path(name);
    write_file(path, bytes.data(), bytes.size());
    return path;
  }
};

}  // namespace rs::test
