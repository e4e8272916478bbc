// Top-down BVH8 construction. Each inner node starts from one build record and splits its
// largest-area child (binned SAH) until it has 8 children or none is worth splitting; this
// is the binary SAH tree collapsed on the fly, as Embree's BVHBuilderBinnedSAH does.
// Subtrees above spawn_threshold become TBB tasks writing into their own Segment; segments
// are concatenated in depth-first order at the end, so the output is the same for any
// thread count.
#include "bvh/builder.h"
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>
#include <algorithm>
#include <memory>
#include <mutex>
#include <string>
#include <vector>
#include "bvh/huge_pages.h"
#include "bvh/node_order.h"
#include "bvh/object_split.h"
#include "bvh/spatial_split.h"
#include "bvh/tri_block.h"
#include "core/error.h"

namespace rs {
namespace {
using namespace bvh_detail;

constexpr size_t spawn_threshold = 4096;  // > 32 so a spawned subtree is never a leaf
// Beyond this many BVH8 levels splits fall back to halving by index, which bounds the
// remaining depth by log2(n) even for adversarial inputs (e.g. exponentially spaced
// triangles that binned SAH would peel off one at a time).
constexpr int sah_depth_limit = 48;
constexpr size_t ref_chunk = 64 * 1024;

/// Node and block storage of one segment.
struct SegmentStore {
  aligned_vector<Bvh8Node> nodes;
  aligned_vector<TriBlock4> blocks;
  size_t bytes() const { return nodes.capacity() * sizeof(Bvh8Node) + blocks.capacity() * sizeof(TriBlock4); }
};

/// Segment storage kept for the next build: fresh memory is expensive to touch (page
/// faults; on virtual machines several ns per byte), so repeated builds reuse it as Embree
/// reuses its allocator blocks. Holds at most store_pool_limit bytes. Thread-safe.
class StorePool {
 public:
  static constexpr size_t store_pool_limit = size_t(256) << 20;
  static StorePool& instance() {
    static StorePool pool;
    return pool;
  }
  SegmentStore get() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return {};
    SegmentStore s = std::move(free_.back());
    free_.pop_back();
    bytes_ -= s.bytes();
    return s;
  }
  void put(SegmentStore&& s) {
    s.nodes.clear();
    s.blocks.clear();
    std::lock_guard<std::mutex> lock(mutex_);
    if (bytes_ + s.bytes() > store_pool_limit) return;
    bytes_ += s.bytes();
    free_.push_back(std::move(s));
  }

 private:
  std::mutex mutex_;
  std::vector<SegmentStore> free_;
  size_t bytes_ = 0;
};

/// Output of one task: nodes and blocks with segment-local references, plus the slots that
/// point at child segments (filled in when segments are concatenated).
struct Segment {
  struct Link {
    uint32_t node;
    int slot;
    std::unique_ptr<Segment> child;
  };
  Segment() : store(StorePool::instance().get()), nodes(store.nodes), blocks(store.blocks) {}
  ~Segment() { StorePool::instance().put(std::move(store)); }
  Segment(const Segment&) = delete;
  Segment& operator=(const Segment&) = delete;

  SegmentStore store;
  aligned_vector<Bvh8Node>& nodes;
  aligned_vector<TriBlock4>& blocks;
  std::vector<Link> links;
  size_t node_offset = 0, block_offset = 0;
};

/// Capacity guess for a segment whose root has n references: it holds at most 8 inlined
/// subtrees of <= spawn_threshold references; about 3.8 references per block and 3.8 blocks
/// per node on real scenes. Unused capacity is never touched, so costs no memory.
void reserve(Segment& s, size_t n) {
  size_t blocks = std::min(n, 8 * spawn_threshold) / 3 + 8;
  s.blocks.reserve(blocks);
  s.nodes.reserve(blocks / 3 + 4);
}

struct Child {
  PrimInfo info;
  Split split;
  bool decided = false;  ///< split and leaf are valid
  bool leaf = false;
  double area = 0.0;     ///< half_area(info.geom), read at every step of filling a node
  static Child of(const PrimInfo& info) {
    Child c;
    c.info = info;
    c.area = half_area(info.geom);
    return c;
  }
};

class Builder {
 public:
  Builder(const TriangleMesh& mesh, const BuildConfig& cfg, PrimRef* buf0, PrimRef* buf1, double root_half_area)
      : mesh_(mesh), cfg_(cfg), bufs_{buf0, buf1}, root_half_area_(root_half_area) {
    cfg_.min_leaf_size = std::clamp(cfg_.min_leaf_size, 1, cfg_.max_leaf_size);
  }

