#include "scene/io/gltf_loader.h"
#include "core/error.h"
namespace rs {
Scene load_gltf(const std::string& path) { throw InputError(path + ": glTF loading not implemented yet"); }
}  // namespace rs
