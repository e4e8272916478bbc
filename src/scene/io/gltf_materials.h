// glTF materials and base colour textures -> rs::Material / rs::Texture.
#pragma once
#include <string>
#include <tiny_gltf.h>
#include "scene/scene.h"

namespace rs::gltf {

/// Converts model.materials into scene->materials (same indices) and decodes the base colour
/// textures they reference into scene->textures. Bad texture/image indices throw InputError;
/// images that are missing or undecodable only add a warning (the material keeps its factor).
void convert_materials(const tinygltf::Model& model, const std::string& path, Scene* scene);

/// tinygltf image callback: keeps the encoded bytes in image->image (as_is) so that only the
/// base colour textures get decoded later. user_data is the tinygltf::Model being loaded; an
/// image bufferView that exceeds its buffer fails the load (tinygltf does not check it).
bool stash_image_bytes(tinygltf::Image* image, const int index, std::string* err, std::string* warn, int,
                       int, const unsigned char* bytes, int size, void* user_data);

}  // namespace rs::gltf