  /// Builds the inner node for c (which the caller decided to split, or the root) into seg.
  NodeRef build_node(Segment& seg, Child c, int depth) {
    const uint32_t idx = uint32_t(seg.nodes.size());
    seg.nodes.push_back(empty_bvh8_node());
    Child ch[8];
    ch[0] = c;
    int n = 1;
    // open the largest-area child until the node is full or nothing is worth splitting
    while (n < 8) {
      int best = -1;
      double best_area = -1.0;
      for (int i = 0; i < n; ++i) {
        if (ch[i].leaf || ch[i].info.size() <= size_t(cfg_.min_leaf_size)) continue;
        if (ch[i].area > best_area) {
          best_area = ch[i].area;
          best = i;
        }
      }
      if (best < 0) break;
      if (cfg_.sah_leaf_when_opening || cfg_.median_split) {
        decide(ch[best], depth);
        if (ch[best].leaf) continue;
      } else if (!open(ch[best], depth)) {
        continue;
      }
      PrimInfo l, r;
      const PrimInfo& parent = ch[best].info;
      if (ch[best].split.kind == SplitKind::spatial)
        partition_spatial(bufs_[parent.buf], parent, ch[best].split, mesh_, l, r);
      else
        partition(bufs_, parent, ch[best].split, l, r);
      spread_free_space(bufs_, parent, l, r);
      ch[best] = Child::of(l);
      ch[n++] = Child::of(r);
    }
    // slots by increasing box area: any-hit kernels visit the hit children from the last
    // slot down, largest first (a large box is the likeliest to hold an occluder). slot[k]
    // is the child in slot k; the children are still created (laid out in memory) in the
    // order of splitting. A stable insertion sort: std::stable_sort allocates a buffer on
    // every call.
    int slot[8];
    double area[8];
    for (int i = 0; i < n; ++i) {
      const double a = ch[i].area;
      int j = i;
      for (; j > 0 && area[j - 1] > a; --j) area[j] = area[j - 1], slot[j] = slot[j - 1];
      area[j] = a;
      slot[j] = i;
    }
    int slot_of[8];
    for (int k = 0; k < n; ++k) slot_of[slot[k]] = k;
    // create the children: leaves now, small subtrees recursively, large ones as tasks
    for (int i = 0; i < n; ++i) {
      decide(ch[i], depth + 1);
      NodeRef ref;
      if (ch[i].leaf) {
        ref = make_leaf(seg, ch[i].info);
      } else if (ch[i].info.size() > spawn_threshold) {
        auto sub = std::make_unique<Segment>();
        Segment* sp = sub.get();
        reserve(*sp, ch[i].info.size());
        seg.links.push_back({idx, slot_of[i], std::move(sub)});
        tasks_.run([this, sp, c = ch[i], depth] { build_node(*sp, c, depth + 1); });
        ref = 0;  // placeholder, set when segments are concatenated
      } else {
        ref = build_node(seg, ch[i], depth + 1);
      }
      set_child(seg.nodes[idx], slot_of[i], ref, ch[i].info.geom.to_bbox());
    }
    compute_child_order(seg.nodes[idx]);
    return make_inner_ref(idx);
  }

  void wait() { tasks_.wait(); }

 private:
  Split find(const PrimInfo& info, int depth) const {
    if (cfg_.median_split) return find_median(info);
    if (depth > sah_depth_limit) return Split{};  // halve by index
    Split s = cfg_.full_sweep_small && info.size() <= size_t(cfg_.sweep_threshold)
                  ? find_sweep(bufs_[info.buf], info)
                  : find_binned(bufs_[info.buf], info, cfg_.max_bins);
    if (!cfg_.spatial_splits || info.cap <= info.end) return s;
    // Stich et al.: try spatial splits only where the object split's children overlap by
    // more than alpha times the root area (or where no object split exists).
    Box4 overlap{_mm_max_ps(s.left_box.lo, s.right_box.lo), _mm_min_ps(s.left_box.hi, s.right_box.hi)};
    if (s.kind != SplitKind::none && half_area(overlap) <= cfg_.spatial_alpha * root_half_area_) return s;
    Split sp = find_spatial(bufs_[info.buf], info, mesh_);
    return sp.sah < s.sah ? sp : s;
  }

