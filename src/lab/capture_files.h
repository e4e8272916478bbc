// The files of a ray capture (render --capture-rays DIR): per kind ("camera", "bounce1"..,
// "shadow1"..) KIND.rays, KIND.hits (closest hit) or KIND.occl (shadow rays) in the shared
// format (../shared/formats/rays-and-hits.md), KIND.pixels (which pixel and sample each ray
// belongs to: magic "RSPIXS01", uint64 N, N records of uint32 pixel = y * width + x, uint32
// sample), and capture.json (scene, camera, settings, kernel, counts per file).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "integrator/ray_capture.h"

namespace rs::lab {

/// One kind's files as capture.json lists them (paths joined with the capture's folder).
struct CaptureFile {
  std::string name;
  bool shadow = false;
  uint32_t bounce = 0;
  std::string rays, results, pixels;  ///< results: .hits or .occl
  uint64_t count = 0, traced = 0;
};

struct Capture {
  std::string dir;
  nlohmann::json info;  ///< capture.json
  int width = 0, height = 0;
  std::vector<CaptureFile> files;  ///< camera, bounce1.., then shadow1..
};

/// Writes the kinds into dir (created if missing); `info` gets the "files" list and is written
/// as capture.json. Returns the bytes written.
uint64_t write_capture(const std::string& dir, const std::map<std::string, CapturedKind>& kinds, nlohmann::json info);

/// Reads dir/capture.json. Throws InputError when it is missing or malformed.
Capture read_capture(const std::string& dir);

struct PixelSample {
  uint32_t pixel, sample;
};
std::vector<PixelSample> read_pixels(const std::string& path);
void write_pixels(const std::string& path, const std::vector<PixelSample>& v);

}  // namespace rs::lab
