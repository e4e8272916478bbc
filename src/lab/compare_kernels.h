// compare-kernels: every kernel on every ray file of a capture (or given ray files), timed,
// counted and checked against the first kernel (and the capture's recorded results).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "bvh/bvh8.h"
#include "core/ray.h"
#include "traverse/traverse.h"

namespace rs::lab {

/// Whether hit b agrees with a: both miss, or the same triangle at the same t (within 1e-6
/// relative: the kernels share their arithmetic), or an equal-t tie between two triangles.
bool hits_agree(const Hit& a, const Hit& b);

/// One ray file to compare on.
struct RayFileSpec {
  std::string name;      ///< "camera", "bounce1", "shadow2", or the file's stem
  std::string rays;      ///< .rays path
  std::string results;   ///< recorded .hits / .occl, "" if none
  bool occluded = false; ///< any-hit query
};

struct CompareRow {
  std::string file;
  bool occluded = false;
  std::string kernel;
  uint64_t rays = 0;
  double seconds = 0, mrays = 0, ratio = 0;  ///< ratio: this kernel's Mrays/s over the first kernel's
  double nodes = 0, boxes = 0, leaves = 0, tris = 0, pushes = 0, pops = 0;  ///< means per ray
  uint64_t disagreements = 0;          ///< rays whose result differs from the first kernel's
  int64_t recorded_disagreements = -1; ///< against the file's recorded results (-1: none given)
};

/// Runs the comparison. kernels: the first is the reference (normally single).
std::vector<CompareRow> compare_kernels(const Bvh8& bvh, const std::vector<RayFileSpec>& files,
                                        const std::vector<Kernel>& kernels, int repeat);

void print_table(const std::vector<CompareRow>& rows, std::FILE* out);
nlohmann::json rows_json(const std::vector<CompareRow>& rows);
std::string rows_csv(const std::vector<CompareRow>& rows);
/// Bar chart of Mrays/s: one group per file, one bar per kernel, with a legend.
void plot_rows(const std::string& png_path, const std::vector<CompareRow>& rows);

}  // namespace rs::lab
