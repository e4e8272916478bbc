// Writes the seed corpora of the three harnesses (fuzz/README.md): small valid files that
// between them use every feature the loaders read, so fuzzing starts deep inside the parsers.
// Usage: make_seeds OUT_DIR   (creates OUT_DIR/gltf, OUT_DIR/obj, OUT_DIR/rays)
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include "fuzz_files.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

namespace {

using json = nlohmann::json;
using Bytes = std::vector<uint8_t>;

void save(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary).write(s.data(), std::streamsize(s.size()));
}

std::string base64(const Bytes& b) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < b.size(); i += 3) {
    uint32_t v = uint32_t(b[i]) << 16 | (i + 1 < b.size() ? uint32_t(b[i + 1]) << 8 : 0) |
                 (i + 2 < b.size() ? b[i + 2] : 0);
    out += t[v >> 18 & 63];
    out += t[v >> 12 & 63];
    out += i + 1 < b.size() ? t[v >> 6 & 63] : '=';
    out += i + 2 < b.size() ? t[v & 63] : '=';
  }
  return out;
}

template <class T>
void append(Bytes& b, const std::vector<T>& v) {
  const auto* p = reinterpret_cast<const uint8_t*>(v.data());
  b.insert(b.end(), p, p + v.size() * sizeof(T));
  while (b.size() % 4) b.push_back(0);
}

/// A glTF document under construction: one buffer, views and accessors appended in order.
struct Doc {
  json j = {{"asset", {{"version", "2.0"}}}};
  Bytes bin;

  template <class T>
  int accessor(const std::vector<T>& v, int component_type, const char* type, size_t count, bool normalized = false,
               int target = 0) {
    const size_t off = bin.size();
    append(bin, v);
    json view = {{"buffer", 0}, {"byteOffset", off}, {"byteLength", v.size() * sizeof(T)}};
    if (target) view["target"] = target;
    j["bufferViews"].push_back(view);
    json acc = {{"bufferView", j["bufferViews"].size() - 1}, {"componentType", component_type}, {"count", count},
                {"type", type}};
    if (normalized) acc["normalized"] = true;
    if (std::string(type) == "VEC3" && component_type == 5126) {  // positions carry min/max
      std::vector<float> lo(3, 1e30f), hi(3, -1e30f);
      for (size_t i = 0; i + 2 < v.size(); i += 3)
        for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], float(v[i + c])), hi[c] = std::max(hi[c], float(v[i + c]));
      acc["min"] = lo;
      acc["max"] = hi;
    }
    j["accessors"].push_back(acc);
    return int(j["accessors"].size() - 1);
  }
  int positions(const std::vector<float>& p) { return accessor(p, 5126, "VEC3", p.size() / 3); }
  void primitive(json prim) {
    j["meshes"].push_back({{"primitives", json::array({prim})}});
  }
  /// As .gltf text with the buffer inline (data URI), or with the buffer in the side file b.bin.
  std::string gltf(bool external = false) const {
    json d = j;
    d["buffers"] = json::array({{{"byteLength", bin.size()},
                                 {"uri", external ? std::string("b.bin")
                                                  : "data:application/octet-stream;base64," + base64(bin)}}});
    std::string s = d.dump(1);
    if (external) s += std::string(rs::fuzz::side_separator) + std::string(bin.begin(), bin.end());
    return s;
  }
  /// As .glb: header, JSON chunk, BIN chunk.
  std::string glb() const {
    json d = j;
    d["buffers"] = json::array({{{"byteLength", bin.size()}}});
    std::string js = d.dump();
    while (js.size() % 4) js += ' ';
    Bytes b = bin;
    while (b.size() % 4) b.push_back(0);
    auto u32 = [](std::string& s, uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
    std::string out = "glTF";
    u32(out, 2);
    u32(out, uint32_t(12 + 8 + js.size() + 8 + b.size()));
    u32(out, uint32_t(js.size()));
    out += "JSON";
    out += js;
    u32(out, uint32_t(b.size()));
    out += std::string("BIN\0", 4);
    out.append(b.begin(), b.end());
    return out;
  }
};

const std::vector<float> tri = {0, 0, 0, 1, 0, 0, 0, 1, 0};
const std::vector<float> quad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