  /// Embree's rule for filling a node: a child that is neither a one-block leaf nor
  /// unsplittable is split inline, without the SAH leaf test (that test runs when a child
  /// becomes a node of its own): a split into free slots of a node that is visited anyway
  /// costs no extra node visit, which the binary SAH cannot see. Returns false for a leaf.
  bool open(Child& c, int depth) const {
    if (c.decided) return !c.leaf;
    const size_t n = c.info.size();
    if (n <= 4 && n <= size_t(cfg_.max_leaf_size)) {
      c.decided = c.leaf = true;
      return false;
    }
    c.split = find(c.info, depth);
    // unsplittable (coincident centroids) and small enough: a leaf, as decide() would make it
    if (n <= size_t(cfg_.max_leaf_size) && c.split.sah == std::numeric_limits<double>::infinity()) {
      c.decided = c.leaf = true;
      return false;
    }
    return true;
  }

  /// Leaf if small enough and the SAH says a split does not pay (Embree's rule).
  void decide(Child& c, int depth) const {
    if (c.decided) return;
    c.decided = true;
    const size_t n = c.info.size();
    // One block: splitting costs c_trav * A + c_int * (A_l + A_r) >= c_int * A, so with
    // c_trav >= c_int no split can win and the (per-leaf, hence frequent) search is skipped.
    const bool one_block_leaf = n <= 4 && n <= size_t(cfg_.max_leaf_size) && !cfg_.median_split &&
                                cfg_.traversal_cost >= cfg_.intersection_cost;
    if (n <= size_t(cfg_.min_leaf_size) || one_block_leaf) {
      c.leaf = true;
      return;
    }
    c.split = find(c.info, depth);
    if (n > size_t(cfg_.max_leaf_size)) return;
    if (cfg_.median_split || c.split.sah == std::numeric_limits<double>::infinity()) {
      c.leaf = true;
      return;
    }
    double a = half_area(c.info.geom);
    double leaf_sah = cfg_.intersection_cost * a * sah_blocks(n);
    double split_sah = cfg_.traversal_cost * a + cfg_.intersection_cost * c.split.sah;
    c.leaf = leaf_sah <= split_sah;
  }

  NodeRef make_leaf(Segment& seg, const PrimInfo& info) const {
    // Spatial splits can bring two parts of one triangle into the same leaf: store it once.
    uint32_t prims[32];
    size_t n = 0;
    for (size_t i = info.begin; i < info.end; ++i) {
      const uint32_t p = bufs_[info.buf][i].prim();
      if (!cfg_.spatial_splits || std::find(prims, prims + n, p) == prims + n) prims[n++] = p;
    }
    const size_t nb = (n + 3) / 4, first = seg.blocks.size();
    seg.blocks.resize(first + nb);
    for (size_t k = 0; k < nb; ++k) {
      TriBlock4& b = seg.blocks[first + k];
      const int count = int(std::min<size_t>(4, n - 4 * k));
      Vec3 v[4][3];
      for (int j = 0; j < 4; ++j) {
        b.prim[j] = j < count ? prims[4 * k + j] : invalid_prim;
        if (j < count)
          for (int c = 0; c < 3; ++c) v[j][c] = mesh_.vertex(b.prim[j], c);
      }
      write_block(b, v, count, cfg_.triangle_test);
    }
    return make_leaf_ref(uint32_t(first), uint32_t(nb));
  }

  const TriangleMesh& mesh_;
  BuildConfig cfg_;
  PrimRef* bufs_[2];
  double root_half_area_;
  tbb::task_group tasks_;
};

bool usable(const TriangleMesh& m, size_t t) {
  if (t < m.valid.size() && !m.valid[t]) return false;
  return is_finite(m.vertex(t, 0)) && is_finite(m.vertex(t, 1)) && is_finite(m.vertex(t, 2));
}

/// One reference per usable triangle, in triangle order (chunked count + prefix + fill).
PrimInfo make_prim_refs(const TriangleMesh& mesh, PrimRef* prims) {
  const size_t ntri = mesh.indices.size() / 3, chunks = (ntri + ref_chunk - 1) / ref_chunk;
  std::vector<size_t> count(chunks), offset(chunks);
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    size_t k = 0;
    for (size_t t = c * ref_chunk, e = std::min(ntri, t + ref_chunk); t < e; ++t) k += usable(mesh, t);
    count[c] = k;
  });
  size_t total = 0;
  for (size_t c = 0; c < chunks; ++c) offset[c] = total, total += count[c];
  std::vector<PrimInfo> info(chunks);
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    size_t o = offset[c];
    for (size_t t = c * ref_chunk, e = std::min(ntri, t + ref_chunk); t < e; ++t) {
      if (!usable(mesh, t)) continue;
      Box4 b;
      for (int k = 0; k < 3; ++k) {
        Vec3 v = mesh.vertex(t, k);
        b.extend(_mm_setr_ps(v.x, v.y, v.z, 0.0f));
      }
      prims[o] = make_prim_ref(b, uint32_t(t));
      info[c].add(prims[o++]);
    }
  });
  PrimInfo all;
  for (const PrimInfo& i : info) all.merge(i);
  all.begin = 0;
  all.end = total;
  return all;
}

