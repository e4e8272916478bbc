#include "image/output_file.h"
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <streambuf>
#include "core/error.h"

namespace rs {

namespace {

namespace fs = std::filesystem;

/// A write buffer over a file descriptor that keeps the errno of a failed write (std::ofstream
/// loses it) and seeks with lseek where the descriptor can.
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd) { setp(buf_, buf_ + sizeof buf_); }
  int error() const { return err_; }

 protected:
  int_type overflow(int_type c) override {
    if (flush_buffer() != 0) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return flush_buffer(); }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n < std::streamsize(sizeof buf_)) return std::streambuf::xsputn(s, n);
    return flush_buffer() == 0 && write_all(s, size_t(n)) ? n : 0;
  }
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    if (flush_buffer() != 0) return pos_type(off_type(-1));
    const int whence = dir == std::ios_base::beg ? SEEK_SET : dir == std::ios_base::cur ? SEEK_CUR : SEEK_END;
    const off_t r = ::lseek(fd_, off_t(off), whence);
    return pos_type(off_type(r < 0 ? -1 : r));
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
    return seekoff(off_type(pos), std::ios_base::beg, which);
  }

 private:
  bool write_all(const char* p, size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        err_ = w < 0 ? errno : EIO;
        return false;
      }
      p += w;
      n -= size_t(w);
    }
    return true;
  }
  int flush_buffer() {
    const size_t n = size_t(pptr() - pbase());
    setp(buf_, buf_ + sizeof buf_);
    return n == 0 || write_all(buf_, n) ? 0 : -1;
  }
  int fd_;
  int err_ = 0;
  char buf_[1 << 16];
};

/// Where an output path leads.
struct Target {
  enum Kind { descriptor, in_place, replace } kind;
  fs::path path;  ///< the file to open or replace (links followed)
  int fd = -1;    ///< for descriptor: an open descriptor of this process
};

[[noreturn]] void fail(const std::string& path, const std::string& why) { throw InputError(path + ": " + why); }

/// Follows symbolic links from path to the file an output must go to. A link into this
/// process's /proc fd folder (/dev/stdout, /dev/fd/N) names a descriptor: its target may be
/// a pipe or a terminal, which has no path to reopen.
Target resolve(const std::string& path) {
  const fs::path own_fds = fs::path("/proc") / std::to_string(::getpid()) / "fd";
  fs::path p = path;
  for (int hops = 0;; ++hops) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(p, ec);
    if (ec && ec != std::errc::no_such_file_or_directory) fail(path, "cannot write: " + ec.message());
    if (fs::is_symlink(st)) {
      const fs::path dir = fs::canonical(p.has_parent_path() ? p.parent_path() : fs::path("."), ec);
      const std::string name = p.filename().string();
      if (!ec && dir == own_fds && !name.empty() && name.size() < 10 &&
          name.find_first_not_of("0123456789") == std::string::npos)
        return {Target::descriptor, p, std::stoi(name)};
      if (hops == 40) fail(path, "cannot write: too many levels of symbolic links");
      const fs::path to = fs::read_symlink(p, ec);
      if (ec) fail(path, "cannot write: " + ec.message());
      p = to.is_absolute() ? to : p.parent_path() / to;
      continue;
    }
    if (!fs::exists(st) || fs::is_regular_file(st)) return {Target::replace, p};
    if (fs::is_directory(st)) fail(path, "cannot write: is a directory");
    return {Target::in_place, p};  // FIFO, device (or a socket, which open() refuses)
  }
}

/// Runs write on fd; throws InputError with the errno of the first failed write.
void write_to(const std::string& path, int fd, bool seekable,
              const std::function<void(std::ostream&, bool)>& write) {
  FdBuf buf(fd);
  std::ostream os(&buf);
  try {
    write(os, seekable);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    fail(path, std::string("cannot write: ") + e.what());
  }
  os.flush();
  if (buf.error()) fail(path, std::string("cannot write: ") + std::strerror(buf.error()));
  if (!os) fail(path, "cannot write");
}

}  // namespace

void write_output(const std::string& path, const std::function<void(std::ostream&, bool)>& write) {
  if (path.empty()) throw InputError("empty output file name");
  if (path == "-") {
    if (::isatty(STDOUT_FILENO)) fail(path, "standard output is a terminal (redirect it, or name a file)");
    write_to("standard output", STDOUT_FILENO, false, write);
    return;
  }
  const Target t = resolve(path);
  if (t.kind == Target::descriptor) {
    write_to(path, t.fd, false, write);
    return;
  }
  if (t.kind == Target::in_place) {
    const int fd = ::open(t.path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) fail(path, std::string("cannot write: ") + std::strerror(errno));
    try {
      write_to(path, fd, false, write);
    } catch (...) {
      ::close(fd);
      throw;
    }
    ::close(fd);
    return;
  }
  // A regular file: write a temporary beside it, then rename it over the target.
  static std::atomic<unsigned> serial{0};
  const fs::path dir = t.path.has_parent_path() ? t.path.parent_path() : fs::path(".");
  const fs::path tmp = dir / (std::string(".") + t.path.filename().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                              std::to_string(serial++));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, std::string("cannot write: ") + std::strerror(errno));
  struct stat old;
  if (::stat(t.path.c_str(), &old) == 0) ::fchmod(fd, old.st_mode & 07777);  // a replaced file keeps its mode
  try {
    write_to(path, fd, true, write);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  int err = ::close(fd) != 0 ? errno : 0;  // NFS may report a failed write only here
  if (!err && ::rename(tmp.c_str(), t.path.c_str()) != 0) err = errno;
  if (err) {
    ::unlink(tmp.c_str());
    fail(path, std::string("cannot write: ") + std::strerror(err));
  }
}

}  // namespace rs
