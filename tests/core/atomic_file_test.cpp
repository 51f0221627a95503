#include "aniclipart/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "aniclipart/core/error.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using namespace aniclipart;

namespace {
fs::path scratch(const std::string& name) {
  fs::path d = fs::path(test::temp_dir()) / ("aniclipart_core_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
size_t count_files(const fs::path& d) {
  size_t n = 0;
  for (auto& e : fs::directory_iterator(d)) (void)e, ++n;
  return n;
}
}  // namespace

TEST(write_file_atomic, writes_and_replaces) {
  auto d = scratch("replace");
  const std::string p = (d / "out.txt").string();
  core::write_file_atomic(p, "first");
  EXPECT_EQ(core::read_file(p), "first");
  core::write_file_atomic(p, "second");
  EXPECT_EQ(core::read_file(p), "second");
  EXPECT_EQ(count_files(d), 1u);
}

TEST(write_file_atomic, missing_directory_is_bad_input_naming_the_file) {
  auto d = scratch("missing");
  const std::string p = (d / "no" / "such" / "out.txt").string();
  try {
    core::write_file_atomic(p, "x");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(write_via_temp, failure_leaves_no_file_behind) {
  auto d = scratch("failure");
  const std::string p = (d / "out.bin").string();
  EXPECT_THROW(core::write_via_temp(p,
                                    [](const std::string& tmp) {
                                      core::write_file_atomic(tmp, "partial");
                                      throw std::runtime_error("encoder failed");
                                    }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(p));
  EXPECT_EQ(count_files(d), 0u);
}

TEST(read_file, missing_file_names_it) {
  try {
    core::read_file("/nonexistent/file.svg");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/file.svg"), std::string::npos);
  }
}

TEST(write_via_temp, outputs_get_the_umask_mode_even_when_the_writer_creates_the_file_0600) {
  // giflib's EGifOpenFileName creates its file 0600; every output must get 0666 & ~umask like fopen's.
  auto d = scratch("mode");
  const mode_t old = ::umask(022);
  const std::string p = (d / "out.gif").string();
  core::write_via_temp(p, [](const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_CREAT | O_WRONLY | O_TRUNC, 0600);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::write(fd, "GIF89a", 6), 6);
    ::close(fd);
  });
  const std::string q = (d / "out.txt").string();
  core::write_file_atomic(q, "text");
  ::umask(027);
  const std::string r = (d / "private.txt").string();
  core::write_file_atomic(r, "text");
  ::umask(old);
  auto mode = [](const std::string& f) { return fs::status(f).permissions() & fs::perms::all; };
  const fs::perms rw_r_r = fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read;
  EXPECT_EQ(mode(p), rw_r_r);
  EXPECT_EQ(mode(q), rw_r_r);
  EXPECT_EQ(mode(r), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}
