// write_output and the image writers on every kind of target: a regular file is replaced
// through a temporary; a symlink's target is replaced and the link stays; FIFOs and devices
// are written in place; directories and link loops are refused.
#include <gtest/gtest.h>
#include <algorithm>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include "core/error.h"
#include "image/exr_io.h"
#include "image/output_file.h"
#include "image/png_io.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

/// A fresh folder per test, removed afterwards.
class OutputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rs_output_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  /// The names in the folder (to see that no temporary is left behind).
  std::vector<std::string> names() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) v.push_back(e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  }
  fs::path dir_;
};

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const std::string& p, const std::string& text) {
  write_output(p, [&](std::ostream& os, bool) { os << text; });
}

Film gradient(int w, int h) {
  Film f(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f.set(x, y, {float(x) / float(w), float(y) / float(h), 0.5f});
  return f;
}

/// The error message of f(), which must throw InputError.
template <class F>
std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST_F(OutputFile, RegularFileIsReplacedKeepingItsModeAndNoTemporary) {
  const std::string p = path("out.txt");
  write_text(p, "old contents, longer than the new");
  ASSERT_EQ(::chmod(p.c_str(), 0640), 0);
  write_text(p, "new");
  EXPECT_EQ(slurp(p), "new");
  EXPECT_EQ(fs::status(p).permissions(), fs::perms(0640));
  EXPECT_EQ(names(), std::vector<std::string>{"out.txt"});
}

TEST_F(OutputFile, FailedWriterLeavesTheOldFileAndNoTemporary) {
  const std::string p = path("keep.exr");
  write_exr(p, gradient(8, 8));
  const std::string before = slurp(p);
  const std::string msg = input_error([&] {
    write_output(p, [](std::ostream& os, bool) {
      os << std::string(100000, 'x');  // past the write buffer: bytes reach the temporary
      throw std::runtime_error("encoder gave up");
    });
  });
  EXPECT_NE(msg.find("keep.exr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("encoder gave up"), std::string::npos) << msg;
  EXPECT_EQ(slurp(p), before);
  EXPECT_EQ(names(), std::vector<std::string>{"keep.exr"});
  const std::string missing = input_error([&] { write_png(path("no/such/folder.png"), gradient(2, 2)); });
  EXPECT_NE(missing.find("no/such/folder.png"), std::string::npos) << missing;
  EXPECT_NE(missing.find(std::strerror(ENOENT)), std::string::npos) << missing;
}

TEST_F(OutputFile, SymlinkTargetIsReplacedAndTheLinkStays) {
  fs::create_directories(path("real"));
  const std::string target = path("real/image.exr");
  write_text(target, "old");
  fs::create_symlink("real/image.exr", path("link.exr"));  // relative, as ln -s makes them
  fs::create_symlink("link.exr", path("link2.exr"));       // a chain of two
  write_exr(path("link2.exr"), gradient(5, 3));
  EXPECT_TRUE(fs::is_symlink(path("link.exr")));
  EXPECT_TRUE(fs::is_symlink(path("link2.exr")));
  EXPECT_EQ(fs::read_symlink(path("link.exr")), "real/image.exr");
  EXPECT_EQ(read_exr(target).rgb, gradient(5, 3).rgb);
  EXPECT_EQ(names(), (std::vector<std::string>{"link.exr", "link2.exr", "real"}));
  EXPECT_EQ(std::distance(fs::directory_iterator(path("real")), fs::directory_iterator()), 1);
}

TEST_F(OutputFile, DanglingSymlinkCreatesItsTarget) {
  fs::create_symlink(path("made.png"), path("link.png"));
  write_png(path("link.png"), gradient(4, 4));
  EXPECT_TRUE(fs::is_symlink(path("link.png")));
  ASSERT_TRUE(fs::is_regular_file(path("made.png")));
  EXPECT_EQ(slurp(path("made.png")).substr(1, 3), "PNG");
}

TEST_F(OutputFile, SymlinkLoopIsRefused) {
  fs::create_symlink("b", path("a"));
  fs::create_symlink("a", path("b"));
  const std::string msg = input_error([&] { write_text(path("a"), "x"); });
  EXPECT_NE(msg.find("symbolic links"), std::string::npos) << msg;
}

TEST_F(OutputFile, DirectoryIsRefused) {
  fs::create_directories(path("dir"));
  fs::create_symlink("dir", path("dirlink"));
  for (const char* name : {"dir", "dirlink"}) {
    const std::string msg = input_error([&] { write_exr(path(name), gradient(2, 2)); });
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
    EXPECT_NE(msg.find("is a directory"), std::string::npos) << msg;
  }
  EXPECT_TRUE(fs::is_empty(path("dir")));
}

TEST_F(OutputFile, FifoIsWrittenInPlace) {
  // The same bytes as a regular file gets: OpenEXR seeks back to its offset table, so a
  // non-seekable target is encoded in memory first.
  const std::string fifo = path("pipe.exr");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const Film f = gradient(33, 17);
  std::string got;
  std::thread reader([&] { got = slurp(fifo); });  // blocks in open() until the writer opens
  write_exr(fifo, f);
  reader.join();
  EXPECT_TRUE(fs::is_fifo(fifo));
  write_exr(path("file.exr"), f);
  EXPECT_EQ(got, slurp(path("file.exr")));
  EXPECT_EQ(names(), (std::vector<std::string>{"file.exr", "pipe.exr"}));
}

/// A character device node in the folder like /dev/<name> (mknod needs root; without it, the
/// node in /dev itself, which a non-root writer cannot replace anyway).
std::string char_device(const std::string& in, const char* name, unsigned major_no, unsigned minor_no) {
  const std::string p = in + "/" + name;
  if (::mknod(p.c_str(), S_IFCHR | 0666, makedev(major_no, minor_no)) == 0) return p;
  return std::string("/dev/") + name;
}

TEST_F(OutputFile, CharacterDeviceIsWrittenInPlace) {
  const std::string null = char_device(dir_.string(), "null", 1, 3);
  write_png(null, gradient(4, 4));
  write_exr(null, gradient(4, 4));
  EXPECT_TRUE(fs::is_character_file(null)) << null;
  // /dev/full fails every write with ENOSPC: the error names the file and the reason.
  const std::string full = char_device(dir_.string(), "full", 1, 7);
  const std::string msg = input_error([&] { write_exr(full, gradient(4, 4)); });
  EXPECT_NE(msg.find(full), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(ENOSPC)), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_character_file(full)) << full;
}

TEST_F(OutputFile, DescriptorLinksWriteToTheOpenDescriptor) {
  // /dev/fd/N (like /dev/stdout) leads into /proc/self/fd: write to descriptor N, whatever it
  // is open on, instead of following the link to a path (here: an unlinked file).
  const std::string p = path("captured.txt");
  const int fd = ::open(p.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0600);
  ASSERT_GE(fd, 0);
  fs::remove(p);
  write_text("/dev/fd/" + std::to_string(fd), "through the descriptor");
  std::string back(64, '\0');
  const ssize_t n = ::pread(fd, back.data(), back.size(), 0);
  ::close(fd);
  EXPECT_EQ(back.substr(0, size_t(std::max<ssize_t>(n, 0))), "through the descriptor");
  EXPECT_TRUE(names().empty());
}

}  // namespace
}  // namespace rs
