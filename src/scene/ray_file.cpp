#include "scene/ray_file.h"
#include <bit>
#include <cstring>
#include <fstream>
#include <type_traits>
#include "core/error.h"

namespace rs {

static_assert(sizeof(Ray) == 32 && sizeof(Hit) == 16, "records must match the file format");
static_assert(std::endian::native == std::endian::little, "the formats are little-endian");

namespace {

/// Reads magic + count + count records of RecordSize bytes into out (as raw bytes).
template <class T>
std::vector<T> read_records(const std::string& path, const char (&magic)[9], size_t record_size) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path + ": cannot open");
  const uint64_t file_size = uint64_t(in.tellg());
  in.seekg(0);
  char head[16];
  if (file_size < 16 || !in.read(head, 16)) throw InputError(path + ": truncated header (need 16 bytes)");
  if (std::memcmp(head, magic, 8) != 0)
    throw InputError(path + ": bad magic (expected \"" + std::string(magic, 8) + "\")");
  uint64_t n;
  std::memcpy(&n, head + 8, 8);
  const uint64_t payload = file_size - 16;
  if (n > payload / record_size || n * record_size != payload)
    throw InputError(path + ": header says " + std::to_string(n) + " records but the file holds " +
                     std::to_string(payload) + " bytes of records (" + std::to_string(record_size) + " bytes each)");
  std::vector<T> out(n);
  if (n && !in.read(reinterpret_cast<char*>(out.data()), std::streamsize(n * record_size)))
    throw InputError(path + ": read error");
  return out;
}

template <class T>
void write_records(const std::string& path, const char (&magic)[9], const std::vector<T>& v) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path + ": cannot open for writing");
  uint64_t n = v.size();
  out.write(magic, 8);
  out.write(reinterpret_cast<const char*>(&n), 8);
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
  if (!out) throw InputError(path + ": write error");
}

}  // namespace

std::vector<Ray> read_rays(const std::string& path) { return read_records<Ray>(path, "RSRAYS01", sizeof(Ray)); }
void write_rays(const std::string& path, const std::vector<Ray>& rays) { write_records(path, "RSRAYS01", rays); }
std::vector<Hit> read_hits(const std::string& path) { return read_records<Hit>(path, "RSHITS01", sizeof(Hit)); }
void write_hits(const std::string& path, const std::vector<Hit>& hits) { write_records(path, "RSHITS01", hits); }
std::vector<uint8_t> read_occlusion(const std::string& path) { return read_records<uint8_t>(path, "RSOCCL01", 1); }
void write_occlusion(const std::string& path, const std::vector<uint8_t>& occl) { write_records(path, "RSOCCL01", occl); }

}  // namespace rs
