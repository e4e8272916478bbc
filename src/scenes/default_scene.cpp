// builtin:default, the showcase: a studio backdrop, a tiled turntable, gold, glass and marble
// spheres, a UV-textured globe, a wooden block, a copper torus knot and two area lights
// (about 150K triangles).
#include <cmath>
#include <vector>
#include "scenes/builtin_scenes.h"
#include "scenes/mesh_builder.h"
#include "scenes/procedural_textures.h"

namespace rs {
namespace {

constexpr float pi = 3.14159265358979324f;

/// Cross-section (y, z) of a photo-studio sweep: floor toward the camera, a quarter circle,
/// then the back wall. Runs away from the camera and up, so its left side faces the scene.
std::vector<Vec2> sweep_profile() {
  std::vector<Vec2> pts;
  const float front = 12.0f, bend_z = -6.0f, radius = 5.0f, top = 16.0f;
  for (int i = 0; i < 12; ++i) pts.push_back({0.0f, front + (bend_z - front) * float(i) / 12.0f});
  for (int i = 0; i <= 24; ++i) {
    float a = 0.5f * pi * float(i) / 24.0f;
    pts.push_back({radius - radius * std::cos(a), bend_z - radius * std::sin(a)});
  }
  for (int i = 1; i <= 6; ++i) pts.push_back({radius + (top - radius) * float(i) / 6.0f, bend_z - radius});
  return pts;
}

Material make(const char* name, MaterialType type, Vec3 colour, float roughness) {
  Material m;
  m.name = name;
  m.type = type;
  m.base_color = colour;
  m.roughness = roughness;
  return m;
}

}  // namespace

Scene make_default_scene() {
  Scene s;
  s.textures.push_back(make_tile_texture(512, 8));
  s.textures.push_back(make_uv_grid_texture(1024, 512));

  enum : uint32_t { backdrop, tiles, gold, glass, marble, globe, wood, copper, clay, layered, softbox, fill };
  s.materials.push_back(make("backdrop", MaterialType::diffuse, {0.62f, 0.62f, 0.64f}, 1.0f));
  Material m = make("tiles", MaterialType::plastic, Vec3(1.0f), 0.3f);
  m.base_color_texture = 0;
  s.materials.push_back(m);
  // Complex IORs of gold and copper at ~650/550/450 nm (RGB), as in pbrt's metal data.
  m = make("gold", MaterialType::conductor, {1.0f, 0.78f, 0.34f}, 0.15f);
  m.has_complex_ior = true;
  m.eta = {0.143f, 0.374f, 1.442f};
  m.k = {3.983f, 2.385f, 1.603f};
  s.materials.push_back(m);
  m = make("glass", MaterialType::dielectric, Vec3(1.0f), 0.0f);
  m.ior = 1.5f;
  s.materials.push_back(m);
  m = make("marble", MaterialType::plastic, {0.92f, 0.90f, 0.86f}, 0.15f);
  m.pattern = Pattern::marble;
  m.color2 = {0.18f, 0.20f, 0.26f};
  m.pattern_scale = 2.5f;
  m.octaves = 8;
  s.materials.push_back(m);
  m = make("globe", MaterialType::diffuse, Vec3(1.0f), 1.0f);
  m.base_color_texture = 1;
  s.materials.push_back(m);
  m = make("wood", MaterialType::plastic, {0.62f, 0.38f, 0.18f}, 0.35f);
  m.pattern = Pattern::wood;
  m.color2 = {0.30f, 0.15f, 0.06f};
  m.pattern_scale = 3.0f;
  m.octaves = 6;
  s.materials.push_back(m);
  m = make("copper", MaterialType::conductor, {0.955f, 0.638f, 0.538f}, 0.3f);
  m.has_complex_ior = true;
  m.eta = {0.200f, 0.924f, 1.102f};
  m.k = {3.912f, 2.452f, 2.142f};
  s.materials.push_back(m);
  s.materials.push_back(make("red-clay", MaterialType::diffuse, {0.65f, 0.12f, 0.08f}, 1.0f));
  m = make("layered", MaterialType::plastic, {0.20f, 0.35f, 0.65f}, 0.2f);
  m.pattern = Pattern::layered;
  m.color2 = {0.85f, 0.80f, 0.55f};
  m.pattern_scale = 6.0f;
  m.octaves = 6;
  s.materials.push_back(m);
  m = make("softbox", MaterialType::diffuse, Vec3(0.0f), 1.0f);
  m.emission = {11.0f, 10.6f, 10.0f};
  s.materials.push_back(m);
  m = make("fill-light", MaterialType::diffuse, Vec3(0.0f), 1.0f);
  m.emission = {2.2f, 2.8f, 4.0f};  // cool rim light from the left
  s.materials.push_back(m);

  MeshBuilder mb(s.mesh);
  mb.reserve(76000, 146100);  // the exact totals are 75988 and 146084
  mb.set_material(backdrop);
  std::vector<Vec2> profile = sweep_profile();
  mb.extrude(Frame{}, profile.data(), int(profile.size()), 20.0f, 40);

  // Tiled turntable; its top cap carries the tile texture over [0,1]^2.
  const float deck = 0.15f;
  mb.set_material(tiles);
  mb.cylinder(Frame{}, 5.0f, deck, 128, 1);

  auto on_deck = [&](float x, float lift, float z) { return Vec3(x, deck + lift, z); };
  // The globe turned so the texture's seam faces away from the camera.
  mb.set_material(globe);
  mb.sphere(Frame::rotate_y(on_deck(-2.0f, 0.8f, 1.4f), 0.5f * pi), 0.8f, 128, 64);
  mb.set_material(glass);
  mb.sphere(Frame::rotate_y(on_deck(0.0f, 0.8f, 1.9f), 0.0f), 0.8f, 128, 64);
  mb.set_material(marble);
  mb.sphere(Frame::rotate_y(on_deck(2.0f, 0.8f, 1.4f), 0.0f), 0.8f, 128, 64);
  mb.set_material(gold);
  mb.sphere(Frame::rotate_y(on_deck(-3.8f, 0.9f, -1.0f), 0.0f), 0.9f, 128, 64);
  mb.set_material(wood);
  mb.box(Frame::rotate_y(on_deck(3.6f, 0.7f, -1.0f), 0.5f), Vec3(0.7f), 16);
  // The knot stands upright (its plane facing the camera), floating behind the spheres.
  mb.set_material(copper);
  mb.torus_knot(Frame::with_up({0.0f, 2.7f, -2.2f}, {0, 0, 1}), 1.2f, 0.28f, 2, 3, 768, 40);
  mb.set_material(clay);
  mb.sphere(Frame::rotate_y(on_deck(-1.2f, 0.35f, 3.4f), 0.0f), 0.35f, 64, 32);
  mb.set_material(layered);
  mb.torus(Frame::rotate_y(on_deck(1.3f, 0.15f, 3.4f), 0.3f), 0.45f, 0.15f, 96, 48);

  // A softbox above and in front (facing down) and a rim light on the left (facing +x).
  mb.set_material(softbox);
  mb.quad({-3.0f, 9.0f, 1.0f}, {6.0f, 0, 0}, {0, 0, 4.0f});
  mb.set_material(fill);
  mb.quad({-9.0f, 1.0f, 3.5f}, {0, 0, -3.0f}, {0, 3.0f, 0});

  s.camera.eye = {0.0f, 3.2f, 10.5f};
  s.camera.target = {0.0f, 1.2f, 0.0f};
  s.camera.vfov_deg = 38.0f;
  s.has_camera = true;
  return s;
}

}  // namespace rs
