// glTF loader features: index types, modes, transforms, numbering, materials, camera, textures.
#include <gtest/gtest.h>
#include <cmath>
#include <stb/stb_image_write.h>
#include "scene/io/gltf_loader.h"
#include "scene/io/image_texture.h"
#include "scenes/load_scene.h"
#include "scene_test_util.h"

namespace rs {
namespace {

using test::GltfBuilder;
using test::json;
using test::TempDir;

void expect_vec(Vec3 a, Vec3 b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

/// The three corners of triangle t as vertex positions.
std::vector<Vec3> corners(const Scene& s, size_t t) { return {s.mesh.vertex(t, 0), s.mesh.vertex(t, 1), s.mesh.vertex(t, 2)}; }

TEST(GltfLoader, LoadsIndexedTriangleWithEveryIndexType) {
  TempDir dir;
  for (int type : {5121, 5123, 5125}) {
    GltfBuilder b;
    int pos = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5});
    int idx = type == 5121 ? b.add_u8({2, 0, 1}) : type == 5123 ? b.add_u16({2, 0, 1}) : b.add_u32({2, 0, 1});
    b.add_node({{"mesh", b.add_mesh(pos, idx)}});
    Scene s = load_scene(b.write_gltf(dir, test::numbered("t", type, ".gltf")));
    ASSERT_EQ(s.mesh.triangle_count(), 1u) << type;
    expect_vec(s.mesh.vertex(0, 0), {0, 1, 0});
    expect_vec(s.mesh.vertex(0, 1), {0, 0, 0});
    expect_vec(s.mesh.vertex(0, 2), {1, 0, 0});
    EXPECT_EQ(s.used_material_count(), 1u);
  }
}

TEST(GltfLoader, LoadsNonIndexedPrimitive) {
  TempDir dir;
  GltfBuilder b;
  b.add_node({{"mesh", b.add_mesh(b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1}))}});
  Scene s = load_scene(b.write_gltf(dir, "flat.gltf"));
  ASSERT_EQ(s.mesh.triangle_count(), 2u);
  expect_vec(s.mesh.vertex(1, 0), {0, 0, 1});
  expect_vec(s.mesh.vertex(1, 2), {0, 1, 1});
}

TEST(GltfLoader, ReadsInterleavedAttributesAndNormalizedTexcoords) {
  TempDir dir;
  GltfBuilder b;
  // One view, stride 24: position then normal per vertex.
  std::vector<float> inter = {0, 0, 0, 0, 0, 1, 2, 0, 0, 0, 0, 1, 0, 2, 0, 0, 0, 1};
  int view = b.add_view(inter.data(), inter.size() * 4);
  b.doc["bufferViews"][view]["byteStride"] = 24;
  int pos = b.add_accessor(view, 5126, 3, "VEC3");
  int nrm = b.add_accessor(view, 5126, 3, "VEC3");
  b.doc["accessors"][nrm]["byteOffset"] = 12;
  const uint16_t uv16[] = {0, 65535, 65535, 0, 32768, 32768};
  int uv = b.add_accessor(b.add_view(uv16, sizeof uv16), 5123, 3, "VEC2");
  b.doc["accessors"][uv]["normalized"] = true;
  b.add_node({{"mesh", b.add_mesh(pos, -1, -1, -1, nrm, uv)}});
  Scene s = load_gltf(b.write_gltf(dir, "interleaved.gltf"));
  ASSERT_EQ(s.mesh.triangle_count(), 1u);
  expect_vec(s.mesh.vertex(0, 1), {2, 0, 0});
  expect_vec(s.mesh.vertex(0, 2), {0, 2, 0});
  expect_vec(s.mesh.normals[s.mesh.indices[1]], {0, 0, 1});
  EXPECT_FLOAT_EQ(s.mesh.uvs[s.mesh.indices[0]].y, 1.0f);
  EXPECT_FLOAT_EQ(s.mesh.uvs[s.mesh.indices[1]].x, 1.0f);
  EXPECT_NEAR(s.mesh.uvs[s.mesh.indices[2]].x, 0.5f, 1e-4);
}

