// glTF 2.0 loader: tinygltf parses, this file validates and flattens the default scene's node
// hierarchy into one world-space triangle mesh (numbering: README "Triangle numbering").
#include "scene/io/gltf_loader.h"
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>
#include "core/error.h"
#include "scene/io/gltf_accessor.h"
#include "scene/io/gltf_materials.h"

namespace rs {

namespace {

// A DAG that instances a node through many paths grows exponentially without being
// recursive; cap the walk so such a file fails quickly instead of hanging.
constexpr size_t max_node_visits = size_t(1) << 18;
// Far above any real scene (the shared set peaks below 1M triangles); a file declaring more
// (mostly through instancing) is refused before the flattened mesh is allocated.
constexpr size_t max_vertices = size_t(1) << 28;
constexpr size_t max_triangles = size_t(1) << 28;
// tinygltf converts JSON values recursively; deeper nesting than any real file would overflow
// the stack, so it is refused before parsing.
constexpr int max_json_depth = 512;

[[noreturn]] void fail(const std::string& path, const std::string& msg) { throw InputError(path + ": " + msg); }

/// tinygltf's messages can span lines; the CLI wants one.
std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s.empty() ? "invalid glTF" : s;
}

std::vector<unsigned char> read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a glTF file");
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    fail(path, "not a regular file");  // a FIFO or device would block or never end
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open file");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail(path, "cannot read file");
  return bytes;
}

/// Deepest array/object nesting of JSON text (strings skipped).
int json_depth(const unsigned char* p, size_t n) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = p[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

/// Parses the file with tinygltf (buffers and images loaded relative to its folder).
tinygltf::Model parse(const std::string& path, std::vector<std::string>* warnings) {
  std::vector<unsigned char> bytes = read_file(path);
  if (bytes.empty()) fail(path, "empty file");
  if (bytes.size() > UINT_MAX) fail(path, "file too large for tinygltf (>= 4 GiB)");
  std::string base_dir = std::filesystem::path(path).parent_path().string();
  if (base_dir.empty()) base_dir = ".";

  tinygltf::Model model;
  tinygltf::TinyGLTF ctx;
  ctx.SetImageLoader(gltf::stash_image_bytes, &model);
  std::string err, warn;
  // Sniff the GLB magic rather than trust the extension.
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  const unsigned char* json = bytes.data();
  size_t json_size = bytes.size();
  if (binary) {  // the JSON chunk of a GLB; tinygltf rejects a bad header itself
    uint32_t len = 0;
    if (bytes.size() >= 20) std::memcpy(&len, bytes.data() + 12, 4);
    json_size = bytes.size() >= 20 && len <= bytes.size() - 20 ? len : 0;
    json = bytes.data() + 20;
  }
  if (json_depth(json, json_size) > max_json_depth)
    fail(path, "JSON nested deeper than " + std::to_string(max_json_depth) + " levels");
  bool ok = false;
  try {
    if (binary)
      ok = ctx.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir);
    else
      ok = ctx.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                   unsigned(bytes.size()), base_dir);
  } catch (const std::exception& e) {  // tinygltf throws from .at() and bad_alloc on some junk
    fail(path, std::string("invalid glTF (") + e.what() + ")");
  }
  if (!ok) fail(path, one_line(err.empty() ? "invalid glTF" : err));
  size_t start = 0;
  while (start < warn.size()) {
    size_t end = warn.find('\n', start);
    if (end == std::string::npos) end = warn.size();
    if (end > start) warnings->push_back(warn.substr(start, end - start));
    start = end + 1;
  }
  return model;
}

