// A deterministic sample of real clipart (every 40th openclipart file, sorted by path), read and
// normalized: no crash, and nothing but aniclipart::Error(BadInput) for the files it refuses.
#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "corpus_common.h"
#include "test_paths.h"

using namespace aniclipart;

TEST(read_svg_file, every_40th_openclipart_file) {
  const auto files = svg::test::every_nth(svg::test::svg_files_under(test::openclipart_path("")), 40);
  if (files.empty()) GTEST_SKIP() << "openclipart-svg is not installed";
  size_t ok = 0, paths = 0;
  for (const std::string& f : files) {
    try {
      const svg::Scene s = svg::read_svg_file(f);
      EXPECT_GT(s.width, 0) << f;
      EXPECT_GT(s.height, 0) << f;
      const svg::Scene n = svg::normalize(s);
      EXPECT_EQ(n.width, 256) << f;
      ++ok;
      paths += s.paths.size();
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadInput) << f << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << e.what();
    }
  }
  EXPECT_GE(ok, files.size() * 95 / 100);
  EXPECT_GT(paths, files.size());
}