TEST(GltfLoader, TriangleStripAndFanFollowTheSpecOrder) {
  TempDir dir;
  // Five vertices on the x axis with distinct x so corners identify themselves.
  std::vector<float> p;
  for (int i = 0; i < 5; ++i) p.insert(p.end(), {float(i), float(i * i), 0});
  for (int mode : {5, 6}) {
    GltfBuilder b;
    b.add_node({{"mesh", b.add_mesh(b.add_floats(p), b.add_u16({0, 1, 2, 3, 4}), mode)}});
    Scene s = load_gltf(b.write_gltf(dir, test::numbered("m", mode, ".gltf")));
    ASSERT_EQ(s.mesh.triangle_count(), 3u);
    auto ids = [&](size_t t) {
      std::vector<int> r;
      for (Vec3 v : corners(s, t)) r.push_back(int(v.x));
      return r;
    };
    if (mode == 5) {  // strip: {i, i+1+i%2, i+2-i%2}
      EXPECT_EQ(ids(0), (std::vector<int>{0, 1, 2}));
      EXPECT_EQ(ids(1), (std::vector<int>{1, 3, 2}));
      EXPECT_EQ(ids(2), (std::vector<int>{2, 3, 4}));
    } else {  // fan: {i+1, i+2, 0}
      EXPECT_EQ(ids(0), (std::vector<int>{1, 2, 0}));
      EXPECT_EQ(ids(1), (std::vector<int>{2, 3, 0}));
      EXPECT_EQ(ids(2), (std::vector<int>{3, 4, 0}));
    }
  }
}

TEST(GltfLoader, AppliesMatrixTransform) {
  TempDir dir;
  GltfBuilder b;
  // Column-major: scale x by 2, translate by (10, 20, 30).
  json m = json::array({2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 10, 20, 30, 1});
  b.add_node({{"mesh", b.add_triangle_mesh()}, {"matrix", m}});
  Scene s = load_gltf(b.write_gltf(dir, "matrix.gltf"));
  expect_vec(s.mesh.vertex(0, 1), {12, 20, 30});
  expect_vec(s.mesh.vertex(0, 2), {10, 21, 30});
}

TEST(GltfLoader, AppliesTranslationRotationScaleInThatOrder) {
  TempDir dir;
  GltfBuilder b;
  const float h = std::sqrt(0.5f);  // 90 degrees about z: (x, y, z, w)
  b.add_node({{"mesh", b.add_triangle_mesh()},
              {"translation", {1, 2, 3}},
              {"rotation", {0, 0, h, h}},
              {"scale", {2, 3, 1}}});
  Scene s = load_gltf(b.write_gltf(dir, "trs.gltf"));
  // p' = T R S p: (1,0,0) -> (2,0,0) -> (0,2,0) -> (1,4,3); (0,1,0) -> (0,3,0) -> (-3,0,0) -> (-2,2,3)
  expect_vec(s.mesh.vertex(0, 1), {1, 4, 3});
  expect_vec(s.mesh.vertex(0, 2), {-2, 2, 3});
}

TEST(GltfLoader, ComposesParentBeforeChild) {
  TempDir dir;
  GltfBuilder b;
  int child = b.add_node({{"mesh", b.add_triangle_mesh()}, {"scale", {2, 2, 2}}}, false);
  b.add_node({{"translation", {0, 0, 5}}, {"children", {child}}});
  Scene s = load_gltf(b.write_gltf(dir, "tree.gltf"));
  expect_vec(s.mesh.vertex(0, 1), {2, 0, 5});
}

TEST(GltfLoader, TransformsNormalsByInverseTranspose) {
  TempDir dir;
  GltfBuilder b;
  const float r = std::sqrt(0.5f);
  int pos = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  int nrm = b.add_floats({r, r, 0, r, r, 0, 0, 0, 1});
  b.add_node({{"mesh", b.add_mesh(pos, b.add_u8({0, 1, 2}), -1, -1, nrm)}, {"scale", {2, 1, 1}}});
  Scene s = load_gltf(b.write_gltf(dir, "normals.gltf"));
  ASSERT_TRUE(s.mesh.has_normals());
  // (1,1,0) under diag(2,1,1)^-T = diag(0.5,1,1) -> (0.5,1,0), normalised.
  const float l = std::sqrt(1.25f);
  expect_vec(s.mesh.normals[s.mesh.indices[0]], {0.5f / l, 1 / l, 0});
  expect_vec(s.mesh.normals[s.mesh.indices[2]], {0, 0, 1});
}

