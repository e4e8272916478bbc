// builtin:cornell: the Cornell box from the measured data of Cornell's Program of Computer
// Graphics (www.graphics.cornell.edu/online/box/data.html), open toward the camera.
#include <initializer_list>
#include "scenes/builtin_scenes.h"
#include "scenes/mesh_builder.h"

namespace rs {
namespace {

/// Appends the planar polygon a, b, c, d (counter-clockwise seen from the side it faces) as
/// two triangles with its flat normal.
void polygon(MeshBuilder& mb, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  Vec3 n = cross(b - a, c - a);
  uint32_t i = mb.vertex(a, n, {0, 0});
  mb.vertex(b, n, {1, 0});
  mb.vertex(c, n, {1, 1});
  mb.vertex(d, n, {0, 1});
  mb.triangle(i, i + 1, i + 2);
  mb.triangle(i, i + 2, i + 3);
}

/// A block from its top quad (counter-clockwise seen from above) standing on y = 0: top
/// plus four sides, no bottom (it rests on the floor).
void block(MeshBuilder& mb, std::initializer_list<Vec3> top_list) {
  const Vec3* top = top_list.begin();
  polygon(mb, top[0], top[1], top[2], top[3]);
  for (int k = 0; k < 4; ++k) {
    Vec3 a = top[k], b = top[(k + 1) % 4];
    Vec3 a0(a.x, 0.0f, a.z), b0(b.x, 0.0f, b.z);
    // Seen from outside, the side runs a -> b along the top: go down from b to b0, then a0.
    polygon(mb, b0, b, a, a0);
  }
}

}  // namespace

Scene make_cornell_scene() {
  Scene s;
  // Reflectances and emission as in pbrt's and Mitsuba's Cornell box renditions of the
  // measured spectra (the light's radiance (17, 12, 4) in RGB).
  auto diffuse = [](const char* name, Vec3 c) {
    Material m;
    m.name = name;
    m.base_color = c;
    return m;
  };
  s.materials.push_back(diffuse("white", {0.73f, 0.73f, 0.73f}));
  s.materials.push_back(diffuse("red", {0.63f, 0.065f, 0.05f}));
  s.materials.push_back(diffuse("green", {0.14f, 0.45f, 0.091f}));
  Material light = diffuse("light", {0.78f, 0.78f, 0.78f});
  light.emission = {17.0f, 12.0f, 4.0f};
  s.materials.push_back(light);
  enum : uint32_t { white, red, green, emitter };

  MeshBuilder mb(s.mesh);
  mb.set_material(white);
  polygon(mb, {552.8f, 0, 0}, {0, 0, 0}, {0, 0, 559.2f}, {549.6f, 0, 559.2f});                  // floor
  polygon(mb, {556, 548.8f, 0}, {556, 548.8f, 559.2f}, {0, 548.8f, 559.2f}, {0, 548.8f, 0});    // ceiling
  polygon(mb, {549.6f, 0, 559.2f}, {0, 0, 559.2f}, {0, 548.8f, 559.2f}, {556, 548.8f, 559.2f});  // back
  mb.set_material(green);
  polygon(mb, {0, 0, 559.2f}, {0, 0, 0}, {0, 548.8f, 0}, {0, 548.8f, 559.2f});  // x = 0, right in the image
  mb.set_material(red);
  polygon(mb, {552.8f, 0, 0}, {549.6f, 0, 559.2f}, {556, 548.8f, 559.2f}, {556, 548.8f, 0});  // left
  // The light sits 0.1 below the ceiling (not coplanar with it) and faces down.
  mb.set_material(emitter);
  polygon(mb, {343, 548.7f, 227}, {343, 548.7f, 332}, {213, 548.7f, 332}, {213, 548.7f, 227});
  mb.set_material(white);
  block(mb, {{130, 165, 65}, {82, 165, 225}, {240, 165, 272}, {290, 165, 114}});    // short block
  block(mb, {{423, 330, 247}, {265, 330, 296}, {314, 330, 456}, {472, 330, 406}});  // tall block

  s.camera.eye = {278, 273, -800};
  s.camera.target = {278, 273, 0};
  s.camera.up = {0, 1, 0};
  s.camera.vfov_deg = 37.0f;
  s.camera.aspect = 1.0f;
  s.has_camera = true;
  return s;
}

}  // namespace rs
