#include "shade/shading_data.h"
#include <algorithm>
#include <cmath>
#include <map>
#include "core/bbox.h"
#include "core/error.h"

namespace rs {

MaterialDesc make_material_desc(const Material& m) {
  MaterialDesc d;
  d.type = m.type;
  d.pattern = m.pattern;
  float rough = std::clamp(std::isfinite(m.roughness) ? m.roughness : 1.0f, 0.0f, 1.0f);
  d.smooth = rough < smooth_roughness && m.type != MaterialType::diffuse;
  d.alpha = std::max(rough * rough, min_alpha);
  d.complex_ior = m.has_complex_ior;
  d.two_sided_emission = m.two_sided_emission;
  d.texture = m.base_color_texture;
  d.octaves = std::clamp(m.octaves, 1, 16);
  d.base_color = m.base_color;
  d.color2 = m.color2;
  d.eta = m.eta;
  d.k = m.k;
  d.specular = m.specular;
  d.emission = m.emission;
  // ior 1 would make a dielectric invisible and divide by zero in the rough lobe's Jacobian
  d.ior = std::isfinite(m.ior) && std::fabs(m.ior - 1.0f) > 1e-3f && m.ior > 0.0f ? m.ior : 1.5f;
  d.pattern_scale = m.pattern_scale;
  return d;
}

ShaderKind shader_kind(const MaterialDesc& m) {
  ShaderKind k;
  k.type = m.type;
  k.pattern = m.pattern;
  k.smooth = m.smooth;
  k.complex_ior = m.complex_ior && m.type == MaterialType::conductor;
  k.textured = m.texture >= 0;
  k.emitter = m.light_pdf_area > 0.0f;
  k.two_sided_emission = k.emitter && m.two_sided_emission;
  switch (m.pattern) {
    case Pattern::fbm: case Pattern::turbulence: case Pattern::marble: case Pattern::wood: case Pattern::layered:
      k.octaves = m.octaves;
      break;
    case Pattern::none: case Pattern::checker: case Pattern::noise: case Pattern::brick: break;
  }
  return k;
}

// Vose's alias method: O(n) build, O(1) sampling with one gather per lane.
static void build_alias(const std::vector<double>& w, std::vector<float>& prob, std::vector<uint32_t>& alias) {
  const size_t n = w.size();
  double sum = 0;
  for (double x : w) sum += x;
  prob.assign(n, 1.0f);
  alias.resize(n);
  std::vector<double> scaled(n);
  std::vector<uint32_t> small, large;
  for (size_t i = 0; i < n; ++i) {
    alias[i] = uint32_t(i);
    scaled[i] = w[i] * double(n) / sum;
    (scaled[i] < 1.0 ? small : large).push_back(uint32_t(i));
  }
  while (!small.empty() && !large.empty()) {
    uint32_t s = small.back(), l = large.back();
    small.pop_back();
    prob[s] = float(scaled[s]);
    alias[s] = l;
    scaled[l] -= 1.0 - scaled[s];
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // leftovers are 1 up to rounding
  for (uint32_t i : small) prob[i] = 1.0f;
  for (uint32_t i : large) prob[i] = 1.0f;
}

float env_select_prob(double area_power, double env_radiance_integral, double scene_radius) {
  if (!(env_radiance_integral > 0.0)) return 0.0f;
  if (!(area_power > 0.0)) return 1.0f;
  const double env_power = env_radiance_integral * scene_radius * scene_radius;
  return float(std::clamp(env_power / (env_power + area_power), 0.25, 0.75));
}

ShadingData::ShadingData(const Scene& scene, const EnvLight* env) {
  materials_.reserve(scene.materials.size());
  for (const Material& m : scene.materials) materials_.push_back(make_material_desc(m));
  for (const Texture& t : scene.textures) {
    RS_CHECK(t.consistent(), "texture size mismatch");
    if (t.srgb8.empty())
      textures_.push_back({t.rgb.data(), t.width, t.height});
    else
      textures_.push_back({nullptr, t.width, t.height, t.srgb8.data(), srgb8_table()});
  }
  for (MaterialDesc& d : materials_)
    if (d.texture >= int(textures_.size()) || (d.texture >= 0 && textures_[d.texture].width <= 0)) d.texture = -1;

  // lights: power = average emission * area
  std::vector<double> power;
  double total = 0;
  for (const AreaLight& l : scene.lights) {
    double p = (double(l.emission.x) + l.emission.y + l.emission.z) / 3.0 * l.area;
    if (!(p > 0.0) || !std::isfinite(p)) continue;
    power.push_back(p);
    total += p;
    light_prim_.push_back(l.prim);
    for (int c = 0; c < 3; ++c) light_emission_[c].push_back(l.emission[c]);
    light_two_sided_.push_back(scene.materials[scene.mesh.material[l.prim]].two_sided_emission);
  }
  if (env && !env->black()) {
    Bbox3 box;
    for (const Vec3& p : scene.mesh.positions) box.extend(p);
    double radius = box.empty() ? 1.0 : 0.5 * double(length(box.extent()));
    if (!std::isfinite(radius)) radius = 1.0;
    ctx_.env = env->view();
    ctx_.env.select_prob = env_select_prob(total, env->radiance_integral(), radius);
  }
  if (!power.empty()) {
    build_alias(power, light_prob_, light_alias_);
    // Area pdfs count the probability of choosing an area light rather than the environment.
    const double area_share = 1.0 - double(ctx_.env.select_prob);
    for (size_t i = 0; i < power.size(); ++i) {
      float avg = (light_emission_[0][i] + light_emission_[1][i] + light_emission_[2][i]) / 3.0f;
      light_pdf_.push_back(float(avg / total * area_share));
    }
    for (size_t m = 0; m < materials_.size(); ++m) {
      const Vec3 e = materials_[m].emission;
      float avg = (e.x + e.y + e.z) / 3.0f;
      if (avg > 0.0f) materials_[m].light_pdf_area = float(avg / total * area_share);
    }
  }

  // Kinds numbered in order of first appearance; ranks list the materials kind by kind, in id
  // order inside a kind.
  std::map<ShaderKind, uint32_t> kinds;
  material_kind_.resize(materials_.size());
  for (size_t m = 0; m < materials_.size(); ++m)
    material_kind_[m] = kinds.try_emplace(shader_kind(materials_[m]), uint32_t(kinds.size())).first->second;
  by_rank_.resize(materials_.size());
  for (size_t m = 0; m < materials_.size(); ++m) by_rank_[m] = uint32_t(m);
  std::stable_sort(by_rank_.begin(), by_rank_.end(),
                   [&](uint32_t a, uint32_t b) { return material_kind_[a] < material_kind_[b]; });
  sort_rank_.resize(materials_.size());
  for (size_t r = 0; r < by_rank_.size(); ++r) sort_rank_[by_rank_[r]] = uint32_t(r);

  // Kernels gather material parameters at index id * sizeof(MaterialDesc) / 4 in 32 bits.
  RS_CHECK(materials_.size() < size_t(INT32_MAX) / (sizeof(MaterialDesc) / sizeof(float)), "too many materials");
  for (uint32_t id : scene.mesh.material) RS_CHECK(id < materials_.size(), "triangle material id out of range");

  ctx_.materials = materials_.data();
  ctx_.material_count = uint32_t(materials_.size());
  ctx_.material_kind = material_kind_.data();
  ctx_.sort_rank = sort_rank_.data();
  ctx_.by_rank = by_rank_.data();
  ctx_.kind_count = uint32_t(kinds.size());
  ctx_.textures = textures_.data();
  const TriangleMesh& mesh = scene.mesh;
  RS_CHECK(!mesh.has_normals() || mesh.normals.size() == mesh.positions.size(), "normals / positions size mismatch");
  RS_CHECK(!mesh.has_uvs() || mesh.uvs.size() == mesh.positions.size(), "uvs / positions size mismatch");
  static_assert(sizeof(Vec3) == 3 * sizeof(float) && sizeof(Vec2) == 2 * sizeof(float));
  ctx_.geom.positions = &mesh.positions.data()->x;
  ctx_.geom.normals = mesh.has_normals() ? &mesh.normals.data()->x : nullptr;
  ctx_.geom.uvs = mesh.has_uvs() ? &mesh.uvs.data()->x : nullptr;
  ctx_.geom.indices = mesh.indices.data();
  ctx_.geom.material = mesh.material.data();
  LightTable& lt = ctx_.lights;
  lt.count = uint32_t(light_prim_.size());
  lt.prob = light_prob_.data();
  lt.alias = light_alias_.data();
  lt.prim = light_prim_.data();
  for (int c = 0; c < 3; ++c) lt.emission[c] = light_emission_[c].data();
  lt.two_sided = light_two_sided_.data();
  lt.pdf_area = light_pdf_.data();
}

}  // namespace rs
