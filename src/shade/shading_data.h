// Flat, ISA-neutral views of the scene that the shading kernels read: per-material shader
// parameters, textures, mesh attributes and the light table (alias method, lights chosen by
// power, points uniform on the triangle) and the environment light. Built once per scene in
// baseline code.
#pragma once
#include <compare>
#include <cstdint>
#include <vector>
#include "core/aligned.h"
#include "scene/material.h"
#include "scene/scene.h"
#include "shade/env_light.h"

namespace rs {

/// One material as the shader sees it (derived from Material; see make_material_desc). The
/// fields shader_kind() reads are what the shader branches on, uniform over a SIMD batch; the
/// others (colours, alpha, ior, pattern scale, texture, light pdf) may differ per lane
/// (MaterialParams in shader.h).
struct MaterialDesc {
  MaterialType type = MaterialType::diffuse;
  Pattern pattern = Pattern::none;
  bool smooth = false;        ///< roughness below smooth_roughness: delta lobes (conductor, dielectric, plastic coat)
  bool complex_ior = false;   ///< conductor Fresnel from eta/k instead of Schlick with F0 = base_color
  bool two_sided_emission = false;
  int texture = -1;           ///< base-colour texture index into ShadingContext::textures, or -1
  int octaves = 4;
  Vec3 base_color{0.8f}, color2{0.1f}, eta{0.2f}, k{3.9f}, specular{0.04f}, emission{0.0f};
  float alpha = 1.0f;         ///< GGX alpha = roughness^2, clamped to >= min_alpha
  float ior = 1.5f;
  float pattern_scale = 1.0f;
  /// Area pdf of choosing a point on one of this material's light triangles (0: not a light),
  /// including the factor 1 - env.select_prob of choosing an area light at all.
  float light_pdf_area = 0;
};

/// What a material's shader branches on. Materials of one kind run the same instructions and
/// differ only in per-lane parameters, so the stream integrator shades the tails of their
/// sorted batches together in one SIMD call (shade_sorted in shade.h). Fields that a kind does
/// not read are normalized (octaves of patterns without octaves, complex_ior off conductors).
struct ShaderKind {
  MaterialType type = MaterialType::diffuse;
  Pattern pattern = Pattern::none;
  bool smooth = false, complex_ior = false, textured = false, emitter = false, two_sided_emission = false;
  int octaves = 0;
  auto operator<=>(const ShaderKind&) const = default;
};
ShaderKind shader_kind(const MaterialDesc& m);

/// Roughness below which conductor, dielectric and plastic coat become perfectly smooth.
constexpr float smooth_roughness = 0.03f;
/// Smallest GGX alpha used for rough lobes (keeps D finite in float).
constexpr float min_alpha = 1e-3f;

/// Image texture view, row-major, row 0 at v = 0: linear RGB floats (rgb), or 8-bit sRGB texels
/// (srgb8, R | G << 8 | B << 16) decoded through srgb_table (scene/texture.h) at lookup.
struct TextureDesc {
  const float* rgb = nullptr;
  int width = 0, height = 0;
  const uint32_t* srgb8 = nullptr;
  const float* srgb_table = nullptr;
};

/// Mesh attributes for building surface points from hits.
struct GeometryView {
  const float* positions = nullptr;   ///< Vec3 array (x y z per vertex)
  const float* normals = nullptr;     ///< Vec3 array, or null: shading normal = geometric
  const float* uvs = nullptr;         ///< Vec2 array, or null: uv = barycentrics (u, v)
  const uint32_t* indices = nullptr;  ///< 3 per triangle
  const uint32_t* material = nullptr; ///< per triangle
};

/// Emissive triangles. Light i is chosen with probability power_i / sum (alias table: pick
/// bucket j uniformly, keep j if u < prob[j], else take alias[j]); the point is uniform on the
/// triangle. power = average(emission) * area, so the area pdf of any light point is
/// average(emission) / sum, which MaterialDesc::light_pdf_area stores per material. With an
/// environment light, both pdfs are multiplied by 1 - env.select_prob (next-event estimation
/// picks the environment with select_prob, an area light otherwise).
struct LightTable {
  uint32_t count = 0;
  const float* prob = nullptr;       ///< alias-table acceptance probability per bucket
  const uint32_t* alias = nullptr;   ///< alias-table redirection per bucket
  const uint32_t* prim = nullptr;    ///< triangle of light i
  const float* emission[3] = {};     ///< radiance of light i
  const uint32_t* two_sided = nullptr;  ///< 1: emits on both sides
  const float* pdf_area = nullptr;   ///< area pdf of points on light i (selection prob / area)
};

/// Everything a shading kernel reads about the scene; plain pointers into ShadingData.
struct ShadingContext {
  const MaterialDesc* materials = nullptr;
  uint32_t material_count = 0;
  /// Shader kinds: kind id per material (ids 0..kind_count-1, equal ids = equal ShaderKind),
  /// and an order of the materials that keeps each kind contiguous: sort_rank[m] is material
  /// m's place in it, by_rank[r] the material at place r (MaterialSorter sorts by rank).
  const uint32_t* material_kind = nullptr;
  const uint32_t* sort_rank = nullptr;
  const uint32_t* by_rank = nullptr;
  uint32_t kind_count = 0;
  const TextureDesc* textures = nullptr;
  GeometryView geom;
  LightTable lights;
  EnvLightView env;  ///< environment; env.select_prob = 0: none (misses see black or an unsampled map)
};

/// Derives the shader parameters of one material (light_pdf_area is set by ShadingData).
MaterialDesc make_material_desc(const Material& m);

/// Probability of sampling the environment rather than an area light, from the ratio of their
/// powers (area: average emission x area; environment: its radiance integral x r^2 for the
/// scene's bounding radius r, i.e. as if all its light reached the scene), clamped to
/// [0.25, 0.75] because visibility is unknown (interiors see the sky through windows only).
/// 1 without area lights, 0 for a black environment.
float env_select_prob(double area_power, double env_radiance_integral, double scene_radius);

/// Owns the flattened data; the scene (and env, when given) must outlive it (positions/normals/
/// uvs/textures/the map are referenced, not copied). Not copyable (context() points into it).
class ShadingData {
 public:
  /// env: the environment light sampled by next-event estimation, or null (none).
  explicit ShadingData(const Scene& scene, const EnvLight* env = nullptr);
  ShadingData(const ShadingData&) = delete;
  ShadingData& operator=(const ShadingData&) = delete;
  const ShadingContext& context() const { return ctx_; }
  /// Key used for misses by counting sort / material ranges: material_count.
  uint32_t miss_key() const { return ctx_.material_count; }

 private:
  std::vector<MaterialDesc> materials_;
  std::vector<uint32_t> material_kind_, sort_rank_, by_rank_;
  std::vector<TextureDesc> textures_;
  std::vector<float> light_prob_, light_emission_[3], light_pdf_;
  std::vector<uint32_t> light_alias_, light_prim_;
  std::vector<uint32_t> light_two_sided_;
  ShadingContext ctx_;
};

}  // namespace rs
