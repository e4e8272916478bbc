// Bad scene files: each must give one InputError line naming the file, never a crash or hang.
// The tests write every hostile file themselves.
#include <gtest/gtest.h>
#include <cmath>
#include <sys/stat.h>
#include "scene/io/gltf_loader.h"
#include "scene/io/obj_loader.h"
#include "scenes/load_scene.h"
#include "scene_test_util.h"

namespace rs {
namespace {

using test::expect_input_error;
using test::GltfBuilder;
using test::json;
using test::TempDir;
using test::write_file;

/// A valid one-triangle document to break in one place.
GltfBuilder triangle_doc() {
  GltfBuilder b;
  b.add_node({{"mesh", b.add_triangle_mesh()}});
  return b;
}

void expect_gltf_error(GltfBuilder& b, const TempDir& dir, const std::string& name, const std::string& fragment = "") {
  std::string path = b.write_gltf(dir, name);
  expect_input_error([&] { load_scene(path); }, path, fragment);
}

TEST(HostileInput, MissingFileAndDirectory) {
  TempDir dir;
  for (const char* name : {"absent.gltf", "absent.glb", "absent.obj"})
    expect_input_error([&] { load_scene(dir.path(name)); }, name, "no such file");
  expect_input_error([&] { load_gltf(dir.path("absent.gltf")); }, "absent.gltf");
  expect_input_error([&] { load_obj(dir.path("absent.obj")); }, "absent.obj");
  std::filesystem::create_directories(dir.path("folder.gltf"));
  expect_input_error([&] { load_gltf(dir.path("folder.gltf")); }, "folder.gltf", "directory");
  expect_input_error([&] { load_obj(dir.path("folder.gltf")); }, "folder.gltf", "directory");
}

TEST(HostileInput, FifosAreRefusedNotRead) {
  TempDir dir;
  for (const char* name : {"pipe.gltf", "pipe.glb", "pipe.obj", "pipe.mtl", "pipe.png"})
    ASSERT_EQ(::mkfifo(dir.path(name).c_str(), 0600), 0) << name;
  for (const char* name : {"pipe.gltf", "pipe.glb", "pipe.obj"})
    expect_input_error([&] { load_scene(dir.path(name)); }, name, "regular file");
  write_file(dir.path("fifo_mtl.obj"), "mtllib pipe.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_input_error([&] { load_scene(dir.path("fifo_mtl.obj")); }, "fifo_mtl.obj", "pipe.mtl");
  write_file(dir.path("t.mtl"), "newmtl t\nmap_Kd pipe.png\n");
  write_file(dir.path("fifo_tex.obj"), "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl t\nf 1 2 3\n");
  Scene s = load_scene(dir.path("fifo_tex.obj"));  // a texture problem only warns
  EXPECT_EQ(s.materials[0].base_color_texture, -1);
}

TEST(HostileInput, UnknownExtension) {
  TempDir dir;
  write_file(dir.path("scene.ply"), "ply\n");
  expect_input_error([&] { load_scene(dir.path("scene.ply")); }, "scene.ply", "extension");
}

TEST(HostileInput, EmptyAndGarbageFiles) {
  TempDir dir;
  for (const char* name : {"empty.gltf", "empty.glb", "empty.obj"}) {
    write_file(dir.path(name), "");
    expect_input_error([&] { load_scene(dir.path(name)); }, name);
  }
  std::string junk;
  for (int i = 0; i < 4096; ++i) junk += char((i * 7919 + 13) % 256);
  for (const char* name : {"junk.gltf", "junk.glb", "junk.obj"}) {
    write_file(dir.path(name), junk);
    expect_input_error([&] { load_scene(dir.path(name)); }, name);
  }
}

TEST(HostileInput, JsonSyntaxErrors) {
  TempDir dir;
  write_file(dir.path("syntax.gltf"), "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ {]");
  expect_input_error([&] { load_scene(dir.path("syntax.gltf")); }, "syntax.gltf");
  write_file(dir.path("array.gltf"), "[1, 2, 3]");
  expect_input_error([&] { load_scene(dir.path("array.gltf")); }, "array.gltf");
  write_file(dir.path("noversion.gltf"), "{\"nodes\": []}");
  expect_input_error([&] { load_scene(dir.path("noversion.gltf")); }, "noversion.gltf");
  write_file(dir.path("deep.gltf"), "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(100000, '[') +
                                        std::string(100000, ']') + "}");
  try {
    load_scene(dir.path("deep.gltf"));  // valid JSON, but no geometry
    ADD_FAILURE() << "deep.gltf loaded";
  } catch (const InputError&) {
  }
}

TEST(HostileInput, TruncatedGlb) {
  TempDir dir;
  std::vector<unsigned char> glb = triangle_doc().glb_bytes();
  for (size_t cut : {size_t(0), size_t(3), size_t(12), size_t(19), size_t(20), size_t(40), glb.size() - 30,
                     glb.size() - 4, glb.size() - 1}) {
    std::string path = dir.path(test::numbered("cut", cut, ".glb"));
    write_file(path, glb.data(), cut);
    expect_input_error([&] { load_scene(path); }, path);
  }
}

TEST(HostileInput, AccessorIndexOutOfRange) {
  TempDir dir;
  GltfBuilder b = triangle_doc();
  b.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7;
  expect_gltf_error(b, dir, "acc_index.gltf", "accessor 7 out of range");
}

TEST(HostileInput, AccessorExceedsBufferView) {
  TempDir dir;
  GltfBuilder b = triangle_doc();
  b.doc["accessors"][0]["count"] = 4;  // 4 VEC3 = 48 bytes in a 36-byte view
  expect_gltf_error(b, dir, "acc_count.gltf", "exceeds bufferView");
  b = triangle_doc();
  b.doc["accessors"][0]["byteOffset"] = 8;
  expect_gltf_error(b, dir, "acc_offset.gltf", "exceeds bufferView");
}

TEST(HostileInput, HugeDeclaredCountsFailBeforeAllocating) {
  TempDir dir;
  for (uint64_t count : {uint64_t(1) << 31, uint64_t(1) << 40, (uint64_t(1) << 62) + 1}) {
    GltfBuilder b = triangle_doc();
    b.doc["accessors"][0]["count"] = count;
    expect_gltf_error(b, dir, test::numbered("huge", count, ".gltf"));
    b = triangle_doc();
    b.doc["accessors"][1]["count"] = count;  // the indices
    expect_gltf_error(b, dir, test::numbered("hugeidx", count, ".gltf"));
  }
  GltfBuilder b = triangle_doc();
  b.doc["bufferViews"][0]["byteStride"] = 252;
  b.doc["accessors"][0]["count"] = uint64_t(1) << 31;
  expect_gltf_error(b, dir, "hugestride.gltf");
}

TEST(HostileInput, BufferViewAndBufferOutOfRange) {
  TempDir dir;
  GltfBuilder b = triangle_doc();
  b.doc["accessors"][0]["bufferView"] = 9;
  expect_gltf_error(b, dir, "view_index.gltf");
  b = triangle_doc();
  b.doc["bufferViews"][0]["buffer"] = 3;
  expect_gltf_error(b, dir, "buffer_index.gltf");
  b = triangle_doc();
  b.doc["bufferViews"][0]["byteLength"] = 4096;
  expect_gltf_error(b, dir, "view_length.gltf");
  b = triangle_doc();
  b.doc["bufferViews"][0]["byteOffset"] = uint64_t(1) << 40;
  expect_gltf_error(b, dir, "view_offset.gltf");
  b = triangle_doc();
  b.doc["bufferViews"][1]["byteLength"] = 4096;  // the index view, which tinygltf also touches
  std::string glb = b.write_glb(dir, "view_length.glb");
  expect_input_error([&] { load_scene(glb); }, glb);
}

TEST(HostileInput, IndexNotLessThanVertexCount) {
  TempDir dir;
  GltfBuilder b;
  b.add_node({{"mesh", b.add_mesh(b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}), b.add_u16({0, 1, 3}))}});
  expect_gltf_error(b, dir, "bad_index.gltf", "index 3");
}

TEST(HostileInput, WrongAccessorTypes) {
  TempDir dir;
  GltfBuilder b = triangle_doc();
  b.doc["accessors"][0]["type"] = "VEC2";
  expect_gltf_error(b, dir, "pos_vec2.gltf");
  b = triangle_doc();
  b.doc["accessors"][1]["componentType"] = 5126;  // float indices
  expect_gltf_error(b, dir, "float_indices.gltf");
  b = triangle_doc();
  b.doc["accessors"][0]["sparse"] = {{"count", 1},
                                     {"indices", {{"bufferView", 1}, {"componentType", 5123}}},
                                     {"values", {{"bufferView", 0}}}};
  expect_gltf_error(b, dir, "sparse.gltf", "sparse");
}

TEST(HostileInput, MissingBinIsAnError) {
  TempDir dir;
  GltfBuilder b = triangle_doc();
  std::string path = b.write_gltf(dir, "nobin.gltf", "nobin.bin");
  std::filesystem::remove(dir.path("nobin.bin"));
  expect_input_error([&] { load_scene(path); }, path);
}

TEST(HostileInput, ShortBinIsAnError) {
  TempDir dir;
  GltfBuilder b = triangle_doc();
  std::string path = b.write_gltf(dir, "shortbin.gltf", "shortbin.bin");
  write_file(dir.path("shortbin.bin"), b.bin.data(), 10);
  expect_input_error([&] { load_scene(path); }, path);
}

TEST(HostileInput, AllNonFiniteOrEmptySceneThrows) {
  TempDir dir;
  GltfBuilder b;
  const float nan = std::nanf("");
  b.add_node({{"mesh", b.add_mesh(b.add_floats({nan, 0, 0, 1, 0, 0, 0, 1, INFINITY}))}});
  expect_gltf_error(b, dir, "allnan.gltf", "empty scene");
  GltfBuilder e;
  expect_gltf_error(e, dir, "nothing.gltf", "empty scene");
  GltfBuilder lines;
  lines.add_node({{"mesh", lines.add_mesh(lines.add_floats({0, 0, 0, 1, 0, 0}), -1, 1)}});
  expect_gltf_error(lines, dir, "lines.gltf", "empty scene");
  write_file(dir.path("novertex.obj"), "# nothing\no empty\n");
  expect_input_error([&] { load_scene(dir.path("novertex.obj")); }, "novertex.obj", "empty scene");
}

TEST(HostileInput, UnknownPrimitiveMode) {
  TempDir dir;
  GltfBuilder b = triangle_doc();
  b.doc["meshes"][0]["primitives"][0]["mode"] = 9;
  expect_gltf_error(b, dir, "mode9.gltf");
}

TEST(HostileInput, RecursiveNodeGraphs) {
  TempDir dir;
  GltfBuilder self = triangle_doc();
  self.doc["nodes"][0]["children"] = {0};
  expect_gltf_error(self, dir, "self.gltf", "recursive");
  GltfBuilder cycle = triangle_doc();
  cycle.add_node({{"children", {0}}}, false);
  cycle.doc["nodes"][0]["children"] = {1};
  expect_gltf_error(cycle, dir, "cycle.gltf", "recursive");
}

TEST(HostileInput, ExponentialNodeDagFailsFast) {
  TempDir dir;
  GltfBuilder b;
  // 40 levels, each node listing the next one twice: 2^40 paths, no cycle.
  int mesh = b.add_triangle_mesh();
  b.doc["nodes"] = json::array();
  for (int i = 0; i < 40; ++i) b.doc["nodes"].push_back({{"mesh", mesh}, {"children", {i + 1, i + 1}}});
  b.doc["nodes"].push_back({{"mesh", mesh}});
  b.doc["scenes"][0]["nodes"] = {0};
  expect_gltf_error(b, dir, "dag.gltf", "too large");
}

TEST(HostileInput, OutOfRangeNodeMeshMaterialCameraTexture) {
  TempDir dir;
  GltfBuilder b = triangle_doc();
  b.doc["scenes"][0]["nodes"] = {5};
  expect_gltf_error(b, dir, "root.gltf", "node 5");
  b = triangle_doc();
  b.doc["nodes"][0]["children"] = {-2};
  expect_gltf_error(b, dir, "child.gltf");
  b = triangle_doc();
  b.doc["nodes"][0]["mesh"] = 4;
  expect_gltf_error(b, dir, "mesh.gltf", "mesh 4");
  b = triangle_doc();
  b.doc["meshes"][0]["primitives"][0]["material"] = 2;
  expect_gltf_error(b, dir, "material.gltf", "material 2");
  b = triangle_doc();
  b.doc["nodes"][0]["camera"] = 0;
  expect_gltf_error(b, dir, "camera.gltf", "camera 0");
  b = triangle_doc();
  b.doc["scene"] = 3;
  expect_gltf_error(b, dir, "scene.gltf", "scene 3");
  b = triangle_doc();
  b.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 3}}}}}});
  expect_gltf_error(b, dir, "texture.gltf", "texture 3");
  b = triangle_doc();
  b.doc["nodes"][0]["matrix"] = {1, 0, 0};
  expect_gltf_error(b, dir, "matrix.gltf", "matrix");
}

