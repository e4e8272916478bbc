#include <cmath>
#include <sstream>
#include <vector>
#include "cli/commands.h"
#include "core/error.h"

namespace rs::cli {

void parse_resolution(const std::string& s, int& w, int& h) {
  size_t x = s.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    size_t used_w = 0, used_h = 0;
    long pw = std::stol(s.substr(0, x), &used_w), ph = std::stol(s.substr(x + 1), &used_h);
    if (used_w != x || used_h != s.size() - x - 1 || pw < 1 || ph < 1 || pw > 16384 || ph > 16384)
      throw std::invalid_argument("");
    w = int(pw);
    h = int(ph);
  } catch (const std::exception&) {
    throw InputError("--res '" + s + "': expected WxH with W and H in 1..16384, e.g. 1280x720");
  }
}

static std::vector<double> parse_numbers(const std::string& s, const std::string& flag) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      double d = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(d)) throw std::invalid_argument("");
      v.push_back(d);
    } catch (const std::exception&) {
      throw InputError(flag + " '" + s + "': '" + item + "' is not a finite number");
    }
  }
  return v;
}

Camera parse_camera(const std::string& s) {
  std::vector<double> v = parse_numbers(s, "--camera");
  if (v.size() != 10)
    throw InputError("--camera: expected 10 numbers eye_x,eye_y,eye_z,target_x,target_y,target_z,up_x,up_y,up_z,vfov_deg, got " +
                     std::to_string(v.size()));
  Camera c;
  c.eye = {float(v[0]), float(v[1]), float(v[2])};
  c.target = {float(v[3]), float(v[4]), float(v[5])};
  c.up = {float(v[6]), float(v[7]), float(v[8])};
  c.vfov_deg = float(v[9]);
  Vec3 fwd = c.target - c.eye;
  if (length(fwd) <= 0.0f) throw InputError("--camera: eye and target coincide");
  if (length(cross(fwd, c.up)) <= 0.0f) throw InputError("--camera: up is zero or parallel to the view direction");
  if (!(c.vfov_deg > 0.0f && c.vfov_deg < 180.0f)) throw InputError("--camera: vfov_deg must be in (0, 180)");
  return c;
}

Vec3 parse_sky(const std::string& s) {
  const std::vector<double> v = parse_numbers(s, "--sky");
  if (v.size() != 3 || v[0] < 0 || v[1] < 0 || v[2] < 0 || v[0] > 1e30 || v[1] > 1e30 || v[2] > 1e30)
    throw InputError("--sky '" + s + "': expected three non-negative numbers R,G,B");
  return {float(v[0]), float(v[1]), float(v[2])};
}

void add_triangle_option(CLI::App* c, std::string& value) {
  c->add_option("--triangle", value,
                "Ray/triangle test: watertight (Woop et al. 2013, no ray slips through shared edges) | moller "
                "(Moller-Trumbore on precomputed edges, Embree's default; fewer operations, not watertight)")
      ->check(CLI::IsMember({"watertight", "moller"}))
      ->capture_default_str();
}

TriangleTest parse_triangle_test(const std::string& name) {
  if (name == "moller") return TriangleTest::moller;
  if (name == "watertight") return TriangleTest::watertight;
  throw InputError("--triangle " + name + ": expected watertight or moller");
}

void add_bvh_option(CLI::App* c, std::string& value) {
  c->add_option("--bvh", value,
                "BVH build: object (binned SAH object splits, as Embree's default quality) | spatial (SAH with spatial splits, "
                "SBVH, as Embree's high quality: up to 1.5x the references and a slower build, fewer node visits "
                "where large or long triangles overlap other boxes)")
      ->check(CLI::IsMember({"object", "spatial"}))
      ->capture_default_str();
}

BuildConfig build_config(const std::string& triangle, const std::string& bvh) {
  BuildConfig b;
  b.triangle_test = parse_triangle_test(triangle);
  if (bvh != "object" && bvh != "spatial") throw InputError("--bvh " + bvh + ": expected object or spatial");
  b.spatial_splits = bvh == "spatial";
  return b;
}

}  // namespace rs::cli
