// Wavefront OBJ + MTL loader on tinyobjloader (triangulate = true). Triangles are numbered in
// file order: shapes in order, faces in order, each polygon as tinyobjloader splits it.
#include "scene/io/obj_loader.h"
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>
#include <unordered_map>
#include <tiny_obj_loader.h>
#include "core/error.h"
#include "scene/io/image_texture.h"

namespace rs {

namespace {

// tinyobjloader's ear clipping is quadratic in the polygon size; a hostile "f" line with a
// million corners would hang it, so such faces are refused up front.
constexpr size_t max_face_corners = 4096;

[[noreturn]] void fail(const std::string& path, const std::string& msg) { throw InputError(path + ": " + msg); }

std::string first_line(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

/// Calls f(token) for each run of non-blank characters of an OBJ line (blanks: space, tab).
template <class F>
void for_each_token(std::string_view line, F&& f) {
  size_t s = 0;
  while ((s = line.find_first_not_of(" \t", s)) != std::string_view::npos) {
    const size_t e = std::min(line.find_first_of(" \t", s), line.size());
    f(line.substr(s, e - s));
    s = e;
  }
}

/// tinyobjloader reads an MTL to its end; refuse anything but regular files (or absent ones,
/// which it reports as a warning).
void check_mtllib(const std::string& path, std::string_view names) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  for_each_token(names, [&](std::string_view name) {
    const std::filesystem::path mtl = std::filesystem::path(dir) / name;
    std::error_code ec;
    if (std::filesystem::exists(mtl, ec) && !std::filesystem::is_regular_file(mtl, ec))
      fail(path, "mtllib " + std::string(name) + " is not a regular file");
  });
}

/// tinyobjloader reads its `vw` extension (skin weights, which raystream does not use) and
/// converts each joint id with int(j) unchecked: undefined for a value outside int's range (the
/// fuzzer found "vw 0 1E777777777 1"). Refuse a joint id that is not a number in [0, 2^31).
void check_skin_weights(const std::string& path, size_t line_no, std::string_view rest) {
  size_t k = 0;  // tokens: the vertex id, then joint / weight pairs
  for_each_token(rest, [&](std::string_view t) {
    if (k++ % 2 == 0) return;
    const std::string tok(t);
    char* end = nullptr;
    const double j = std::strtod(tok.c_str(), &end);
    if (end != tok.c_str() + tok.size() || !(j >= 0.0 && j < 2147483648.0)) {
      std::string shown = tok.substr(0, 32);
      for (char& c : shown) c = (c >= ' ' && c <= '~') ? c : '?';  // one printable line
      fail(path, "line " + std::to_string(line_no) + ": vw (skin weight) joint id " + shown + " is not in [0, 2^31)");
    }
  });
}

/// Opens the file and refuses faces with absurd corner counts and malformed skin weights (one
/// linear scan; lines end at LF or CR, as tinyobjloader splits them).
void prescan(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not an OBJ file");
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    fail(path, "not a regular file");  // a FIFO or device would block or never end
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open file");
  size_t line_no = 0;
  const auto scan = [&](std::string_view line) {
    ++line_no;
    const size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos) return;
    const auto keyword = [&](const char* k, size_t n) {
      return line.compare(i, n, k) == 0 && i + n < line.size() && (line[i + n] == ' ' || line[i + n] == '\t');
    };
    if (keyword("mtllib", 6)) check_mtllib(path, line.substr(i + 7));
    if (keyword("vw", 2)) check_skin_weights(path, line_no, line.substr(i + 3));
    if (!keyword("f", 1)) return;
    size_t corners = 0;
    for_each_token(line.substr(i + 2), [&](std::string_view) { ++corners; });
    if (corners > max_face_corners)
      fail(path, "line " + std::to_string(line_no) + ": face with " + std::to_string(corners) + " corners (limit " +
                     std::to_string(max_face_corners) + ")");
  };
  std::string text;
  while (std::getline(in, text)) {
    if (!text.empty() && text.back() == '\r') text.pop_back();  // CRLF
    for (size_t b = 0, e; b <= text.size(); b = e + 1) {        // a lone CR ends a line too
      e = std::min(text.find('\r', b), text.size());
      scan(std::string_view(text).substr(b, e - b));
    }
  }
  if (in.bad()) fail(path, "cannot read file");
}

Vec3 color(const float* c, Vec3 fallback) {
  Vec3 v(c[0], c[1], c[2]);
  if (!is_finite(v) || v.x < 0 || v.y < 0 || v.z < 0) return fallback;
  return v;
}

// MTL -> rs::Material. MTL describes Phong-era materials, so the BSDF family is inferred:
//   illum 5/7 (glass models), or d < 1 with Ni > 1      -> dielectric (tint Tf, IOR Ni)
//   illum 3 (mirror), or strong Ks with a dark Kd       -> conductor (F0 = Ks)
//   any Ks > 0                                          -> plastic (Kd under a coat of Ks)
//   otherwise                                           -> diffuse (Kd)
// Roughness: Blinn-Phong exponent Ns -> Beckmann-like alpha = sqrt(2 / (Ns + 2)), perceptual
// roughness = sqrt(alpha); Ns >= 1000 (the MTL maximum) means perfectly smooth. Ke = emission.
Material convert(const tinyobj::material_t& t) {
  Material m;
  m.name = t.name;
  const Vec3 kd = color(t.diffuse, Vec3(0.8f));
  const Vec3 ks = color(t.specular, Vec3(0.0f));
  const float ns = std::isfinite(t.shininess) ? std::max(t.shininess, 0.0f) : 0.0f;
  const float alpha = std::sqrt(2.0f / (ns + 2.0f));
  m.roughness = ns >= 1000.0f ? 0.0f : std::sqrt(alpha);
  m.ior = std::isfinite(t.ior) && t.ior >= 1.0f && t.ior <= 10.0f ? t.ior : 1.5f;
  m.emission = color(t.emission, Vec3(0.0f));
  const bool transparent = std::isfinite(t.dissolve) && t.dissolve < 1.0f && t.ior > 1.0f;
  if (t.illum == 5 || t.illum == 7 || transparent) {
    m.type = MaterialType::dielectric;
    Vec3 tf = color(t.transmittance, Vec3(0.0f));
    m.base_color = max_component(tf) > 0.0f ? tf : Vec3(1.0f);
  } else if (t.illum == 3 || (max_component(ks) >= 0.5f && max_component(kd) < 0.1f)) {
    m.type = MaterialType::conductor;
    m.base_color = ks;
  } else if (max_component(ks) > 0.0f) {
    m.type = MaterialType::plastic;
    m.base_color = kd;
    m.specular = ks;
  } else {
    m.type = MaterialType::diffuse;
    m.base_color = kd;
  }
  return m;
}

struct CornerKey {
  int v, n, t;
  bool operator==(const CornerKey& o) const { return v == o.v && n == o.n && t == o.t; }
};
struct CornerHash {
  size_t operator()(const CornerKey& k) const {
    uint64_t h = uint64_t(uint32_t(k.v)) * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t(uint32_t(k.n)) + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull;
    h ^= (uint64_t(uint32_t(k.t)) + 0x94D049BB133111EBull) * 0x94D049BB133111EBull;
    return size_t(h ^ (h >> 31));
  }
};

}  // namespace

