// OBJ + MTL loader features: numbering, triangulation, attributes, MTL material mapping, map_Kd.
#include <gtest/gtest.h>
#include <cmath>
#include <stb/stb_image_write.h>
#include "scene/io/obj_loader.h"
#include "scenes/load_scene.h"
#include "scene_test_util.h"

namespace rs {
namespace {

using test::TempDir;
using test::write_file;

void expect_vec(Vec3 a, Vec3 b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

const char* const square_vertices =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 1 1 0\n"
    "v 0 1 0\n";

TEST(ObjLoader, NumbersFacesInFileOrderAcrossGroupsAndMaterials) {
  TempDir dir;
  write_file(dir.path("m.mtl"), "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\n");
  write_file(dir.path("order.obj"), std::string("mtllib m.mtl\n") + square_vertices +
                                        "o first\nusemtl b\nf 1 2 3\nusemtl a\nf 1 3 4\n"
                                        "o second\nusemtl b\nf 2 3 4\nf 1 2 4\n");
  Scene s = load_scene(dir.path("order.obj"));
  ASSERT_EQ(s.mesh.triangle_count(), 4u);
  EXPECT_EQ(s.mesh.material, (std::vector<uint32_t>{1, 0, 1, 1}));
  expect_vec(s.mesh.vertex(1, 2), {0, 1, 0});
  expect_vec(s.mesh.vertex(2, 0), {1, 0, 0});
  EXPECT_EQ(s.used_material_count(), 2u);
}

TEST(ObjLoader, SplitsQuadsAlongTheShorterDiagonal) {
  TempDir dir;
  // A kite: the 1-3 diagonal (length 1) is shorter than 0-2 (length 4), so the split is
  // [0,1,3], [1,2,3] in tinyobjloader's order.
  write_file(dir.path("quad.obj"), "v 0 0 0\nv 2 -0.5 0\nv 4 0 0\nv 2 0.5 0\nf 1 2 3 4\n");
  Scene s = load_scene(dir.path("quad.obj"));
  ASSERT_EQ(s.mesh.triangle_count(), 2u);
  expect_vec(s.mesh.vertex(0, 2), {2, 0.5f, 0});
  expect_vec(s.mesh.vertex(1, 0), {2, -0.5f, 0});
}

TEST(ObjLoader, TriangulatesPolygonsAndResolvesRelativeIndices) {
  TempDir dir;
  write_file(dir.path("poly.obj"),
             "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 2 0\nv -1 1 0\nf -6 -5 -4 -3 -2 -1\n");
  Scene s = load_scene(dir.path("poly.obj"));
  EXPECT_EQ(s.mesh.triangle_count(), 4u);
  float area = 0;
  for (size_t t = 0; t < s.mesh.triangle_count(); ++t) area += 0.5f * length(geometric_normal(s.mesh, t));
  EXPECT_NEAR(area, 4.0f, 1e-5);  // hexagon area (shoelace), so the triangles tile it
}

TEST(ObjLoader, ReadsNormalsAndFlipsTexcoordV) {
  TempDir dir;
  write_file(dir.path("attr.obj"), std::string(square_vertices) +
                                       "vn 0 0 2\nvt 0 0\nvt 1 0.25\nvt 1 1\n"
                                       "f 1/1/1 2/2/1 3/3/1\n");
  Scene s = load_scene(dir.path("attr.obj"));
  ASSERT_TRUE(s.mesh.has_normals());
  ASSERT_TRUE(s.mesh.has_uvs());
  expect_vec(s.mesh.normals[s.mesh.indices[0]], {0, 0, 1});
  EXPECT_FLOAT_EQ(s.mesh.uvs[s.mesh.indices[1]].x, 1.0f);
  EXPECT_FLOAT_EQ(s.mesh.uvs[s.mesh.indices[1]].y, 0.75f);
}

TEST(ObjLoader, FacesWithoutNormalsGetFlatNormalsWhenOthersHaveThem) {
  TempDir dir;
  write_file(dir.path("mixed.obj"), std::string(square_vertices) + "vn 0 1 0\nf 1//1 2//1 3//1\nf 1 3 4\n");
  Scene s = load_scene(dir.path("mixed.obj"));
  ASSERT_TRUE(s.mesh.has_normals());
  expect_vec(s.mesh.normals[s.mesh.indices[0]], {0, 1, 0});
  expect_vec(s.mesh.normals[s.mesh.indices[3]], {0, 0, 1});
  EXPECT_EQ(s.mesh.normals.size(), s.mesh.positions.size());
}

TEST(ObjLoader, MapsMtlToMaterialTypes) {
  TempDir dir;
  write_file(dir.path("kinds.mtl"),
             "newmtl matte\nKd 0.5 0.6 0.7\nKs 0 0 0\nillum 1\n"
             "newmtl coat\nKd 0.8 0.1 0.1\nKs 0.04 0.04 0.04\nNs 48\nillum 2\n"
             "newmtl mirror\nKd 0 0 0\nKs 0.9 0.9 0.9\nNs 1000\nillum 3\n"
             "newmtl glass\nKd 0 0 0\nKs 1 1 1\nNi 1.45\nillum 7\n"
             "newmtl thin\nKd 0.5 0.5 0.5\nNi 1.3\nd 0.4\nillum 2\n"
             "newmtl metal\nKd 0.01 0.01 0.01\nKs 0.7 0.6 0.5\nNs 200\nillum 2\n"
             "newmtl lamp\nKd 0 0 0\nKe 10 9 8\n");
  std::string obj = "mtllib kinds.mtl\n" + std::string(square_vertices);
  for (const char* m : {"matte", "coat", "mirror", "glass", "thin", "metal", "lamp"}) obj += "usemtl " + std::string(m) + "\nf 1 2 3\n";
  write_file(dir.path("kinds.obj"), obj);
  Scene s = load_scene(dir.path("kinds.obj"));
  ASSERT_EQ(s.materials.size(), 7u);
  EXPECT_EQ(s.materials[0].type, MaterialType::diffuse);
  expect_vec(s.materials[0].base_color, {0.5f, 0.6f, 0.7f});
  EXPECT_EQ(s.materials[1].type, MaterialType::plastic);
  expect_vec(s.materials[1].specular, Vec3(0.04f));
  EXPECT_NEAR(s.materials[1].roughness, std::sqrt(std::sqrt(2.0f / 50.0f)), 1e-6);
  EXPECT_EQ(s.materials[2].type, MaterialType::conductor);
  expect_vec(s.materials[2].base_color, Vec3(0.9f));
  EXPECT_FLOAT_EQ(s.materials[2].roughness, 0.0f);
  EXPECT_EQ(s.materials[3].type, MaterialType::dielectric);
  EXPECT_FLOAT_EQ(s.materials[3].ior, 1.45f);
  EXPECT_EQ(s.materials[4].type, MaterialType::dielectric);
  EXPECT_FLOAT_EQ(s.materials[4].ior, 1.3f);
  EXPECT_EQ(s.materials[5].type, MaterialType::conductor);
  expect_vec(s.materials[5].emission, Vec3(0.0f));
  expect_vec(s.materials[6].emission, {10, 9, 8});
  EXPECT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.used_material_count(), 7u);
}

TEST(ObjLoader, FacesWithoutMaterialUseDefault) {
  TempDir dir;
  write_file(dir.path("m.mtl"), "newmtl a\nKd 1 0 0\n");
  write_file(dir.path("nomat.obj"), "mtllib m.mtl\n" + std::string(square_vertices) + "f 1 2 3\nusemtl a\nf 1 3 4\n");
  Scene s = load_scene(dir.path("nomat.obj"));
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.mesh.material, (std::vector<uint32_t>{1, 0}));
  EXPECT_EQ(s.materials[1].name, "default");
}

TEST(ObjLoader, LoadsMapKdAsLinearTexture) {
  TempDir dir;
  const unsigned char px[6] = {255, 128, 0, 0, 0, 255};
  ASSERT_TRUE(stbi_write_png(dir.path("k.png").c_str(), 2, 1, 3, px, 6));
  write_file(dir.path("t.mtl"), "newmtl t\nKd 1 1 1\nmap_Kd k.png\nnewmtl u\nmap_Kd k.png\n");
  write_file(dir.path("tex.obj"), "mtllib t.mtl\n" + std::string(square_vertices) + "usemtl t\nf 1 2 3\nusemtl u\nf 1 3 4\n");
  Scene s = load_scene(dir.path("tex.obj"));
  ASSERT_EQ(s.textures.size(), 1u);  // shared by both materials
  EXPECT_EQ(s.materials[0].base_color_texture, 0);
  EXPECT_EQ(s.materials[1].base_color_texture, 0);
  ASSERT_TRUE(s.textures[0].consistent());
  EXPECT_NEAR(s.textures[0].texel(0).y, 0.2158605f, 1e-5);
  EXPECT_FLOAT_EQ(s.textures[0].texel(1).z, 1.0f);
}

TEST(ObjLoader, MissingTextureAndMtlOnlyWarn) {
  TempDir dir;
  write_file(dir.path("t.mtl"), "newmtl t\nKd 0.3 0.3 0.3\nmap_Kd gone.png\n");
  write_file(dir.path("warn.obj"), "mtllib t.mtl\nmtllib nothere.mtl\n" + std::string(square_vertices) + "usemtl t\nf 1 2 3\n");
  Scene s = load_scene(dir.path("warn.obj"));
  EXPECT_EQ(s.materials[0].base_color_texture, -1);
  expect_vec(s.materials[0].base_color, Vec3(0.3f));
  bool tex = false, mtl = false;
  for (const auto& w : s.warnings) {
    tex |= w.find("gone.png") != std::string::npos;
    mtl |= w.find("nothere.mtl") != std::string::npos;
  }
  EXPECT_TRUE(tex);
  EXPECT_TRUE(mtl);
}

}  // namespace
}  // namespace rs
