// Bounds-checked reads of glTF accessors. tinygltf parses the JSON but does not check that an
// accessor's elements lie inside its buffer view and buffer, so every read goes through here.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>
#include <tiny_gltf.h>
#include "core/vec3.h"

namespace rs::gltf {

/// A validated accessor: count elements of elem_size bytes, stride bytes apart, starting at
/// data, all inside the owning buffer's actual bytes.
struct AccessorView {
  const unsigned char* data = nullptr;
  size_t count = 0;
  size_t stride = 0;
  size_t elem_size = 0;
  int component_type = 0;  ///< TINYGLTF_COMPONENT_TYPE_*
  int components = 0;      ///< 1 (SCALAR) .. 4 (VEC4)
  bool normalized = false;
};

/// Resolves accessor `index` of model. what names the use ("POSITION of mesh 3 primitive 0")
/// for the message. Throws InputError("<path>: <what>: ...") when the index, its buffer view or
/// buffer is out of range, the accessor is sparse or has no buffer view, or its declared
/// elements do not fit the buffer (checked without overflow before anything is allocated).
AccessorView view_accessor(const tinygltf::Model& model, int index, const std::string& path,
                           const std::string& what);

/// Appends the accessor's elements as Vec3 (requires VEC3 FLOAT, else InputError).
void read_vec3(const AccessorView& v, std::vector<Vec3>* out, const std::string& path, const std::string& what);

/// Appends the accessor's elements as Vec2 (VEC2 FLOAT or normalized UNSIGNED_BYTE/SHORT).
void read_vec2(const AccessorView& v, std::vector<Vec2>* out, const std::string& path, const std::string& what);

/// Reads SCALAR u8/u16/u32 indices; each must be < vertex_count (else InputError).
std::vector<uint32_t> read_indices(const AccessorView& v, size_t vertex_count, const std::string& path,
                                   const std::string& what);

}  // namespace rs::gltf
