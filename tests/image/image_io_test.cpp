// EXR and PNG round trips (read back with OpenEXR and stb), tonemapping. (Writing to every
// kind of target: output_file_test.cpp.)
#include <gtest/gtest.h>
#include <stb_image.h>
#include <filesystem>
#include <fstream>
#include "core/error.h"
#include "image/exr_io.h"
#include "image/png_io.h"

namespace rs {
namespace {

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "rs_image_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

Film gradient(int w, int h) {
  Film f(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f.set(x, y, {float(x) / float(w), float(y) / float(h), 0.25f + float(x * y) * 1e-3f});
  return f;
}

TEST(Exr, FloatRoundTripIsExactWithMetadata) {
  const Film f = gradient(37, 19);
  ExrMetadata meta;
  meta.strings["scene"] = "builtin:cornell";
  meta.strings["mode"] = "stream";
  meta.numbers["spp"] = 64;
  meta.numbers["render_seconds"] = 1.5;
  const std::string p = temp_path("float.exr");
  write_exr(p, f, meta);
  ExrMetadata back;
  ExrWindow win;
  const Film g = read_exr(p, &back, &win);
  ASSERT_EQ(g.width, 37);
  ASSERT_EQ(g.height, 19);
  EXPECT_EQ(g.rgb, f.rgb);
  EXPECT_EQ(back.strings["scene"], "builtin:cornell");
  EXPECT_EQ(back.strings["mode"], "stream");
  EXPECT_EQ(back.numbers["spp"], 64);
  EXPECT_EQ(back.numbers["render_seconds"], 1.5);
  EXPECT_EQ(win.full_width, 37);
  EXPECT_EQ(win.x0, 0);
}

TEST(Exr, HalfRoundTripWithinHalfPrecision) {
  const Film f = gradient(16, 16);
  const std::string p = temp_path("half.exr");
  write_exr(p, f, {}, true);
  const Film g = read_exr(p);
  for (size_t i = 0; i < f.rgb.size(); ++i) EXPECT_NEAR(g.rgb[i], f.rgb[i], 1e-3f * std::max(1.0f, f.rgb[i]));
}

TEST(Exr, CropKeepsTheFullDisplayWindow) {
  const Film crop = gradient(10, 6);
  const std::string p = temp_path("crop.exr");
  write_exr(p, crop, {}, false, ExrWindow{64, 48, 20, 30});
  ExrWindow win;
  const Film g = read_exr(p, nullptr, &win);
  EXPECT_EQ(win.full_width, 64);
  EXPECT_EQ(win.full_height, 48);
  EXPECT_EQ(win.x0, 20);
  EXPECT_EQ(win.y0, 30);
  EXPECT_EQ(g.rgb, crop.rgb);
}

TEST(Exr, BadFilesAreInputErrors) {
  EXPECT_THROW(read_exr(temp_path("missing.exr")), InputError);
  const std::string p = temp_path("garbage.exr");
  std::ofstream(p) << "this is not an EXR file";
  EXPECT_THROW(read_exr(p), InputError);
  // Truncated: a valid file cut in half.
  const std::string good = temp_path("good.exr"), cut = temp_path("cut.exr");
  write_exr(good, gradient(64, 64));
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(read_exr(cut), InputError);
  EXPECT_THROW(write_exr("/nonexistent-dir/x.exr", gradient(2, 2)), InputError);
}

TEST(Png, RoundTripMatchesTonemappedSrgb) {
  const Film f = gradient(20, 10);
  const std::string p = temp_path("clamp.png");
  write_png(p, f, Tonemap::clamp, 0.0f);
  int w, h, n;
  unsigned char* px = stbi_load(p.c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr);
  ASSERT_EQ(w, 20);
  ASSERT_EQ(h, 10);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3 c = f.get(x, y);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(px[(y * w + x) * 3 + k], linear_to_srgb(c[k]) * 255.0f, 0.51f);
    }
  stbi_image_free(px);
}

TEST(Png, ExposureAndAcesBehave) {
  EXPECT_FLOAT_EQ(tonemap_pixel({0.25f, 0, 0}, Tonemap::clamp, 1.0f).x, linear_to_srgb(0.5f));
  EXPECT_FLOAT_EQ(tonemap_pixel({100.0f, 0, 0}, Tonemap::clamp, 0.0f).x, 1.0f);
  // ACES compresses highlights below 1 and keeps black black; NaN becomes 0, not garbage.
  EXPECT_LT(tonemap_pixel({0.8f, 0, 0}, Tonemap::aces, 0.0f).x, linear_to_srgb(0.8f));
  EXPECT_NEAR(tonemap_pixel({1000.0f, 0, 0}, Tonemap::aces, 0.0f).x, 1.0f, 1e-3f);
  EXPECT_EQ(tonemap_pixel({0, 0, 0}, Tonemap::aces, 0.0f).x, 0.0f);
  EXPECT_EQ(tonemap_pixel({std::nanf(""), 0, 0}, Tonemap::aces, 0.0f).x, 0.0f);
}

TEST(Srgb, TransferCurveRoundTrips) {
  for (float v = 0.0f; v <= 1.0f; v += 0.01f) EXPECT_NEAR(srgb_to_linear(linear_to_srgb(v)), v, 1e-5f);
}

}  // namespace
}  // namespace rs
