// bench_to_ppm IN OUT.ppm: decodes an image (PNG, JPEG, ... through stb_image) to 8-bit RGB and
// writes it as binary PPM. Section 9 of the bench suite gives Embree's tutorial path tracer PPM
// copies of a scene's textures: the Debian build of its image loader reads PPM but not PNG or JPEG,
// and without textures it would shade less than raystream does on the same scene.
#include <stb_image.h>
#include <cstdio>
#include <memory>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_to_ppm IN OUT.ppm\n");
    return 2;
  }
  int w = 0, h = 0, channels = 0;
  std::unique_ptr<unsigned char, void (*)(void*)> px(stbi_load(argv[1], &w, &h, &channels, 3), stbi_image_free);
  if (!px) {
    std::fprintf(stderr, "bench_to_ppm: %s: %s\n", argv[1], stbi_failure_reason());
    return 1;
  }
  std::FILE* f = std::fopen(argv[2], "wb");
  if (!f) {
    std::perror(argv[2]);
    return 1;
  }
  const size_t bytes = size_t(w) * size_t(h) * 3;
  const bool ok = std::fprintf(f, "P6\n%d %d\n255\n", w, h) > 0 && std::fwrite(px.get(), 1, bytes, f) == bytes;
  if (std::fclose(f) != 0 || !ok) {
    std::fprintf(stderr, "bench_to_ppm: %s: write failed\n", argv[2]);
    return 1;
  }
  return 0;
}