Bytes tiny_png() {
  const uint8_t px[2 * 2 * 3] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
  Bytes out;
  stbi_write_png_to_func([](void* ctx, void* data, int n) {
    auto* o = static_cast<Bytes*>(ctx);
    o->insert(o->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + n);
  }, &out, 2, 2, 3, px, 6);
  return out;
}

void gltf_seeds(const std::filesystem::path& dir) {
  int n = 0;
  auto put = [&](const Doc& d) {
    save(dir / ("seed_" + std::to_string(n++) + ".gltf"), d.gltf());
    save(dir / ("seed_" + std::to_string(n++) + ".glb"), d.glb());
  };
  {  // one non-indexed triangle, no scene list (every parentless node is a root)
    Doc d;
    d.primitive({{"attributes", {{"POSITION", d.positions(tri)}}}});
    d.j["nodes"] = json::array({{{"mesh", 0}}});
    put(d);
  }
  {  // indexed quad, u16 indices, normals, uvs, factors, emission with strength
    Doc d;
    const int p = d.positions(quad);
    const int nrm = d.accessor(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, 5126, "VEC3", 4);
    const int uv = d.accessor(std::vector<float>{0, 0, 1, 0, 1, 1, 0, 1}, 5126, "VEC2", 4);
    const int idx = d.accessor(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, 5123, "SCALAR", 6, false, 34963);
    d.primitive({{"attributes", {{"POSITION", p}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}}, {"indices", idx},
                 {"material", 0}, {"mode", 4}});
    d.j["materials"] = json::array(
        {{{"name", "lamp"},
          {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.2, 0.1, 1.0}}, {"metallicFactor", 0.5},
                                    {"roughnessFactor", 0.3}}},
          {"emissiveFactor", {1.0, 0.9, 0.8}},
          {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 5.0}}}}}}});
    d.j["extensionsUsed"] = {"KHR_materials_emissive_strength"};
    d.j["nodes"] = json::array({{{"mesh", 0}}});
    d.j["scenes"] = json::array({{{"nodes", {0}}}});
    d.j["scene"] = 0;
    put(d);
    save(dir / "seed_external.gltf", d.gltf(true));
  }
  {  // u8 strip and u32 fan, matrix and TRS transforms in a hierarchy, a camera
    Doc d;
    const int p = d.positions(quad);
    const int strip = d.accessor(std::vector<uint8_t>{0, 1, 3, 2}, 5121, "SCALAR", 4);
    const int fan = d.accessor(std::vector<uint32_t>{0, 1, 2, 3}, 5125, "SCALAR", 4);
    d.j["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", p}}}, {"indices", strip}, {"mode", 5}},
                                                              {{"attributes", {{"POSITION", p}}}, {"indices", fan}, {"mode", 6}}})}}});
    d.j["cameras"] = json::array(
        {{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.01}, {"aspectRatio", 1.5}}}}});
    d.j["nodes"] = json::array(
        {{{"children", {1, 2}}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1, 1}}},
         {{"mesh", 0}, {"translation", {1, 2, 3}}, {"rotation", {0, 0.7071, 0, 0.7071}}, {"scale", {2, 2, 2}}},
         {{"camera", 0}, {"translation", {0, 0, 5}}}});
    d.j["scenes"] = json::array({{{"nodes", {0}}}});
    put(d);
  }
  {  // base colour texture (PNG in a buffer view), transmission + ior, normalized u16 uvs
    Doc d;
    const int p = d.positions(tri);
    const int uv = d.accessor(std::vector<uint16_t>{0, 0, 65535, 0, 0, 65535}, 5123, "VEC2", 3, true);
    const Bytes png = tiny_png();
    const size_t off = d.bin.size();
    append(d.bin, png);
    d.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", png.size()}});
    d.j["images"] = json::array({{{"bufferView", d.j["bufferViews"].size() - 1}, {"mimeType", "image/png"}}});
    d.j["samplers"] = json::array({{{"magFilter", 9728}, {"wrapS", 10497}}});
    d.j["textures"] = json::array({{{"source", 0}, {"sampler", 0}}});
    d.j["materials"] = json::array(
        {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
          {"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                          {"KHR_materials_ior", {{"ior", 1.5}}}}}}});
    d.primitive({{"attributes", {{"POSITION", p}, {"TEXCOORD_0", uv}}}, {"material", 0}});
    d.j["nodes"] = json::array({{{"mesh", 0}}});
    d.j["scenes"] = json::array({{{"nodes", {0}}}});
    put(d);
  }
  {  // interleaved positions + normals (byteStride), a points primitive, a node used twice
    Doc d;
    std::vector<float> inter = {0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1};
    const size_t off = d.bin.size();
    append(d.bin, inter);
    d.j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", inter.size() * 4}, {"byteStride", 24}});
    d.j["accessors"].push_back({{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"},
                                {"min", {0, 0, 0}}, {"max", {1, 1, 0}}});
    d.j["accessors"].push_back({{"bufferView", 0}, {"byteOffset", 12}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
    d.j["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}},
                                                              {{"attributes", {{"POSITION", 0}}}, {"mode", 0}}})}}});
    d.j["nodes"] = json::array({{{"children", {2}}}, {{"children", {2}}, {"scale", {1, -1, 1}}}, {{"mesh", 0}}});
    d.j["scenes"] = json::array({{{"nodes", {0, 1}}}});
    put(d);
  }
}

