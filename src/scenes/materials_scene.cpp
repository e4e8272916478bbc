// builtin:materials-N: a 16 x 16 grid of tessellated objects on tiled ground (about 290K
// triangles) whose material assignment cycles through N materials, the scene that stresses
// shading coherence. Geometry, camera and lights never depend on N.
#include <cmath>
#include <string>
#include <utility>
#include "core/rng.h"
#include "scenes/builtin_scenes.h"
#include "scenes/mesh_builder.h"

namespace rs {
namespace {

constexpr int grid_cells = 16;
constexpr float cell_size = 3.0f;

/// Deterministic uniform [0, 1) from (key, salt), independent of platform and call order.
float unit(uint32_t key, uint32_t salt) { return bits_to_unit_float(hash32(hash32(key * 0x9e3779b9u + salt))); }

/// HSV (h in turns) to linear RGB.
Vec3 hsv(float h, float s, float v) {
  h = (h - std::floor(h)) * 6.0f;
  int i = int(h) % 6;
  float f = h - std::floor(h);
  float p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

const char* pattern_name(Pattern p) {
  switch (p) {
    case Pattern::none: return "plain";
    case Pattern::checker: return "checker";
    case Pattern::noise: return "noise";
    case Pattern::fbm: return "fbm";
    case Pattern::turbulence: return "turbulence";
    case Pattern::marble: return "marble";
    case Pattern::wood: return "wood";
    case Pattern::brick: return "brick";
    case Pattern::layered: return "layered";
  }
  return "?";
}

const char* type_name(MaterialType t) {
  switch (t) {
    case MaterialType::diffuse: return "diffuse";
    case MaterialType::conductor: return "conductor";
    case MaterialType::dielectric: return "dielectric";
    case MaterialType::plastic: return "plastic";
  }
  return "?";
}

}  // namespace

Material materials_scene_material(int k) {
  const uint32_t key = uint32_t(k);
  auto r = [&](uint32_t salt) { return unit(key, salt); };
  Material m;
  m.base_color = hsv(r(1), 0.35f + 0.55f * r(2), 0.45f + 0.45f * r(3));
  m.color2 = hsv(r(4), 0.2f + 0.6f * r(5), 0.1f + 0.5f * r(6));
  m.pattern_scale = 1.5f + 4.0f * r(7);
  m.roughness = 0.1f + 0.6f * r(8);
  // The kind cycles with period 8 so every N >= 8 mixes all of them: cheap (plain diffuse
  // and plastic, simple patterns) next to expensive (many-octave marble, wood, fbm, layered).
  switch (k % 8) {
    case 0: {
      static constexpr Pattern cheap[4] = {Pattern::none, Pattern::none, Pattern::checker, Pattern::noise};
      m.pattern = cheap[hash32(key + 11u) % 4];
      m.octaves = 1;
      break;
    }
    case 1: {
      static constexpr Pattern cheap[4] = {Pattern::none, Pattern::none, Pattern::brick, Pattern::turbulence};
      m.type = MaterialType::plastic;
      m.pattern = cheap[hash32(key + 13u) % 4];
      m.octaves = 3;
      break;
    }
    case 2:
      m.pattern = Pattern::marble;
      m.octaves = 6 + int(hash32(key + 17u) % 5);
      m.color2 = m.color2 * 0.3f;
      break;
    case 3: {
      // Gold, copper, silver, aluminium: normal-incidence reflectance in linear RGB.
      static constexpr Vec3 metals[4] = {{1.0f, 0.78f, 0.34f}, {0.96f, 0.64f, 0.54f}, {0.97f, 0.96f, 0.91f},
                                         {0.91f, 0.92f, 0.92f}};
      m.type = MaterialType::conductor;
      m.base_color = metals[hash32(key + 19u) % 4];
      m.roughness = 0.05f + 0.45f * r(9);
      break;
    }
    case 4:
      m.type = MaterialType::plastic;
      m.pattern = Pattern::wood;
      m.octaves = 4 + int(hash32(key + 23u) % 5);
      m.base_color = hsv(0.07f + 0.04f * r(10), 0.6f, 0.55f);
      m.color2 = hsv(0.06f, 0.7f, 0.25f);
      break;
    case 5:
      m.type = MaterialType::dielectric;
      m.base_color = hsv(r(1), 0.1f + 0.3f * r(2), 1.0f);  // light tint: glass stays bright
      m.roughness = r(11) < 0.5f ? 0.0f : 0.1f + 0.3f * r(12);
      m.ior = 1.4f + 0.4f * r(13);
      break;
    case 6:
      m.pattern = Pattern::fbm;
      m.octaves = 8 + int(hash32(key + 29u) % 9);
      break;
    default:
      m.type = MaterialType::plastic;
      m.pattern = Pattern::layered;
      m.octaves = 6 + int(hash32(key + 31u) % 7);
      break;
  }
  m.name = "mat" + std::to_string(k) + "-" + type_name(m.type) + "-" + pattern_name(m.pattern);
  return m;
}

Scene make_materials_scene(int n) {
  Scene s;
  for (int k = 0; k < n; ++k) s.materials.push_back(materials_scene_material(k));
  Material light;
  light.name = "light";
  light.base_color = Vec3(0.0f);
  light.emission = {14.0f, 13.4f, 12.3f};
  s.materials.push_back(light);
  const uint32_t light_id = uint32_t(n);

  // Objects take materials in a scrambled order (a fixed permutation of the 256 cells), so
  // neighbours differ and the kinds do not line up in columns; with N <= 256 cells every
  // material is used.
  constexpr int cells = grid_cells * grid_cells;
  uint32_t order[cells];
  for (int i = 0; i < cells; ++i) order[i] = uint32_t(i);
  for (int i = cells - 1; i > 0; --i) std::swap(order[i], order[hash32(uint32_t(i) * 0x85ebca6bu + 1u) % uint32_t(i + 1)]);

  MeshBuilder mb(s.mesh);
  mb.reserve(172100, 293900);  // the exact totals are 172076 and 293824
  const float extent = grid_cells * cell_size;
  for (int row = 0; row < grid_cells; ++row)
    for (int col = 0; col < grid_cells; ++col) {
      const uint32_t cell = uint32_t(row * grid_cells + col);
      auto r = [&](uint32_t salt) { return unit(cell + 1000u, salt); };
      Vec3 centre(-0.5f * extent + (float(col) + 0.5f) * cell_size, 0.0f,
                  -0.5f * extent + (float(row) + 0.5f) * cell_size);

      // Ground tile: another cell's material, skipping metal and glass (a glass tile would
      // show the void under the ground) by taking the next material in the cycle, which is
      // then opaque and non-metallic (kinds cycle with period 8, see materials_scene_material).
      uint32_t tile = order[(cell + 128u) % cells] % uint32_t(n);
      MaterialType tile_type = s.materials[tile].type;
      if (tile_type == MaterialType::conductor || tile_type == MaterialType::dielectric) tile = (tile + 1u) % uint32_t(n);
      mb.set_material(tile);
      Vec3 corner = centre - Vec3(0.5f * cell_size, 0.0f, -0.5f * cell_size);
      mb.quad(corner, {cell_size, 0, 0}, {0, 0, -cell_size}, 4, 4);

      mb.set_material(order[cell] % uint32_t(n));
      float size = 0.75f + 0.35f * r(1);
      Frame f = Frame::rotate_y(centre, 6.2831853f * r(2));
      switch (hash32(cell * 0x2545f491u + 7u) % 4) {
        case 0:
          f.origin.y = size;
          mb.sphere(f, size, 44, 22);  // 1848 triangles
          break;
        case 1: {
          // Tilted so it rests on the ground at one point and shows its hole.
          float minor = 0.3f * size, tilt = 0.5f + 0.6f * r(3);
          Frame t = Frame::with_up({0, 0, 0}, {std::sin(tilt), std::cos(tilt), 0.0f});
          t.origin = {0.0f, 0.8f * size * std::sin(tilt) + minor, 0.0f};
          Frame g;
          g.origin = f.point(t.origin);
          g.x = f.vector(t.x), g.y = f.vector(t.y), g.z = f.vector(t.z);
          mb.torus(g, size * 0.8f, minor, 44, 16);  // 1408 triangles
          break;
        }
        case 2:
          f.origin.y = 0.8f * size;
          mb.box(f, Vec3(0.8f * size, 0.8f * size, 0.6f * size), 7);  // 588 triangles
          break;
        default:
          mb.cylinder(f, 0.6f * size, 1.8f * size, 44, 6);  // 616 triangles
          break;
      }
    }

  // Four area lights over the quadrants, facing down, above the camera so it never sees
  // their unlit backs.
  mb.set_material(light_id);
  const float light_size = 10.0f, height = 20.0f;
  for (int q = 0; q < 4; ++q) {
    float cx = (q & 1 ? 1.0f : -1.0f) * 0.25f * extent, cz = (q & 2 ? 1.0f : -1.0f) * 0.25f * extent;
    Vec3 corner(cx - 0.5f * light_size, height, cz - 0.5f * light_size);
    mb.quad(corner, {light_size, 0, 0}, {0, 0, light_size});  // cross(x, z) = -y: faces down
  }

  s.camera.eye = {0.0f, 18.0f, 40.0f};
  s.camera.target = {0.0f, 0.0f, 11.0f};
  s.camera.vfov_deg = 45.0f;
  s.has_camera = true;
  return s;
}

}  // namespace rs