TEST(HostileInput, ImageBufferViewOutOfRange) {
  TempDir dir;
  GltfBuilder b = triangle_doc();
  b.doc["images"] = {{{"bufferView", 0}, {"mimeType", "image/png"}}};
  b.doc["bufferViews"][0]["byteLength"] = 1 << 20;
  std::string glb = b.write_glb(dir, "image_view.glb");
  expect_input_error([&] { load_scene(glb); }, glb);
}

TEST(HostileInput, UndecodableEmbeddedImageOnlyWarns) {
  TempDir dir;
  GltfBuilder b = triangle_doc();
  const char junk[] = "definitely not a png";
  int view = b.add_view(junk, sizeof junk);
  b.doc["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}};
  b.doc["textures"] = {{{"source", 0}}};
  b.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
  b.doc["meshes"][0]["primitives"][0]["material"] = 0;
  Scene s = load_scene(b.write_glb(dir, "junk_image.glb"));
  EXPECT_EQ(s.materials[0].base_color_texture, -1);
  EXPECT_FALSE(s.warnings.empty());
}

TEST(HostileInput, ObjIndicesOutOfRange) {
  TempDir dir;
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nvt 0 0\n";
  const std::pair<const char*, std::string> cases[] = {
      {"tri.obj", v + "f 1 2 5\n"},      {"neg.obj", v + "f -1 -2 -9\n"},       {"quad.obj", v + "f 1 2 3 9\n"},
      {"poly.obj", v + "f 1 2 3 4 7\n"}, {"normal.obj", v + "f 1//1 2//2 3//1\n"}, {"uv.obj", v + "f 1/3 2/1 3/1\n"},
  };
  for (const auto& [name, text] : cases) {
    write_file(dir.path(name), text);
    expect_input_error([&] { load_scene(dir.path(name)); }, name);
  }
}

TEST(HostileInput, ObjFaceWithAbsurdCornerCountFailsFast) {
  TempDir dir;
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
  for (int i = 0; i < 200000; ++i) text += " 1";
  write_file(dir.path("bigface.obj"), text + "\n");
  expect_input_error([&] { load_scene(dir.path("bigface.obj")); }, "bigface.obj", "corners");
}

// tinyobjloader converts the joint ids of its `vw` skin-weight lines with int(j) unchecked (the
// fuzzer's find: undefined behaviour for 1E777777777); raystream refuses such lines, also where a
// lone CR ends the line before them, and keeps reading well-formed ones (it ignores the weights).
TEST(HostileInput, ObjSkinWeightJointOutOfRange) {
  TempDir dir;
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::pair<const char*, std::string> bad[] = {
      {"huge.obj", tri + "vw 0 1E777777777 1\n"},
      {"big.obj", tri + "vw 0 0 0.5 3000000000 0.5\n"},
      {"nan.obj", tri + "vw 0 nan 1\n"},
      {"cr.obj", "v 0 0 0\rvw 1 1e300 1\rv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
  };
  for (const auto& [name, text] : bad) {
    write_file(dir.path(name), text);
    expect_input_error([&] { load_scene(dir.path(name)); }, name, "vw");
  }
  write_file(dir.path("ok.obj"), tri + "vw 0 0 0.25 1 0.75\n");
  EXPECT_EQ(load_scene(dir.path("ok.obj")).mesh.triangle_count(), 1u);
  // CRLF ends one line, not two: the error names line 4
  write_file(dir.path("crlf.obj"), "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nvw 0 -5 1\r\n");
  expect_input_error([&] { load_scene(dir.path("crlf.obj")); }, "crlf.obj", "line 4");
}

TEST(HostileInput, ObjNonFiniteVerticesAreDropped) {
  TempDir dir;
  write_file(dir.path("inf.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1e999 0 0\nf 1 2 3\nf 1 4 3\n");
  Scene s = load_scene(dir.path("inf.obj"));
  ASSERT_EQ(s.mesh.triangle_count(), 2u);  // the dropped triangle keeps its number
  EXPECT_EQ(s.mesh.valid, (std::vector<uint8_t>{1, 0}));
  bool warned = false;
  for (const auto& w : s.warnings) warned |= w.find("1 triangles with NaN/Inf") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace rs
