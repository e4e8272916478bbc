#include "image/exr_io.h"
#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <ImfStringAttribute.h>
#include <half.h>
#include <filesystem>
#include <vector>
#include "core/error.h"
#include "image/output_file.h"

namespace rs {

namespace {

/// OpenEXR output onto a seekable std::ostream (OpenEXR seeks back to fill in the line offsets).
class ExrOStream : public Imf::OStream {
 public:
  ExrOStream(std::ostream& os, const std::string& name) : Imf::OStream(name.c_str()), os_(os) {}
  void write(const char c[], int n) override { os_.write(c, n); }
  uint64_t tellp() override { return uint64_t(os_.tellp()); }
  void seekp(uint64_t pos) override { os_.seekp(std::streamoff(pos)); }

 private:
  std::ostream& os_;
};

}  // namespace

void write_exr(const std::string& path, const Film& film, const ExrMetadata& meta, bool half_float,
               const ExrWindow& window) {
  const int fw = window.full_width ? window.full_width : film.width;
  const int fh = window.full_height ? window.full_height : film.height;
  Imath::Box2i display(Imath::V2i(0, 0), Imath::V2i(fw - 1, fh - 1));
  Imath::Box2i data(Imath::V2i(window.x0, window.y0),
                    Imath::V2i(window.x0 + film.width - 1, window.y0 + film.height - 1));
  Imf::Header header(display, data);
  header.compression() = Imf::ZIP_COMPRESSION;
  for (const auto& [k, v] : meta.strings) header.insert("rs." + k, Imf::StringAttribute(v));
  for (const auto& [k, v] : meta.numbers) header.insert("rs." + k, Imf::DoubleAttribute(v));
  const Imf::PixelType type = half_float ? Imf::HALF : Imf::FLOAT;
  const char* names[3] = {"R", "G", "B"};
  for (const char* n : names) header.channels().insert(n, Imf::Channel(type));

  // OpenEXR addresses pixels by absolute data-window coordinates: offset the base pointer.
  const size_t n = film.pixel_count();
  std::vector<half> halves;
  if (half_float) {
    halves.resize(n * 3);
    for (size_t i = 0; i < n * 3; ++i) halves[i] = half(film.rgb[i]);
  }
  const long origin = long(window.y0) * film.width + window.x0;
  const size_t elem = half_float ? sizeof(half) : sizeof(float);
  const char* base = half_float ? reinterpret_cast<const char*>(halves.data())
                                : reinterpret_cast<const char*>(film.rgb.data());
  Imf::FrameBuffer fb;
  for (int c = 0; c < 3; ++c)
    fb.insert(names[c], Imf::Slice(type, const_cast<char*>(base + c * elem - origin * 3 * long(elem)), 3 * elem,
                                   3 * elem * size_t(film.width)));
  const auto encode = [&](Imf::OStream& os) {
    Imf::OutputFile file(os, header);
    file.setFrameBuffer(fb);
    file.writePixels(film.height);
  };
  write_output(path, [&](std::ostream& os, bool seekable) {
    if (seekable) {
      ExrOStream exr(os, path);
      encode(exr);
    } else {  // a pipe or device: encode in memory first
      Imf::StdOSStream mem;
      encode(mem);
      const std::string bytes = mem.str();
      os.write(bytes.data(), std::streamsize(bytes.size()));
    }
  });
}

Film read_exr(const std::string& path, ExrMetadata* meta, ExrWindow* window) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such file");
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& h = file.header();
    Imath::Box2i dw = h.dataWindow(), disp = h.displayWindow();
    long w = long(dw.max.x) - dw.min.x + 1, ht = long(dw.max.y) - dw.min.y + 1;
    if (w <= 0 || ht <= 0 || w * ht > (1l << 28)) throw InputError(path + ": EXR data window is empty or too large");
    Film film{int(w), int(ht)};
    const bool grey = !h.channels().findChannel("R") && h.channels().findChannel("Y");
    const char* names[3] = {"R", "G", "B"};
    const long origin = long(dw.min.y) * w + dw.min.x;
    Imf::FrameBuffer fb;
    char* base = reinterpret_cast<char*>(film.rgb.data());
    for (int c = 0; c < 3; ++c)
      fb.insert(grey ? "Y" : names[c],
                Imf::Slice(Imf::FLOAT, base + (c - origin * 3) * long(sizeof(float)), 3 * sizeof(float),
                           3 * sizeof(float) * size_t(w), 1, 1, 0.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    if (meta) {
      for (auto it = h.begin(); it != h.end(); ++it) {
        std::string name = it.name();
        if (name.rfind("rs.", 0) != 0) continue;
        if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) meta->strings[name.substr(3)] = s->value();
        if (auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&it.attribute())) meta->numbers[name.substr(3)] = d->value();
      }
    }
    if (window) *window = {disp.max.x - disp.min.x + 1, disp.max.y - disp.min.y + 1, dw.min.x, dw.min.y};
    return film;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read EXR: " + e.what());
  }
}

}  // namespace rs