Scene load_obj(const std::string& path) {
  prescan(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  tinyobj::ObjReaderConfig cfg;
  cfg.triangulate = true;
  cfg.vertex_color = false;
  cfg.mtl_search_path = dir.empty() ? "./" : dir + "/";
  tinyobj::ObjReader reader;
  bool ok = false;
  try {
    ok = reader.ParseFromFile(path, cfg);
  } catch (const std::exception& e) {
    fail(path, std::string("invalid OBJ (") + e.what() + ")");
  }
  if (!ok) fail(path, reader.Error().empty() ? "invalid OBJ" : first_line(reader.Error()));
  // tinyobjloader drops quads with out-of-range corners with only a warning; that is bad input.
  if (reader.Warning().find("invalid vertex index") != std::string::npos)
    fail(path, "face with a vertex index out of range");

  Scene scene;
  scene.name = path;
  for (size_t s = 0, e; s < reader.Warning().size(); s = e + 1) {
    e = reader.Warning().find('\n', s);
    if (e == std::string::npos) e = reader.Warning().size();
    std::string w = reader.Warning().substr(s, e - s);
    if (!w.empty() && w != ".") scene.warnings.push_back(w);
  }

  // Materials and their map_Kd textures (paths relative to the OBJ's folder), decoded in
  // parallel; textures are numbered in first-use order.
  std::unordered_map<std::string, size_t> job_of_file;
  std::vector<TextureJob> jobs;
  std::vector<std::string> job_names;
  std::vector<int> job_of_material;
  for (const tinyobj::material_t& t : reader.GetMaterials()) {
    scene.materials.push_back(convert(t));
    job_of_material.push_back(-1);
    if (t.diffuse_texname.empty()) continue;
    std::string name = t.diffuse_texname;
    std::replace(name.begin(), name.end(), '\\', '/');
    std::string file = (std::filesystem::path(dir) / name).string();
    auto [it, inserted] = job_of_file.try_emplace(file, jobs.size());
    if (inserted) {
      jobs.emplace_back().file = std::move(file);
      job_names.push_back(name);
    }
    job_of_material.back() = int(it->second);
  }
  decode_textures(&jobs);
  std::vector<int> texture_of_job(jobs.size(), -1);
  for (size_t j = 0; j < jobs.size(); ++j) {
    if (jobs[j].ok) {
      texture_of_job[j] = int(scene.textures.size());
      jobs[j].result.name = job_names[j];
      scene.textures.push_back(std::move(jobs[j].result));
    } else {
      scene.warnings.push_back("texture '" + job_names[j] + "': " + jobs[j].error + "; using Kd");
    }
  }
  for (size_t i = 0; i < job_of_material.size(); ++i)
    if (job_of_material[i] >= 0) scene.materials[i].base_color_texture = texture_of_job[size_t(job_of_material[i])];
  int default_material = -1;

  const tinyobj::attrib_t& a = reader.GetAttrib();
  const size_t nv = a.vertices.size() / 3, nn = a.normals.size() / 3, nt = a.texcoords.size() / 2;
  const auto& shapes = reader.GetShapes();
  bool want_normals = false, want_uvs = false;
  size_t corner_count = 0;
  for (const auto& sh : shapes) {
    corner_count += sh.mesh.indices.size();
    for (const auto& ix : sh.mesh.indices) {
      want_normals |= ix.normal_index >= 0;
      want_uvs |= ix.texcoord_index >= 0;
    }
  }
  if (corner_count >= size_t(UINT32_MAX)) fail(path, "too many triangles (more than 2^32 corners)");

  // Corners sharing (v, vn, vt) share a mesh vertex; a triangle without normals in a file that
  // has them gets its own vertices carrying the flat face normal.
  TriangleMesh& mesh = scene.mesh;
  mesh.indices.reserve(corner_count);
  mesh.material.reserve(corner_count / 3);
  std::unordered_map<CornerKey, uint32_t, CornerHash> vertex_of;
  vertex_of.reserve(corner_count / 2);
  auto vertex_pos = [&](int v) { return Vec3(a.vertices[3 * size_t(v)], a.vertices[3 * size_t(v) + 1], a.vertices[3 * size_t(v) + 2]); };
  auto add_vertex = [&](const tinyobj::index_t& ix, const Vec3* flat_normal) {
    mesh.positions.push_back(vertex_pos(ix.vertex_index));
    if (want_normals) {
      if (flat_normal) {
        mesh.normals.push_back(*flat_normal);
      } else {
        Vec3 n(a.normals[3 * size_t(ix.normal_index)], a.normals[3 * size_t(ix.normal_index) + 1],
               a.normals[3 * size_t(ix.normal_index) + 2]);
        float len = length(n);
        mesh.normals.push_back(len > 0.0f && std::isfinite(len) ? n / len : Vec3(0.0f));
      }
    }
    if (want_uvs) {
      // OBJ puts v = 0 at the bottom of the image; Texture rows start at the top.
      mesh.uvs.push_back(ix.texcoord_index < 0 ? Vec2{}
                                               : Vec2{a.texcoords[2 * size_t(ix.texcoord_index)],
                                                      1.0f - a.texcoords[2 * size_t(ix.texcoord_index) + 1]});
    }
    return uint32_t(mesh.positions.size() - 1);
  };

  for (size_t s = 0; s < shapes.size(); ++s) {
    const tinyobj::mesh_t& sm = shapes[s].mesh;
    const size_t ntri = sm.indices.size() / 3;
    for (size_t f = 0; f < ntri; ++f) {
      const tinyobj::index_t* c = &sm.indices[3 * f];
      bool has_normals = true;
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t& ix = c[k];
        if (ix.vertex_index < 0 || size_t(ix.vertex_index) >= nv)
          fail(path, "face " + std::to_string(mesh.triangle_count()) + ": vertex index out of range (" +
                         std::to_string(nv) + " vertices)");
        if (ix.normal_index < -1 || (ix.normal_index >= 0 && size_t(ix.normal_index) >= nn))
          fail(path, "face " + std::to_string(mesh.triangle_count()) + ": normal index out of range (" +
                         std::to_string(nn) + " normals)");
        if (ix.texcoord_index < -1 || (ix.texcoord_index >= 0 && size_t(ix.texcoord_index) >= nt))
          fail(path, "face " + std::to_string(mesh.triangle_count()) + ": texcoord index out of range (" +
                         std::to_string(nt) + " texcoords)");
        has_normals &= ix.normal_index >= 0;
      }
      if (want_normals && !has_normals) {
        Vec3 p0 = vertex_pos(c[0].vertex_index), p1 = vertex_pos(c[1].vertex_index), p2 = vertex_pos(c[2].vertex_index);
        Vec3 fn = cross(p1 - p0, p2 - p0);
        float len = length(fn);
        fn = len > 0.0f && std::isfinite(len) ? fn / len : Vec3(0.0f);
        for (int k = 0; k < 3; ++k) mesh.indices.push_back(add_vertex(c[k], &fn));
      } else {
        for (int k = 0; k < 3; ++k) {
          CornerKey key{c[k].vertex_index, want_normals ? c[k].normal_index : -1, want_uvs ? c[k].texcoord_index : -1};
          auto [it, inserted] = vertex_of.try_emplace(key, 0u);
          if (inserted) it->second = add_vertex(c[k], nullptr);
          mesh.indices.push_back(it->second);
        }
      }
      int mat = f < sm.material_ids.size() ? sm.material_ids[f] : -1;
      if (mat < 0 || size_t(mat) >= reader.GetMaterials().size()) {
        if (default_material < 0) {
          default_material = int(scene.materials.size());
          Material m;
          m.name = "default";
          scene.materials.push_back(m);
        }
        mat = default_material;
      }
      mesh.material.push_back(uint32_t(mat));
    }
  }
  return scene;
}

}  // namespace rs