TEST(GltfLoader, MirroringTransformKeepsFrontFaceWithNormals) {
  TempDir dir;
  GltfBuilder b;
  int pos = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  int nrm = b.add_floats({0, 0, 1, 0, 0, 1, 0, 0, 1});
  b.add_node({{"mesh", b.add_mesh(pos, b.add_u8({0, 1, 2}), -1, -1, nrm)}, {"scale", {1, 1, -1}}});
  Scene s = load_gltf(b.write_gltf(dir, "mirror.gltf"));
  Vec3 ng = geometric_normal(s.mesh, 0);
  Vec3 ns = s.mesh.normals[s.mesh.indices[0]];
  EXPECT_GT(dot(ng, ns), 0.0f);
  expect_vec(ns, {0, 0, -1});
}

TEST(GltfLoader, NumbersTrianglesDepthFirstInNodeOrder) {
  TempDir dir;
  GltfBuilder b;
  std::vector<int> mats;
  for (int i = 0; i < 4; ++i) mats.push_back(b.add_material({{"name", test::numbered("m", uint64_t(i), "")}}));
  // Scene roots: node A (mesh of material 0) with children C (material 2) then B (material 1);
  // then node D (material 3). Depth-first pre-order: A, C, B, D.
  int c = b.add_node({{"mesh", b.add_triangle_mesh(mats[2])}}, false);
  int bb = b.add_node({{"mesh", b.add_triangle_mesh(mats[1])}}, false);
  b.add_node({{"mesh", b.add_triangle_mesh(mats[0])}, {"children", {c, bb}}});
  // D's mesh has two primitives: material 3 then material 0, two triangles each.
  int pos = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
  int idx = b.add_u16({0, 1, 2, 1, 3, 2});
  json p3 = {{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"material", mats[3]}};
  json p0 = p3;
  p0["material"] = mats[0];
  b.doc["meshes"].push_back({{"primitives", {p3, p0}}});
  b.add_node({{"mesh", int(b.doc["meshes"].size()) - 1}});
  Scene s = load_gltf(b.write_gltf(dir, "order.gltf"));
  EXPECT_EQ(s.mesh.material, (std::vector<uint32_t>{0, 2, 1, 3, 3, 0, 0}));
}

TEST(GltfLoader, UsesDefaultSceneNotFirstScene) {
  TempDir dir;
  GltfBuilder b;
  b.add_node({{"mesh", b.add_triangle_mesh()}});  // in scene 0
  int other = b.add_node({{"mesh", b.add_mesh(b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1}))}}, false);
  b.doc["scenes"].push_back({{"nodes", {other}}});
  b.doc["scene"] = 1;
  Scene s = load_gltf(b.write_gltf(dir, "scene1.gltf"));
  EXPECT_EQ(s.mesh.triangle_count(), 2u);
}

TEST(GltfLoader, SkipsPointsAndLinesWithWarning) {
  TempDir dir;
  GltfBuilder b;
  int pos = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.add_node({{"mesh", b.add_mesh(pos, -1, 0)}});  // points
  b.add_node({{"mesh", b.add_mesh(pos, -1, 1)}});  // lines
  b.add_node({{"mesh", b.add_mesh(pos)}});
  Scene s = load_scene(b.write_gltf(dir, "points.gltf"));
  EXPECT_EQ(s.mesh.triangle_count(), 1u);
  bool warned = false;
  for (const auto& w : s.warnings) warned |= w.find("2 point/line primitives skipped") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(GltfLoader, PrimitiveWithoutMaterialGetsDefault) {
  TempDir dir;
  GltfBuilder b;
  int m = b.add_material({{"name", "red"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 1}}}}});
  b.add_node({{"mesh", b.add_triangle_mesh(m)}});
  b.add_node({{"mesh", b.add_triangle_mesh()}});
  Scene s = load_scene(b.write_gltf(dir, "default.gltf"));
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.mesh.material[0], 0u);
  EXPECT_EQ(s.mesh.material[1], 1u);
  EXPECT_EQ(s.materials[1].name, "default");
  EXPECT_EQ(s.used_material_count(), 2u);
}

