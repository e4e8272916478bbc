#include "lab/capture_files.h"
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include "core/error.h"
#include "scene/ray_file.h"

namespace rs::lab {

namespace fs = std::filesystem;

void write_pixels(const std::string& path, const std::vector<PixelSample>& v) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path + ": cannot open for writing");
  const uint64_t n = v.size();
  out.write("RSPIXS01", 8);
  out.write(reinterpret_cast<const char*>(&n), 8);
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(n * sizeof(PixelSample)));
  if (!out) throw InputError(path + ": write error");
}

std::vector<PixelSample> read_pixels(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path + ": cannot open");
  const uint64_t size = uint64_t(in.tellg());
  in.seekg(0);
  char head[16];
  if (size < 16 || !in.read(head, 16) || std::memcmp(head, "RSPIXS01", 8) != 0)
    throw InputError(path + ": not a pixel file (magic \"RSPIXS01\")");
  uint64_t n;
  std::memcpy(&n, head + 8, 8);
  if (n > (size - 16) / 8 || n * 8 != size - 16)
    throw InputError(path + ": header says " + std::to_string(n) + " records but the file holds " +
                     std::to_string(size - 16) + " bytes of records (8 bytes each)");
  std::vector<PixelSample> v(n);
  if (n && !in.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * 8))) throw InputError(path + ": read error");
  return v;
}

uint64_t write_capture(const std::string& dir, const std::map<std::string, CapturedKind>& kinds, nlohmann::json info) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw InputError("--capture-rays " + dir + ": cannot create the folder");
  // camera, bounce1.., shadow1.. in bounce order
  std::vector<const std::pair<const std::string, CapturedKind>*> order;
  for (const auto& kv : kinds) order.push_back(&kv);
  std::sort(order.begin(), order.end(), [](auto* a, auto* b) {
    return std::make_pair(a->second.shadow, a->second.bounce) < std::make_pair(b->second.shadow, b->second.bounce);
  });
  uint64_t bytes = 0;
  nlohmann::json files = nlohmann::json::array();
  for (const auto* kv : order) {
    const std::string& name = kv->first;
    const CapturedKind& k = kv->second;
    const size_t n = k.rays.size();
    std::vector<Ray> rays(n);
    std::vector<PixelSample> px(n);
    for (size_t i = 0; i < n; ++i) {
      rays[i] = k.rays[i].ray;
      px[i] = {k.rays[i].pixel, k.rays[i].sample};
    }
    const std::string base = (fs::path(dir) / name).string();
    write_rays(base + ".rays", rays);
    write_pixels(base + ".pixels", px);
    std::string results;
    if (k.shadow) {
      std::vector<uint8_t> occ(n);
      for (size_t i = 0; i < n; ++i) occ[i] = k.rays[i].occluded;
      write_occlusion(base + ".occl", occ);
      results = name + ".occl";
      bytes += n * 41 + 48;
    } else {
      std::vector<Hit> hits(n);
      for (size_t i = 0; i < n; ++i) hits[i] = k.rays[i].hit;
      write_hits(base + ".hits", hits);
      results = name + ".hits";
      bytes += n * 56 + 48;
    }
    files.push_back({{"name", name}, {"query", k.shadow ? "occluded" : "closest"}, {"bounce", k.bounce},
                     {"rays", name + ".rays"}, {"results", results}, {"pixels", name + ".pixels"},
                     {"count", n}, {"traced", k.traced}});
  }
  info["files"] = files;
  std::ofstream j((fs::path(dir) / "capture.json").string());
  j << info.dump(2) << "\n";
  if (!j) throw InputError(dir + "/capture.json: write error");
  return bytes;
}

Capture read_capture(const std::string& dir) {
  const std::string path = (fs::path(dir) / "capture.json").string();
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open (not a capture folder of render --capture-rays?)");
  Capture c;
  c.dir = dir;
  try {
    c.info = nlohmann::json::parse(in);
    c.width = c.info.at("width").get<int>();
    c.height = c.info.at("height").get<int>();
    for (const auto& f : c.info.at("files")) {
      CaptureFile cf;
      cf.name = f.at("name").get<std::string>();
      cf.shadow = f.at("query").get<std::string>() == "occluded";
      cf.bounce = f.at("bounce").get<uint32_t>();
      cf.rays = (fs::path(dir) / f.at("rays").get<std::string>()).string();
      cf.results = (fs::path(dir) / f.at("results").get<std::string>()).string();
      cf.pixels = (fs::path(dir) / f.at("pixels").get<std::string>()).string();
      cf.count = f.at("count").get<uint64_t>();
      cf.traced = f.at("traced").get<uint64_t>();
      c.files.push_back(cf);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": malformed capture description (" + e.what() + ")");
  }
  if (c.width < 1 || c.height < 1 || c.width > 16384 || c.height > 16384)
    throw InputError(path + ": width and height must be in 1..16384");
  return c;
}

}  // namespace rs::lab