void obj_seeds(const std::filesystem::path& dir) {
  const std::string sep(rs::fuzz::side_separator);
  save(dir / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  save(dir / "polys.obj",
       "# quad and pentagon with uvs and normals, negative indices\n"
       "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\n"
       "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 1\n"
       "vn 0 0 1\n"
       "o thing\ng a b\ns off\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"
       "f -5/-5 -4/-4 -3/-3 -1/-1 -2/-2\nf 1//1 2//1 3//1\n");
  save(dir / "mtl.obj",
       "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
       "usemtl red\nf 1/1 2/2 3/3\nusemtl light\nf 2 4 3\nusemtl glass\nf 1 3 4\nusemtl nosuch\nf 1 2 4\n" + sep +
       "newmtl red\nKd 0.8 0.1 0.1\nKs 0.2 0.2 0.2\nNs 50\nillum 2\nmap_Kd t.png\n"
       "newmtl light\nKd 0 0 0\nKe 10 10 10\n"
       "newmtl glass\nKd 1 1 1\nNi 1.5\nd 0.2\nTr 0.8\nillum 7\n");
  save(dir / "misc.obj",
       "v 0 0 0 1\nv 1 0 0\nv 0 1 0\nv 1 1 1 0.5 0.5 0.5\nl 1 2\np 3\n"
       "f 1 2 3\nf 1 2 4\nf 4 4 4\nv nan 0 0\nf 5 1 2\n");
  save(dir / "continued.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \\\n 3\n");
  save(dir / "nomtl.obj", "mtllib missing.mtl\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
}

void rays_seeds(const std::filesystem::path& dir) {
  auto file = [](const char* magic, const std::string& records, uint64_t count) {
    std::string s(magic, 8);
    s.append(reinterpret_cast<const char*>(&count), 8);
    return s + records;
  };
  const float r[8] = {0, 0, -5, 0, 0, 0, 1, 1e30f};
  std::string rays;
  for (int i = 0; i < 3; ++i) rays.append(reinterpret_cast<const char*>(r), sizeof r);
  save(dir / "three.rays", file("RSRAYS01", rays, 3));
  save(dir / "empty.rays", file("RSRAYS01", "", 0));
  const float h[3] = {1.5f, 0.25f, 0.5f};
  const uint32_t prim = 7;
  std::string hits(reinterpret_cast<const char*>(h), sizeof h);
  hits.append(reinterpret_cast<const char*>(&prim), 4);
  save(dir / "one.hits", file("RSHITS01", hits, 1));
  save(dir / "two.occl", file("RSOCCL01", std::string("\1\0", 2), 2));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out = argv[1];
  for (const char* sub : {"gltf", "obj", "rays"}) std::filesystem::create_directories(out / sub);
  gltf_seeds(out / "gltf");
  obj_seeds(out / "obj");
  rays_seeds(out / "rays");
  return 0;
}