glm::dmat4 local_transform(const tinygltf::Node& n, const std::string& path, int index) {
  const std::string where = "node " + std::to_string(index);
  if (!n.matrix.empty()) {
    if (n.matrix.size() != 16) fail(path, where + ": matrix must have 16 numbers");
    return glm::make_mat4(n.matrix.data());  // column-major, as glTF stores it
  }
  if (!n.translation.empty() && n.translation.size() != 3) fail(path, where + ": translation must have 3 numbers");
  if (!n.rotation.empty() && n.rotation.size() != 4) fail(path, where + ": rotation must have 4 numbers");
  if (!n.scale.empty() && n.scale.size() != 3) fail(path, where + ": scale must have 3 numbers");
  glm::dmat4 m(1.0);
  if (!n.translation.empty()) m = glm::translate(m, glm::make_vec3(n.translation.data()));
  if (!n.rotation.empty()) {
    // glTF stores (x, y, z, w); glm's constructor takes w first.
    glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    double len = glm::length(q);
    if (len > 0.0) q = q / len;
    m = m * glm::mat4_cast(q);
  }
  if (!n.scale.empty()) m = glm::scale(m, glm::make_vec3(n.scale.data()));
  return m;
}

bool is_triangle_mode(int mode) {
  return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP || mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

struct Instance {
  int mesh;
  glm::dmat4 world;
};

/// Flattens the glTF scene into the Scene's mesh.
class Flattener {
 public:
  Flattener(const tinygltf::Model& model, const std::string& path, Scene* scene)
      : model_(model), path_(path), scene_(*scene) {}

  void run() {
    walk_nodes();
    plan_attributes();
    for (const Instance& inst : instances_) {
      const tinygltf::Mesh& mesh = model_.meshes[size_t(inst.mesh)];
      for (size_t p = 0; p < mesh.primitives.size(); ++p) emit(inst, mesh.primitives[p], p);
    }
    if (skipped_primitives_)
      scene_.warnings.push_back(std::to_string(skipped_primitives_) +
                                " point/line primitives skipped (only triangles are rendered)");
  }

 private:
  std::vector<int> root_nodes() const {
    if (!model_.scenes.empty()) {
      int s = model_.defaultScene >= 0 ? model_.defaultScene : 0;
      if (size_t(s) >= model_.scenes.size()) fail(path_, "default scene " + std::to_string(s) + " out of range");
      return model_.scenes[size_t(s)].nodes;
    }
    // No scene at all: every node that is nobody's child is a root.
    std::vector<uint8_t> is_child(model_.nodes.size(), 0);
    for (const auto& n : model_.nodes)
      for (int c : n.children)
        if (c >= 0 && size_t(c) < is_child.size()) is_child[size_t(c)] = 1;
    std::vector<int> roots;
    for (size_t i = 0; i < model_.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(int(i));
    return roots;
  }

  void check_node(int index, const std::string& from) const {
    if (index < 0 || size_t(index) >= model_.nodes.size())
      fail(path_, from + " references node " + std::to_string(index) + " out of range (" +
                      std::to_string(model_.nodes.size()) + " nodes)");
  }

  /// Depth-first pre-order walk (explicit stack: deep hierarchies must not overflow ours).
  void walk_nodes() {
    struct Frame {
      int node;
      glm::dmat4 world;
      size_t next_child;
    };
    std::vector<uint8_t> on_path(model_.nodes.size(), 0);
    std::vector<Frame> stack;
    size_t visits = 0;
    for (int root : root_nodes()) {
      check_node(root, "scene");
      stack.push_back({root, local_transform(model_.nodes[size_t(root)], path_, root), 0});
      on_path[size_t(root)] = 1;
      visit(stack.back().node, stack.back().world);
      while (!stack.empty()) {
        Frame& f = stack.back();
        const tinygltf::Node& n = model_.nodes[size_t(f.node)];
        if (f.next_child == n.children.size()) {
          on_path[size_t(f.node)] = 0;
          stack.pop_back();
          continue;
        }
        const int c = n.children[f.next_child++];
        if (c < 0 || size_t(c) >= model_.nodes.size()) check_node(c, "node " + std::to_string(f.node));
        if (on_path[size_t(c)])
          fail(path_, "recursive node graph: node " + std::to_string(c) + " is its own ancestor (via node " +
                          std::to_string(f.node) + ")");
        if (++visits > max_node_visits) fail(path_, "node graph too large (more than " + std::to_string(max_node_visits) + " node instances)");
        glm::dmat4 world = f.world * local_transform(model_.nodes[size_t(c)], path_, c);
        stack.push_back({c, world, 0});  // f is invalid from here on
        on_path[size_t(c)] = 1;
        visit(c, world);
      }
    }
  }

  void visit(int index, const glm::dmat4& world) {
    const tinygltf::Node& n = model_.nodes[size_t(index)];
    if (n.mesh != -1) {
      if (n.mesh < 0 || size_t(n.mesh) >= model_.meshes.size())
        fail(path_, "node " + std::to_string(index) + ": mesh " + std::to_string(n.mesh) + " out of range");
      instances_.push_back({n.mesh, world});
    }
    if (n.camera != -1) {
      if (n.camera < 0 || size_t(n.camera) >= model_.cameras.size())
        fail(path_, "node " + std::to_string(index) + ": camera " + std::to_string(n.camera) + " out of range");
      if (!scene_.has_camera) take_camera(model_.cameras[size_t(n.camera)], world, n.camera);
    }
  }

  /// The first perspective camera met in traversal order; glTF cameras look down local -Z.
  void take_camera(const tinygltf::Camera& c, const glm::dmat4& world, int index) {
    if (c.type != "perspective") {
      if (!warned_camera_) scene_.warnings.push_back("camera " + std::to_string(index) + " is not perspective; ignored");
      warned_camera_ = true;
      return;
    }
    const double yfov = c.perspective.yfov;
    if (!(yfov > 0.0 && yfov < 3.14159)) {
      scene_.warnings.push_back("camera " + std::to_string(index) + " has an invalid yfov; ignored");
      return;
    }
    glm::dvec3 eye = glm::dvec3(world * glm::dvec4(0, 0, 0, 1));
    glm::dvec3 fwd = glm::dvec3(world * glm::dvec4(0, 0, -1, 0));
    glm::dvec3 up = glm::dvec3(world * glm::dvec4(0, 1, 0, 0));
    if (!(glm::length(fwd) > 0.0) || !(glm::length(up) > 0.0)) {
      scene_.warnings.push_back("camera " + std::to_string(index) + " has a degenerate transform; ignored");
      return;
    }
    glm::dvec3 target = eye + glm::normalize(fwd);
    up = glm::normalize(up);
    scene_.camera.eye = Vec3(float(eye.x), float(eye.y), float(eye.z));
    scene_.camera.target = Vec3(float(target.x), float(target.y), float(target.z));
    scene_.camera.up = Vec3(float(up.x), float(up.y), float(up.z));
    scene_.camera.vfov_deg = float(yfov * 180.0 / 3.14159265358979323846);
    const double aspect = c.perspective.aspectRatio;
    scene_.camera.aspect = aspect > 0.0 && std::isfinite(aspect) ? float(aspect) : 0.0f;
    scene_.has_camera = true;
  }

  /// Whether the flattened mesh carries normals / UVs at all (if any primitive has them), and
  /// a bound on the triangle count from the declared counts, so that heavy instancing fails
  /// here instead of exhausting memory.
  void plan_attributes() {
    size_t triangles = 0;
    for (const Instance& inst : instances_)
      for (const auto& p : model_.meshes[size_t(inst.mesh)].primitives) {
        if (!is_triangle_mode(p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode)) continue;
        want_normals_ |= p.attributes.count("NORMAL") > 0;
        want_uvs_ |= p.attributes.count("TEXCOORD_0") > 0;
        int acc = p.indices;
        if (acc < 0) {
          auto it = p.attributes.find("POSITION");
          acc = it == p.attributes.end() ? -1 : it->second;
        }
        if (acc >= 0 && size_t(acc) < model_.accessors.size())
          triangles += std::min(model_.accessors[size_t(acc)].count, max_triangles + 1);
        if (triangles > 3 * max_triangles)
          fail(path_, "scene too large (more than " + std::to_string(max_triangles) + " triangles after instancing)");
      }
  }

  uint32_t material_of(const tinygltf::Primitive& p, const std::string& where) {
    if (p.material >= 0 && size_t(p.material) < scene_.materials.size()) return uint32_t(p.material);
    if (p.material != -1) fail(path_, where + ": material " + std::to_string(p.material) + " out of range");
    if (default_material_ < 0) {
      Material m;
      m.name = "default";
      default_material_ = int(scene_.materials.size());
      scene_.materials.push_back(m);
    }
    return uint32_t(default_material_);
  }

  /// Triangle corner indices (into the primitive's vertices) in glTF order for mode.
  static std::vector<uint32_t> triangulate(const std::vector<uint32_t>& v, int mode) {
    std::vector<uint32_t> t;
    const size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      t.assign(v.begin(), v.begin() + ptrdiff_t(n - n % 3));
    } else if (n >= 3) {
      t.reserve(3 * (n - 2));
      for (size_t i = 0; i + 2 < n; ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)  // spec: {v_i, v_(i+1+i%2), v_(i+2-i%2)}
          t.insert(t.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
        else  // fan: {v_(i+1), v_(i+2), v_0}
          t.insert(t.end(), {v[i + 1], v[i + 2], v[0]});
      }
    }
    return t;
  }

  void emit(const Instance& inst, const tinygltf::Primitive& p, size_t prim_index) {
    const std::string where = "mesh " + std::to_string(inst.mesh) + " primitive " + std::to_string(prim_index);
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode == TINYGLTF_MODE_POINTS || mode == TINYGLTF_MODE_LINE || mode == TINYGLTF_MODE_LINE_LOOP ||
        mode == TINYGLTF_MODE_LINE_STRIP) {
      ++skipped_primitives_;
      return;
    }
    if (!is_triangle_mode(mode)) fail(path_, where + ": unknown primitive mode " + std::to_string(mode));
    auto pos_it = p.attributes.find("POSITION");
    if (pos_it == p.attributes.end()) fail(path_, where + ": no POSITION attribute");

    // Read and validate everything before touching the scene.
    const std::string pw = where + " POSITION";
    gltf::AccessorView pv = gltf::view_accessor(model_, pos_it->second, path_, pw);
    std::vector<Vec3> pos;
    gltf::read_vec3(pv, &pos, path_, pw);
    std::vector<Vec3> nrm;
    if (auto it = p.attributes.find("NORMAL"); it != p.attributes.end()) {
      const std::string w = where + " NORMAL";
      gltf::read_vec3(gltf::view_accessor(model_, it->second, path_, w), &nrm, path_, w);
      if (nrm.size() != pos.size()) fail(path_, w + ": count differs from POSITION");
    }
    std::vector<Vec2> uv;
    if (auto it = p.attributes.find("TEXCOORD_0"); it != p.attributes.end()) {
      const std::string w = where + " TEXCOORD_0";
      gltf::read_vec2(gltf::view_accessor(model_, it->second, path_, w), &uv, path_, w);
      if (uv.size() != pos.size()) fail(path_, w + ": count differs from POSITION");
    }
    std::vector<uint32_t> corners;
    if (p.indices >= 0) {
      const std::string w = where + " indices";
      corners = gltf::read_indices(gltf::view_accessor(model_, p.indices, path_, w), pos.size(), path_, w);
    } else {
      if (pos.size() > max_vertices) fail(path_, where + ": too many vertices");
      corners.resize(pos.size());
      for (size_t i = 0; i < corners.size(); ++i) corners[i] = uint32_t(i);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES && corners.size() % 3 != 0)
      scene_.warnings.push_back(where + ": " + std::to_string(corners.size() % 3) +
                                " trailing indices ignored (count not a multiple of 3)");
    std::vector<uint32_t> tri = triangulate(corners, mode);
    const uint32_t material = material_of(p, where);

    TriangleMesh& m = scene_.mesh;
    const size_t ntri = tri.size() / 3;
    // Without normals in a mesh that has them elsewhere, corners get their own vertices
    // carrying the flat face normal.
    const bool flat = want_normals_ && nrm.empty();
    const size_t new_vertices = flat ? tri.size() : pos.size();
    if (m.positions.size() + new_vertices > max_vertices)
      fail(path_, "too many vertices (more than " + std::to_string(max_vertices) + ")");
    if (m.triangle_count() + ntri > max_triangles)
      fail(path_, "too many triangles (more than " + std::to_string(max_triangles) + ")");

    // Transform: points by world, normals by its inverse transpose; a mirroring transform
    // flips the winding, so swap two corners to keep the front face counter-clockwise.
    const glm::dmat4& w = inst.world;
    const glm::dmat3 nmat = glm::transpose(glm::inverse(glm::dmat3(w)));
    const bool mirrored = glm::determinant(glm::dmat3(w)) < 0.0;
    std::vector<Vec3> wpos(pos.size());
    for (size_t i = 0; i < pos.size(); ++i) {
      glm::dvec4 q = w * glm::dvec4(pos[i].x, pos[i].y, pos[i].z, 1.0);
      wpos[i] = Vec3(float(q.x), float(q.y), float(q.z));
    }
    auto world_normal = [&](Vec3 n) {
      glm::dvec3 q = nmat * glm::dvec3(n.x, n.y, n.z);
      double len = glm::length(q);
      if (!(len > 0.0) || !std::isfinite(len)) return Vec3(0.0f);  // shaders fall back to the face normal
      q /= len;
      return Vec3(float(q.x), float(q.y), float(q.z));
    };

    const size_t base = m.positions.size();
    if (flat) {
      for (size_t t = 0; t < ntri; ++t) {
        Vec3 a = wpos[tri[3 * t]], b = wpos[tri[3 * t + 1]], c = wpos[tri[3 * t + 2]];
        Vec3 fn = cross(b - a, c - a);
        float len = length(fn);
        fn = len > 0.0f && std::isfinite(len) ? fn / len : Vec3(0.0f);
        if (mirrored) fn = -fn;  // the corners are swapped below
        for (int k = 0; k < 3; ++k) {
          uint32_t src = tri[3 * t + size_t(k)];
          m.positions.push_back(wpos[src]);
          m.normals.push_back(fn);
          if (want_uvs_) m.uvs.push_back(uv.empty() ? Vec2{} : uv[src]);
          tri[3 * t + size_t(k)] = uint32_t(3 * t + size_t(k));
        }
      }
    } else {
      m.positions.insert(m.positions.end(), wpos.begin(), wpos.end());
      for (const Vec3& n : nrm) m.normals.push_back(world_normal(n));
      if (want_uvs_) {
        if (uv.empty())
          m.uvs.resize(m.uvs.size() + pos.size());
        else
          m.uvs.insert(m.uvs.end(), uv.begin(), uv.end());
      }
    }
    m.indices.reserve(m.indices.size() + tri.size());
    for (size_t t = 0; t < ntri; ++t) {
      uint32_t i0 = tri[3 * t], i1 = tri[3 * t + 1], i2 = tri[3 * t + 2];
      if (mirrored) std::swap(i1, i2);
      m.indices.insert(m.indices.end(), {uint32_t(base + i0), uint32_t(base + i1), uint32_t(base + i2)});
    }
    m.material.insert(m.material.end(), ntri, material);
  }

  const tinygltf::Model& model_;
  const std::string& path_;
  Scene& scene_;
  std::vector<Instance> instances_;
  bool want_normals_ = false, want_uvs_ = false, warned_camera_ = false;
  int default_material_ = -1;
  size_t skipped_primitives_ = 0;
};

}  // namespace

Scene load_gltf(const std::string& path) {
  Scene scene;
  scene.name = path;
  try {
    tinygltf::Model model = parse(path, &scene.warnings);
    gltf::convert_materials(model, path, &scene);
    Flattener(model, path, &scene).run();
  } catch (const std::bad_alloc&) {
    fail(path, "out of memory while loading");
  }
  return scene;
}

}  // namespace rs
