#include "scene/io/gltf_accessor.h"
#include <cstring>
#include "core/error.h"

namespace rs::gltf {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, const std::string& msg) {
  throw InputError(path + ": " + what + ": " + msg);
}

size_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;  // DOUBLE and unknown values are not glTF 2.0
  }
}

int component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;  // matrices have column padding rules; no attribute we read uses them
  }
}

template <class T>
T load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // glTF data need not be aligned for T
  return v;
}

}  // namespace

AccessorView view_accessor(const tinygltf::Model& model, int index, const std::string& path,
                           const std::string& what) {
  if (index < 0 || size_t(index) >= model.accessors.size())
    fail(path, what, "accessor " + std::to_string(index) + " out of range (" +
                         std::to_string(model.accessors.size()) + " accessors)");
  const tinygltf::Accessor& a = model.accessors[size_t(index)];
  const std::string acc = "accessor " + std::to_string(index);
  if (a.sparse.isSparse) fail(path, what, acc + " is sparse (not supported)");
  if (a.bufferView < 0) fail(path, what, acc + " has no bufferView");
  if (size_t(a.bufferView) >= model.bufferViews.size())
    fail(path, what, acc + ": bufferView " + std::to_string(a.bufferView) + " out of range");
  const tinygltf::BufferView& bv = model.bufferViews[size_t(a.bufferView)];
  const std::string bvs = "bufferView " + std::to_string(a.bufferView);
  if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size())
    fail(path, what, bvs + ": buffer " + std::to_string(bv.buffer) + " out of range");
  const std::vector<unsigned char>& buf = model.buffers[size_t(bv.buffer)].data;
  if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset)
    fail(path, what, bvs + " (offset " + std::to_string(bv.byteOffset) + ", length " +
                         std::to_string(bv.byteLength) + ") exceeds buffer " + std::to_string(bv.buffer) +
                         " (" + std::to_string(buf.size()) + " bytes)");

  AccessorView v;
  v.component_type = a.componentType;
  v.components = component_count(a.type);
  const size_t csize = component_size(a.componentType);
  if (csize == 0) fail(path, what, acc + " has unsupported componentType " + std::to_string(a.componentType));
  if (v.components == 0) fail(path, what, acc + " has unsupported type " + std::to_string(a.type));
  v.elem_size = csize * size_t(v.components);
  v.stride = bv.byteStride ? bv.byteStride : v.elem_size;
  if (v.stride < v.elem_size) fail(path, what, bvs + " byteStride " + std::to_string(v.stride) + " < element size");
  v.count = a.count;
  v.normalized = a.normalized;
  // Last element must end inside the view: offset + stride*(count-1) + elem <= byteLength,
  // rearranged so no product can overflow.
  if (a.count > 0) {
    const size_t len = bv.byteLength;
    bool fits = a.byteOffset <= len && v.elem_size <= len - a.byteOffset &&
                a.count - 1 <= (len - a.byteOffset - v.elem_size) / v.stride;
    if (!fits)
      fail(path, what, acc + " (count " + std::to_string(a.count) + ", offset " + std::to_string(a.byteOffset) +
                           ") exceeds " + bvs + " (" + std::to_string(len) + " bytes)");
    v.data = buf.data() + bv.byteOffset + a.byteOffset;
  }
  return v;
}

void read_vec3(const AccessorView& v, std::vector<Vec3>* out, const std::string& path, const std::string& what) {
  if (v.components != 3 || v.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT)
    fail(path, what, "expected a VEC3 FLOAT accessor");
  out->reserve(out->size() + v.count);
  for (size_t i = 0; i < v.count; ++i) {
    const unsigned char* p = v.data + i * v.stride;
    out->push_back({load<float>(p), load<float>(p + 4), load<float>(p + 8)});
  }
}

void read_vec2(const AccessorView& v, std::vector<Vec2>* out, const std::string& path, const std::string& what) {
  if (v.components != 2) fail(path, what, "expected a VEC2 accessor");
  const int ct = v.component_type;
  if (!(ct == TINYGLTF_COMPONENT_TYPE_FLOAT || (v.normalized && (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                                                 ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT))))
    fail(path, what, "expected a FLOAT or normalized unsigned VEC2 accessor");
  out->reserve(out->size() + v.count);
  for (size_t i = 0; i < v.count; ++i) {
    const unsigned char* p = v.data + i * v.stride;
    if (ct == TINYGLTF_COMPONENT_TYPE_FLOAT)
      out->push_back({load<float>(p), load<float>(p + 4)});
    else if (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE)
      out->push_back({p[0] / 255.0f, p[1] / 255.0f});
    else
      out->push_back({load<uint16_t>(p) / 65535.0f, load<uint16_t>(p + 2) / 65535.0f});
  }
}

std::vector<uint32_t> read_indices(const AccessorView& v, size_t vertex_count, const std::string& path,
                                   const std::string& what) {
  const int ct = v.component_type;
  if (v.components != 1 || !(ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                             ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
    fail(path, what, "indices must be SCALAR unsigned byte, short or int");
  std::vector<uint32_t> idx(v.count);
  for (size_t i = 0; i < v.count; ++i) {
    const unsigned char* p = v.data + i * v.stride;
    uint32_t k = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? p[0]
                 : ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? load<uint16_t>(p)
                                                                 : load<uint32_t>(p);
    if (k >= vertex_count)
      fail(path, what, "index " + std::to_string(k) + " at position " + std::to_string(i) +
                           " >= vertex count " + std::to_string(vertex_count));
    idx[i] = k;
  }
  return idx;
}

}  // namespace rs::gltf
