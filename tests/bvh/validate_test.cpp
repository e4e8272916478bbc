#include "bvh/validate.h"
#include <gtest/gtest.h>
#include "bvh/builder.h"
#include "bvh/test_meshes.h"

namespace rs {
namespace {

struct Fixture {
  TriangleMesh mesh = test::random_soup(2000, 21);
  Bvh8 bvh = build_bvh8(mesh);
};

int first_slot(const Bvh8Node& n, bool want_leaf) {
  for (int i = 0; i < 8; ++i)
    if (n.child[i] != bvh8_empty && is_leaf(n.child[i]) == want_leaf) return i;
  return -1;
}

TEST(Bvh8Validate, AcceptsBuiltTree) {
  Fixture f;
  EXPECT_EQ(validate(f.bvh, f.mesh), "");
}

TEST(Bvh8Validate, DetectsShrunkChildBox) {
  Fixture f;
  f.bvh.nodes[0].hi_x[0] = f.bvh.nodes[0].lo_x[0];
  EXPECT_NE(validate(f.bvh, f.mesh), "");
}

TEST(Bvh8Validate, DetectsLeafBoxMissingVertex) {
  Fixture f;
  for (Bvh8Node& n : f.bvh.nodes) {
    int s = first_slot(n, true);
    if (s < 0) continue;
    n.lo_y[s] = 0.5f * (n.lo_y[s] + n.hi_y[s]);
    break;
  }
  EXPECT_NE(validate(f.bvh, f.mesh).find("vertices"), std::string::npos);
}

TEST(Bvh8Validate, DetectsMissingAndDuplicatedTriangle) {
  Fixture f;
  f.bvh.blocks[1].prim[0] = f.bvh.blocks[0].prim[0];
  EXPECT_NE(validate(f.bvh, f.mesh), "");
  Fixture g;
  g.bvh.blocks[0].prim[0] = invalid_prim;  // and its data zero, as an unused slot's
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) g.bvh.blocks[0].p[k][a][0] = 0.0f;
  for (int a = 0; a < 3; ++a) g.bvh.blocks[0].n[a][0] = 0.0f;
  EXPECT_NE(validate(g.bvh, g.mesh).find("not referenced"), std::string::npos);
}

TEST(Bvh8Validate, DetectsBrokenOrder) {
  Fixture f;
  f.bvh.nodes[0].order[3] = 0;
  EXPECT_NE(validate(f.bvh, f.mesh).find("permutation"), std::string::npos);
}

TEST(Bvh8Validate, DetectsEmptyInnerNodeAndBadEmptySlot) {
  Fixture f;
  int s = first_slot(f.bvh.nodes[0], false);
  ASSERT_GE(s, 0);
  Bvh8Node& c = f.bvh.nodes[node_index(f.bvh.nodes[0].child[s])];
  for (NodeRef& r : c.child) r = bvh8_empty;
  EXPECT_NE(validate(f.bvh, f.mesh), "");
  Fixture h;
  h.mesh = test::random_soup(3, 1);
  h.bvh = build_bvh8(h.mesh);
  h.bvh.nodes[0].lo_x[7] = 0.0f;
  EXPECT_NE(validate(h.bvh, h.mesh).find("empty slot"), std::string::npos);
}

TEST(Bvh8Validate, DetectsInvalidTriangleInLeaf) {
  Fixture f;
  f.mesh.valid[f.bvh.blocks[0].prim[0]] = 0;
  EXPECT_NE(validate(f.bvh, f.mesh).find("not valid"), std::string::npos);
}

TEST(Bvh8Validate, DetectsWrongBlockData) {
  for (TriangleTest test : {TriangleTest::watertight, TriangleTest::moller}) {
    Fixture f;
    BuildConfig cfg;
    cfg.triangle_test = test;
    f.bvh = build_bvh8(f.mesh, cfg);
    EXPECT_EQ(validate(f.bvh, f.mesh), "");
    for (float* field : {&f.bvh.blocks[0].p[1][0][0], &f.bvh.blocks[0].n[2][0]}) {
      const float keep = *field;
      *field += 1.0f;
      EXPECT_NE(validate(f.bvh, f.mesh).find("block data differ"), std::string::npos);
      *field = keep;
    }
    // the other test's layout for the same triangles is not what this BVH says it holds
    f.bvh.triangle_test = test == TriangleTest::watertight ? TriangleTest::moller : TriangleTest::watertight;
    EXPECT_NE(validate(f.bvh, f.mesh), "");
  }
}

TEST(Bvh8Validate, DetectsDataInUnusedSlot) {
  Fixture f;
  // a block with an unused slot (2000 triangles in blocks of up to 4 leave some)
  size_t k = 0;
  while (k < f.bvh.blocks.size() && f.bvh.blocks[k].prim[3] != invalid_prim) ++k;
  ASSERT_LT(k, f.bvh.blocks.size());
  EXPECT_EQ(validate(f.bvh, f.mesh), "");
  f.bvh.blocks[k].n[0][3] = 1.0f;
  EXPECT_NE(validate(f.bvh, f.mesh).find("unused slot"), std::string::npos);
  f.bvh.blocks[k].n[0][3] = -0.0f;  // bitwise zero only
  EXPECT_NE(validate(f.bvh, f.mesh).find("unused slot"), std::string::npos);
}

}  // namespace
}  // namespace rs
