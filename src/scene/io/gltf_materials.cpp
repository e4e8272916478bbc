#include "scene/io/gltf_materials.h"
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include "core/error.h"
#include "scene/io/image_texture.h"

namespace rs::gltf {

namespace {

/// A finite number from extension `ext`'s field `key`, else fallback.
double ext_number(const tinygltf::ExtensionMap& exts, const char* ext, const char* key, double fallback) {
  auto it = exts.find(ext);
  if (it == exts.end() || !it->second.IsObject() || !it->second.Has(key)) return fallback;
  const tinygltf::Value& v = it->second.Get(key);
  if (!v.IsNumber()) return fallback;
  double d = v.GetNumberAsDouble();
  return std::isfinite(d) ? d : fallback;
}

Vec3 ext_color(const tinygltf::ExtensionMap& exts, const char* ext, const char* key, Vec3 fallback) {
  auto it = exts.find(ext);
  if (it == exts.end() || !it->second.IsObject() || !it->second.Has(key)) return fallback;
  const tinygltf::Value& v = it->second.Get(key);
  if (!v.IsArray() || v.ArrayLen() < 3) return fallback;
  Vec3 c;
  for (int i = 0; i < 3; ++i) {
    const tinygltf::Value& e = v.Get(i);
    if (!e.IsNumber() || !std::isfinite(e.GetNumberAsDouble())) return fallback;
    c[i] = float(e.GetNumberAsDouble());
  }
  return c;
}

float clamp01(double v, float fallback) { return std::isfinite(v) ? float(std::clamp(v, 0.0, 1.0)) : fallback; }

Vec3 color3(const std::vector<double>& f, Vec3 fallback, bool unit) {
  if (f.size() < 3) return fallback;
  Vec3 c;
  for (int i = 0; i < 3; ++i) {
    double v = f[size_t(i)];
    if (!std::isfinite(v) || v < 0.0) return fallback;
    c[i] = float(unit ? std::min(v, 1.0) : v);
  }
  return c;
}

// glTF metallic-roughness -> rs::Material. The BSDF families are coarser than glTF's blended
// model, so each material picks the dominant lobe:
//   metallicFactor >= 0.5           -> conductor, F0 = baseColor
//   transmission > 0                -> dielectric, tint = baseColor, IOR from KHR_materials_ior
//   roughness < 1 and specular > 0  -> plastic: baseColor under a coat with F0 = ((ior-1)/(ior+1))^2
//                                      times KHR_materials_specular's factor and colour
//   otherwise                       -> diffuse (a fully rough coat is close to Lambertian)
// Emission = emissiveFactor * KHR_materials_emissive_strength.
Material convert(const tinygltf::Material& gm, size_t index) {
  const auto& pbr = gm.pbrMetallicRoughness;
  const auto& ext = gm.extensions;
  Material m;
  m.name = gm.name.empty() ? "material" + std::to_string(index) : gm.name;
  m.base_color = color3(pbr.baseColorFactor, Vec3(1.0f), true);
  m.roughness = clamp01(pbr.roughnessFactor, 1.0f);
  const float metallic = clamp01(pbr.metallicFactor, 1.0f);
  const float transmission =
      clamp01(ext_number(ext, "KHR_materials_transmission", "transmissionFactor", 0.0), 0.0f);
  double ior = ext_number(ext, "KHR_materials_ior", "ior", 1.5);
  m.ior = ior >= 1.0 && ior <= 10.0 ? float(ior) : 1.5f;  // 0 (= "infinite") and junk fall back
  const float f0 = ((m.ior - 1) / (m.ior + 1)) * ((m.ior - 1) / (m.ior + 1));
  const float spec_factor = clamp01(ext_number(ext, "KHR_materials_specular", "specularFactor", 1.0), 1.0f);
  m.specular = ext_color(ext, "KHR_materials_specular", "specularColorFactor", Vec3(1.0f)) * (f0 * spec_factor);
  const float strength = float(ext_number(ext, "KHR_materials_emissive_strength", "emissiveStrength", 1.0));
  m.emission = color3(gm.emissiveFactor, Vec3(0.0f), true) * (strength > 0 ? strength : 0.0f);
  m.two_sided_emission = gm.doubleSided;

  if (metallic >= 0.5f)
    m.type = MaterialType::conductor;
  else if (transmission > 0.0f)
    m.type = MaterialType::dielectric;
  else if (m.roughness < 1.0f && max_component(m.specular) > 0.0f)
    m.type = MaterialType::plastic;
  else
    m.type = MaterialType::diffuse;
  return m;
}

}  // namespace

bool stash_image_bytes(tinygltf::Image* image, const int index, std::string* err, std::string* warn, int, int,
                       const unsigned char* bytes, int size, void* user_data) {
  const auto* model = static_cast<const tinygltf::Model*>(user_data);
  if (image->bufferView >= 0) {
    // tinygltf checked the view and buffer indices but passes &data[byteOffset] unchecked.
    const tinygltf::BufferView& bv = model->bufferViews[size_t(image->bufferView)];
    const size_t n = model->buffers[size_t(bv.buffer)].data.size();
    if (bv.byteOffset > n || bv.byteLength > n - bv.byteOffset) {
      if (err)
        *err += "image " + std::to_string(index) + ": bufferView " + std::to_string(image->bufferView) +
                " exceeds its buffer";
      return false;
    }
  }
  if (size <= 0) {
    if (warn) *warn += "image " + std::to_string(index) + " has no data\n";
    return true;
  }
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

void convert_materials(const tinygltf::Model& model, const std::string& path, Scene* scene) {
  // Pass 1: materials, validating their texture references; images to decode are collected
  // in first-use order so that Scene::textures is deterministic.
  std::unordered_map<int, size_t> job_of_image;  // glTF image index -> jobs index
  std::vector<TextureJob> jobs;
  std::vector<int> image_of_job;
  std::vector<int> job_of_material(model.materials.size(), -1);
  for (size_t i = 0; i < model.materials.size(); ++i) {
    Material m = convert(model.materials[i], i);
    const tinygltf::TextureInfo& info = model.materials[i].pbrMetallicRoughness.baseColorTexture;
    const int tex = info.index;
    if (tex >= 0 && info.texCoord != 0)
      scene->warnings.push_back("material '" + m.name + "': base colour texture uses TEXCOORD_" +
                                std::to_string(info.texCoord) + "; only TEXCOORD_0 is loaded");
    if (tex >= 0) {
      if (size_t(tex) >= model.textures.size())
        throw InputError(path + ": material " + std::to_string(i) + ": texture " + std::to_string(tex) +
                         " out of range (" + std::to_string(model.textures.size()) + " textures)");
      const int src = model.textures[size_t(tex)].source;
      if (src >= 0 && size_t(src) >= model.images.size())
        throw InputError(path + ": texture " + std::to_string(tex) + ": image " + std::to_string(src) +
                         " out of range (" + std::to_string(model.images.size()) + " images)");
      if (src < 0) {
        scene->warnings.push_back("material '" + m.name + "': texture " + std::to_string(tex) +
                                  " has no image; using the base colour factor");
      } else {
        auto [it, inserted] = job_of_image.try_emplace(src, jobs.size());
        if (inserted) {
          const tinygltf::Image& img = model.images[size_t(src)];
          TextureJob job;
          job.bytes = img.image.data();
          job.size = img.image.size();
          if (img.image.empty()) {
            job.bytes = nullptr;  // nothing to decode: tinygltf could not read the file
            job.error = "image file missing or unreadable";
          }
          jobs.push_back(std::move(job));
          image_of_job.push_back(src);
        }
        job_of_material[i] = int(it->second);
      }
    }
    scene->materials.push_back(std::move(m));
  }

  // Pass 2: decode (in parallel), then hand out texture indices in job order.
  std::vector<TextureJob> todo;
  std::vector<size_t> todo_job;
  for (size_t j = 0; j < jobs.size(); ++j)
    if (jobs[j].bytes) {
      todo.push_back(std::move(jobs[j]));
      todo_job.push_back(j);
    }
  decode_textures(&todo);
  for (size_t k = 0; k < todo.size(); ++k) jobs[todo_job[k]] = std::move(todo[k]);
  std::vector<int> texture_of_job(jobs.size(), -1);
  for (size_t j = 0; j < jobs.size(); ++j) {
    const tinygltf::Image& img = model.images[size_t(image_of_job[j])];
    const std::string name = !img.uri.empty() ? img.uri
                             : !img.name.empty() ? img.name
                                                 : "image" + std::to_string(image_of_job[j]);
    if (jobs[j].ok) {
      texture_of_job[j] = int(scene->textures.size());
      jobs[j].result.name = name;
      scene->textures.push_back(std::move(jobs[j].result));
    } else {
      scene->warnings.push_back("texture '" + name + "': " + jobs[j].error + "; using the base colour factor");
    }
  }
  for (size_t i = 0; i < job_of_material.size(); ++i)
    if (job_of_material[i] >= 0) scene->materials[i].base_color_texture = texture_of_job[size_t(job_of_material[i])];
}

}  // namespace rs::gltf
