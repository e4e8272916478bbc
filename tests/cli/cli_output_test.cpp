// Where render and merge write: "-" and /dev/stdout are standard output, a symlink's target
// is replaced (the link stays), FIFOs and devices are written in place, directories are
// refused; non-finite float options are usage errors.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <cerrno>
#include <cstring>
#include <thread>
#include "cli/cli_run.h"
#include "image/exr_io.h"

namespace rs::test {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> tiny = {"render", "builtin:cornell", "--res", "12x8", "--spp", "1", "-q"};

std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

/// The pixels of an EXR given as bytes.
std::vector<float> exr_pixels(const std::string& bytes, const TempDir& dir) {
  const std::string p = dir.path("decoded.exr");
  write_file(p, bytes.data(), bytes.size());
  return read_exr(p).rgb;
}

TEST(CliOutput, DashAndDevStdoutWriteToStandardOutput) {
  TempDir dir;
  const RunResult file = run_cli(with(tiny, {"-o", dir.path("ref.exr")}));
  ASSERT_EQ(file.code, 0) << file.err;
  const std::vector<float> ref = read_exr(dir.path("ref.exr")).rgb;
  for (const char* target : {"-", "/dev/stdout"}) {
    const std::vector<std::string> args = with(tiny, {"-o", target});
    const RunResult r = run_cli(args);
    ASSERT_EQ(r.code, 0) << describe(args, r);
    EXPECT_EQ(exr_pixels(r.out, dir), ref) << target;
    const std::vector<std::string> png = with(tiny, {"--png", target});
    const RunResult p = run_cli(png);
    ASSERT_EQ(p.code, 0) << describe(png, p);
    EXPECT_EQ(p.out.substr(0, 4), "\x89PNG") << target;
  }
  const RunResult stats = run_cli(with(tiny, {"-o", dir.path("s.exr"), "--stats", "-"}));
  EXPECT_EQ(stats.code, 0);
  EXPECT_NE(stats.out.find("\"simd_utilization\""), std::string::npos) << stats.out;
  // merge streams its EXR too
  const std::vector<std::string> merge = {"merge", "-q", "-", dir.path("ref.exr")};
  const RunResult m = run_cli(merge);
  ASSERT_EQ(m.code, 0) << describe(merge, m);
  EXPECT_EQ(exr_pixels(m.out, dir), ref);
  expect_usage_error(with(tiny, {"-o", "-", "--png", "-"}), {"standard output"});
}

TEST(CliOutput, SymlinkTargetIsReplacedAndTheLinkStays) {
  TempDir dir;
  write_file(dir.path("target.exr"), "not an image yet");
  fs::create_symlink("target.exr", dir.path("link.exr"));
  const RunResult r = run_cli(with(tiny, {"-o", dir.path("link.exr")}));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir.path("link.exr")));
  EXPECT_EQ(read_exr(dir.path("target.exr")).width, 12);
}

TEST(CliOutput, FifoIsWrittenInPlaceWhileTheReaderWaits) {
  TempDir dir;
  const std::string fifo = dir.path("frame.png");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  std::string got;
  std::thread reader([&] { got = slurp(fifo); });
  const RunResult r = run_cli(with(tiny, {"--png", fifo}));
  reader.join();
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(got.substr(0, 4), "\x89PNG");
}

TEST(CliOutput, DeviceIsWrittenInPlaceAndAFullOneIsAClearError) {
  // Our own nodes where mknod is allowed (root), else the ones in /dev (which a non-root
  // process could not replace anyway).
  TempDir dir;
  auto node = [&](const char* name, unsigned minor_no) {
    const std::string p = dir.path(name);
    return ::mknod(p.c_str(), S_IFCHR | 0666, makedev(1, minor_no)) == 0 ? p : std::string("/dev/") + name;
  };
  const std::string null = node("null", 3), full = node("full", 7);
  const RunResult ok = run_cli(with(tiny, {"-o", null}));
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::is_character_file(null));
  expect_usage_error(with(tiny, {"-o", full}), {full, std::strerror(ENOSPC)});
  EXPECT_TRUE(fs::is_character_file(full));
}

TEST(CliOutput, DirectoryIsRefused) {
  TempDir dir;
  fs::create_directories(dir.path("out"));
  expect_usage_error(with(tiny, {"-o", dir.path("out")}), {"out", "is a directory"});
  expect_usage_error(with(tiny, {"-o", dir.path("x.exr"), "--png", dir.path("out")}), {"is a directory"});
  expect_usage_error(with(tiny, {"-o", dir.path("x.exr"), "--stats", dir.path("out")}), {"is a directory"});
  EXPECT_TRUE(fs::is_empty(dir.path("out")));
}

TEST(CliArgs, NonFiniteFloatOptionsExit2) {
  TempDir dir;
  const std::string o = dir.path("x.exr");
  for (const char* flag : {"--exposure", "--env-scale", "--time-limit"})
    for (const char* value : {"nan", "NaN", "-nan", "inf", "-inf", "1e999"})
      expect_usage_error(with(tiny, {"-o", o, std::string(flag) + "=" + value}), {flag, "not a finite number"});
  expect_usage_error(with(tiny, {"-o", o, "--exposure", "1e39"}), {"--exposure"});  // overflows a float
  EXPECT_FALSE(fs::exists(o));
  const RunResult r = run_cli(with(tiny, {"-o", o, "--exposure", "-1.5", "--env-scale", "2"}));
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
}  // namespace rs::test