TEST(GltfLoader, MapsMetallicRoughnessTransmissionAndEmission) {
  TempDir dir;
  GltfBuilder b;
  b.add_material({{"name", "gold"},
                  {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0.8, 0.3, 1}}, {"metallicFactor", 1}, {"roughnessFactor", 0.2}}}});
  b.add_material({{"name", "glass"},
                  {"pbrMetallicRoughness", {{"metallicFactor", 0}, {"roughnessFactor", 0}}},
                  {"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 1}}}, {"KHR_materials_ior", {{"ior", 1.33}}}}}});
  b.add_material({{"name", "plastic"}, {"pbrMetallicRoughness", {{"metallicFactor", 0}, {"roughnessFactor", 0.5}}}});
  b.add_material({{"name", "matte"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.4, 0.6, 1}}, {"metallicFactor", 0}}}});
  b.add_material({{"name", "lamp"},
                  {"emissiveFactor", {1, 0.5, 0.25}},
                  {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 8}}}}}});
  for (int i = 0; i < 5; ++i) b.add_node({{"mesh", b.add_triangle_mesh(i)}});
  Scene s = load_scene(b.write_gltf(dir, "materials.gltf"));
  ASSERT_EQ(s.materials.size(), 5u);
  EXPECT_EQ(s.materials[0].type, MaterialType::conductor);
  expect_vec(s.materials[0].base_color, {1, 0.8f, 0.3f});
  EXPECT_FLOAT_EQ(s.materials[0].roughness, 0.2f);
  EXPECT_EQ(s.materials[1].type, MaterialType::dielectric);
  EXPECT_FLOAT_EQ(s.materials[1].ior, 1.33f);
  EXPECT_EQ(s.materials[2].type, MaterialType::plastic);
  expect_vec(s.materials[2].specular, Vec3(0.04f));
  EXPECT_EQ(s.materials[3].type, MaterialType::diffuse);
  expect_vec(s.materials[3].base_color, {0.2f, 0.4f, 0.6f});
  expect_vec(s.materials[4].emission, {8, 4, 2});
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].prim, 4u);
}

TEST(GltfLoader, TakesFirstPerspectiveCameraWithItsNodeTransform) {
  TempDir dir;
  GltfBuilder b;
  b.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"aspectRatio", 1.5}, {"znear", 0.1}}}},
                      {{"type", "perspective"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.1}}}}};
  b.add_node({{"mesh", b.add_triangle_mesh()}});
  const float h = std::sqrt(0.5f);  // 90 degrees about y: looks down -x instead of -z
  b.add_node({{"camera", 0}, {"translation", {1, 2, 3}}, {"rotation", {0, h, 0, h}}});
  b.add_node({{"camera", 1}});
  Scene s = load_scene(b.write_gltf(dir, "camera.gltf"));
  ASSERT_TRUE(s.has_camera);
  expect_vec(s.camera.eye, {1, 2, 3});
  expect_vec(s.camera.target, {0, 2, 3});
  expect_vec(s.camera.up, {0, 1, 0});
  EXPECT_NEAR(s.camera.vfov_deg, 0.5 * 180 / 3.14159265358979, 1e-4);
  EXPECT_FLOAT_EQ(s.camera.aspect, 1.5f);
}

TEST(GltfLoader, NoCameraLeavesHasCameraFalse) {
  TempDir dir;
  GltfBuilder b;
  b.add_node({{"mesh", b.add_triangle_mesh()}});
  EXPECT_FALSE(load_gltf(b.write_gltf(dir, "nocam.gltf")).has_camera);
}

/// A 2x1 PNG: (255,128,0) then (0,0,255).
std::vector<unsigned char> tiny_png() {
  const unsigned char px[6] = {255, 128, 0, 0, 0, 255};
  std::vector<unsigned char> out;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        auto* o = static_cast<std::vector<unsigned char>*>(ctx);
        o->insert(o->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
      },
      &out, 2, 1, 3, px, 6);
  return out;
}

void add_textured_material(GltfBuilder& b, json image) {
  b.doc["images"] = {image};
  b.doc["textures"] = {{{"source", 0}}};
  b.add_material({{"name", "tex"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0}}}});
  int pos = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  int uv = b.add_floats({0, 0, 1, 0, 0, 1}, 2);
  b.add_node({{"mesh", b.add_mesh(pos, -1, -1, 0, -1, uv)}});
}

