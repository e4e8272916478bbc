// exr_compare A.exr B.exr: exit 0 if both hold the same frame window and bit-identical pixels,
// 1 if not (naming the first differing pixel), 2 on unreadable input. Used by CI scripts
// (scripts/check_readme_parallel.sh), which have no other way to look inside an EXR.
#include <cstdio>
#include <cstring>
#include "core/error.h"
#include "image/exr_io.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: exr_compare A.exr B.exr\n");
    return 2;
  }
  try {
    rs::ExrWindow wa, wb;
    const rs::Film a = rs::read_exr(argv[1], nullptr, &wa), b = rs::read_exr(argv[2], nullptr, &wb);
    if (a.width != b.width || a.height != b.height || wa.full_width != wb.full_width ||
        wa.full_height != wb.full_height || wa.x0 != wb.x0 || wa.y0 != wb.y0) {
      std::printf("different windows: %dx%d at (%d, %d) of %dx%d vs %dx%d at (%d, %d) of %dx%d\n", a.width, a.height,
                  wa.x0, wa.y0, wa.full_width, wa.full_height, b.width, b.height, wb.x0, wb.y0, wb.full_width,
                  wb.full_height);
      return 1;
    }
    for (size_t i = 0; i < a.rgb.size(); ++i)
      if (std::memcmp(&a.rgb[i], &b.rgb[i], sizeof(float)) != 0) {
        const size_t p = i / 3;
        std::printf("pixel (%zu, %zu) channel %zu differs: %.9g vs %.9g\n", p % size_t(a.width), p / size_t(a.width),
                    i % 3, a.rgb[i], b.rgb[i]);
        return 1;
      }
    std::printf("identical: %dx%d pixels\n", a.width, a.height);
    return 0;
  } catch (const rs::InputError& e) {
    std::fprintf(stderr, "exr_compare: %s\n", e.what());
    return 2;
  }
}