void collect(Segment* s, std::vector<Segment*>& out, size_t& nodes, size_t& blocks) {
  s->node_offset = nodes;
  s->block_offset = blocks;
  nodes += s->nodes.size();
  blocks += s->blocks.size();
  out.push_back(s);
  for (auto& l : s->links) collect(l.child.get(), out, nodes, blocks);
}

/// Concatenates the segments depth-first, each copied to its place with its references
/// rebased, in parallel: the copy is the first touch of the output's pages (fresh memory,
/// page faults and zeroing by the kernel), which serially took 4-11 % of a 2-thread build.
void assemble(Segment& root, Bvh8& bvh) {
  std::vector<Segment*> segs;
  size_t nodes = 0, blocks = 0;
  collect(&root, segs, nodes, blocks);
  bvh.nodes.resize(nodes);  // unwritten (uninit_aligned_vector); large arrays get huge pages (core/aligned.h)
  bvh.blocks.resize(blocks);
  tbb::parallel_for(size_t(0), segs.size(), [&](size_t si) {
    const Segment& s = *segs[si];
    Bvh8Node* out = bvh.nodes.data() + s.node_offset;
    for (size_t i = 0; i < s.nodes.size(); ++i) {
      out[i] = s.nodes[i];
      for (NodeRef& r : out[i].child) {
        if (r == bvh8_empty) continue;
        r = is_leaf(r) ? make_leaf_ref(uint32_t(leaf_first_block(r) + s.block_offset), leaf_block_count(r))
                       : make_inner_ref(uint32_t(node_index(r) + s.node_offset));
      }
    }
    for (const auto& l : s.links) out[l.node].child[l.slot] = make_inner_ref(uint32_t(l.child->node_offset));
    std::copy(s.blocks.begin(), s.blocks.end(), bvh.blocks.begin() + ptrdiff_t(s.block_offset));
  });
}

}  // namespace

Bvh8 build_bvh8(const TriangleMesh& mesh, const BuildConfig& cfg) {
  if (cfg.max_leaf_size < 1 || cfg.max_leaf_size > 32)
    throw InputError("bvh build: max_leaf_size must be in 1..32, got " + std::to_string(cfg.max_leaf_size));
  if (cfg.max_bins < 2 || cfg.max_bins > 32)
    throw InputError("bvh build: max_bins must be in 2..32, got " + std::to_string(cfg.max_bins));
  if (!(cfg.traversal_cost >= 0) || !(cfg.intersection_cost > 0))
    throw InputError("bvh build: traversal_cost must be >= 0 and intersection_cost > 0");
  RS_CHECK(mesh.indices.size() % 3 == 0, "index count not a multiple of 3");
  for (uint32_t i : mesh.indices) RS_CHECK(i < mesh.positions.size(), "vertex index out of range");

  const size_t ntri = mesh.indices.size() / 3;
  // Spatial splits write the references they add into free space after each range.
  const size_t capacity = cfg.spatial_splits ? ntri + size_t(double(ntri) * std::max(0.0f, cfg.spatial_max_growth - 1.0f)) : ntri;
  HugeArray<PrimRef> prims(capacity), other(capacity);
  PrimInfo root = make_prim_refs(mesh, prims.get());
  root.cap = cfg.spatial_splits ? capacity : root.end;

  Bvh8 bvh;
  bvh.bounds = root.geom.to_bbox();
  bvh.triangle_test = cfg.triangle_test;
  for (int a = 0; a < 3; ++a) bvh.reach = std::max({bvh.reach, std::fabs(bvh.bounds.lo[a]), std::fabs(bvh.bounds.hi[a])});
  if (root.size() == 0) {
    bvh.nodes.push_back(empty_bvh8_node());
    return bvh;
  }
  Segment top;
  reserve(top, root.size());
  Builder builder(mesh, cfg, prims.get(), other.get(), half_area(root.geom));
  builder.build_node(top, Child::of(root), 0);
  builder.wait();
  assemble(top, bvh);
  return bvh;
}

}  // namespace rs