void expect_tiny_png_texture(const Scene& s) {
  ASSERT_EQ(s.textures.size(), 1u);
  ASSERT_EQ(s.materials[0].base_color_texture, 0);
  const Texture& t = s.textures[0];
  ASSERT_EQ(t.width, 2);
  ASSERT_EQ(t.height, 1);
  ASSERT_TRUE(t.consistent());
  EXPECT_EQ(t.srgb8.size(), 2u);  // kept 8-bit
  EXPECT_FLOAT_EQ(t.texel(0).x, 1.0f);
  EXPECT_NEAR(t.texel(0).y, 0.2158605f, 1e-5);  // sRGB 128 decoded
  EXPECT_FLOAT_EQ(t.texel(0).z, 0.0f);
  EXPECT_FLOAT_EQ(t.texel(1).z, 1.0f);
  ASSERT_TRUE(s.mesh.has_uvs());
  EXPECT_FLOAT_EQ(s.mesh.uvs[s.mesh.indices[1]].x, 1.0f);
}

TEST(GltfLoader, DecodesExternalBaseColorTextureToLinear) {
  TempDir dir;
  std::vector<unsigned char> png = tiny_png();
  test::write_file(dir.path("tex.png"), png.data(), png.size());
  GltfBuilder b;
  add_textured_material(b, {{"uri", "tex.png"}});
  Scene s = load_scene(b.write_gltf(dir, "textured.gltf"));
  expect_tiny_png_texture(s);
  EXPECT_EQ(s.textures[0].name, "tex.png");
}

TEST(GltfLoader, DecodesTextureEmbeddedInGlb) {
  TempDir dir;
  std::vector<unsigned char> png = tiny_png();
  GltfBuilder b;
  int view = b.add_view(png.data(), png.size());
  add_textured_material(b, {{"bufferView", view}, {"mimeType", "image/png"}});
  expect_tiny_png_texture(load_scene(b.write_glb(dir, "textured.glb")));
}

TEST(GltfLoader, MissingTextureWarnsAndKeepsFactor) {
  TempDir dir;
  GltfBuilder b;
  add_textured_material(b, {{"uri", "nowhere.png"}});
  Scene s = load_scene(b.write_gltf(dir, "missing_tex.gltf"));
  EXPECT_TRUE(s.textures.empty());
  EXPECT_EQ(s.materials[0].base_color_texture, -1);
  bool warned = false;
  for (const auto& w : s.warnings) warned |= w.find("nowhere.png") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(GltfLoader, GlbAndExternalBinMatchInlineGltf) {
  TempDir dir;
  GltfBuilder b;
  b.add_node({{"mesh", b.add_triangle_mesh()}, {"translation", {1, 2, 3}}});
  Scene a = load_scene(b.write_gltf(dir, "inline.gltf"));
  Scene g = load_scene(b.write_glb(dir, "same.glb"));
  Scene e = load_scene(b.write_gltf(dir, "external.gltf", "external.bin"));
  for (const Scene* s : {&g, &e}) {
    ASSERT_EQ(s->mesh.triangle_count(), 1u);
    for (int k = 0; k < 3; ++k) expect_vec(s->mesh.vertex(0, k), a.mesh.vertex(0, k));
  }
}

TEST(GltfLoader, NanPositionsDropTrianglesButKeepNumbering) {
  TempDir dir;
  GltfBuilder b;
  const float nan = std::nanf("");
  int pos = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0, nan, 0, 0, INFINITY, 1, 1});
  b.add_node({{"mesh", b.add_mesh(pos, b.add_u16({0, 1, 2, 0, 3, 2, 4, 1, 2}))}});
  Scene s = load_scene(b.write_gltf(dir, "nan.gltf"));
  ASSERT_EQ(s.mesh.triangle_count(), 3u);
  EXPECT_EQ(s.mesh.valid, (std::vector<uint8_t>{1, 0, 0}));
  bool warned = false;
  for (const auto& w : s.warnings) warned |= w.find("2 triangles with NaN/Inf") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace rs
