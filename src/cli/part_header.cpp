#include "cli/part_header.h"
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>
#include "core/error.h"

namespace rs::cli {

void Fnv1a::add(const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
}

std::string Fnv1a::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

void add_file(Fnv1a& f, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> buf(size_t(1) << 20);
  while (in) {
    in.read(buf.data(), std::streamsize(buf.size()));
    f.add(buf.data(), size_t(in.gcount()));
  }
}

}  // namespace

std::string frame_hash(const std::string& scene_spec, const std::string& camera, const RenderSettings& s,
                       TriangleTest triangle) {
  Fnv1a f;
  if (scene_spec.rfind("builtin:", 0) == 0)
    f.add(scene_spec);
  else
    add_file(f, scene_spec);  // the content, not the name: parts may see it under other paths
  f.add(camera);
  if (!s.env_map.empty()) add_file(f, s.env_map);
  f.add_value(s.env_scale);
  f.add_value(s.width);
  f.add_value(s.height);
  f.add_value(s.seed);
  f.add_value(s.max_depth);
  f.add_value(int(s.mode));
  // the Moller test's hits differ from the watertight test's at shared edges; the default
  // leaves the hash of older parts unchanged
  if (triangle != TriangleTest::watertight) f.add_value(int(triangle));
  return f.hex();
}

ExrMetadata PartHeader::to_meta() const {
  ExrMetadata m;
  m.strings["scene"] = scene;
  m.strings["mode"] = mode;
  m.strings["scene_hash"] = scene_hash;
  m.numbers["seed"] = seed;
  m.numbers["full_width"] = full_width;
  m.numbers["full_height"] = full_height;
  m.numbers["region_x0"] = region.x0;
  m.numbers["region_y0"] = region.y0;
  m.numbers["region_x1"] = region.x1;
  m.numbers["region_y1"] = region.y1;
  m.numbers["sample_begin"] = sample_begin;
  m.numbers["sample_end"] = sample_end();
  m.numbers["spp"] = spp;
  m.numbers["spp_requested"] = spp_requested;
  m.numbers["interrupted"] = interrupted ? 1 : 0;
  m.numbers["render_seconds"] = render_seconds;
  if (merged_parts) m.numbers["merged_parts"] = merged_parts;
  return m;
}

PartHeader PartHeader::from_meta(const ExrMetadata& m, const std::string& path) {
  auto num = [&](const char* key) {
    auto it = m.numbers.find(key);
    if (it == m.numbers.end())
      throw InputError(path + ": not a raystream render part (no rs." + key + " in the EXR header)");
    if (!std::isfinite(it->second) || std::fabs(it->second) > 2e9)
      throw InputError(path + ": rs." + key + " is out of range");
    return it->second;
  };
  auto str = [&](const char* key) {
    auto it = m.strings.find(key);
    if (it == m.strings.end())
      throw InputError(path + ": not a raystream render part (no rs." + key + " in the EXR header)");
    return it->second;
  };
  PartHeader p;
  p.scene_hash = str("scene_hash");
  p.scene = str("scene");
  p.mode = str("mode");
  p.seed = uint32_t(num("seed"));
  p.full_width = int(num("full_width"));
  p.full_height = int(num("full_height"));
  p.region = {int(num("region_x0")), int(num("region_y0")), int(num("region_x1")), int(num("region_y1"))};
  p.sample_begin = int(num("sample_begin"));
  p.spp = int(num("sample_end")) - p.sample_begin;
  if (int(num("spp")) != p.spp)
    throw InputError(path + ": rs.spp disagrees with rs.sample_begin..rs.sample_end");
  p.spp_requested = m.numbers.count("spp_requested") ? int(m.numbers.at("spp_requested")) : p.spp;
  p.interrupted = m.numbers.count("interrupted") && m.numbers.at("interrupted") != 0;
  p.render_seconds = m.numbers.count("render_seconds") ? m.numbers.at("render_seconds") : 0.0;
  p.merged_parts = m.numbers.count("merged_parts") ? int(m.numbers.at("merged_parts")) : 0;
  return p;
}

}  // namespace rs::cli
