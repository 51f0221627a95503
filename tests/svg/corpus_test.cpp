// The importer, normalizer and writer on whole real-world corpora (label: slow): every openclipart
// file and every twemoji / openmoji file. Fails on a crash or on any exception other than
// aniclipart::Error; prints counts of results, error kinds and warning kinds.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "corpus_common.h"
#include "test_paths.h"

using namespace aniclipart;

namespace {

void run_corpus(const std::string& label, const std::vector<std::string>& files) {
  std::map<std::string, size_t> errors, warnings;
  size_t ok = 0, bad = 0, paths = 0, points = 0;
  for (const std::string& f : files) {
    try {
      const svg::Scene s = svg::read_svg_file(f);
      const svg::Scene n = svg::normalize(s);
      ++ok;
      paths += s.paths.size();
      for (const auto& p : n.paths) points += p.point_count();
      for (const std::string& w : s.warnings) ++warnings[svg::test::error_kind("", w.substr(0, w.rfind(" (")))];
    } catch (const Error& e) {
      ++bad;
      ++errors[svg::test::error_kind(f, e.what())];
      EXPECT_EQ(e.kind(), ErrorKind::BadInput) << f << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": non-Error exception: " << e.what();
    }
  }
  std::printf("%s: %zu files, %zu read, %zu bad input; %zu paths, %zu normalized points\n", label.c_str(),
              files.size(), ok, bad, paths, points);
  for (const auto& [k, n] : errors) std::printf("  error %6zu  %s\n", n, k.c_str());
  for (const auto& [k, n] : warnings) std::printf("  warning (files) %6zu  %s\n", n, k.c_str());
}

}  // namespace

TEST(read_svg_corpus, all_openclipart_files) {
  const auto files = svg::test::svg_files_under(test::openclipart_path(""));
  if (files.empty()) GTEST_SKIP() << "openclipart-svg is not installed";
  run_corpus("openclipart", files);
}

TEST(read_svg_corpus, all_twemoji_files) {
  const auto files = svg::test::svg_files_under(test::npm_clipart_path("@twemoji/svg"));
  if (files.empty()) GTEST_SKIP() << "@twemoji/svg is not installed";
  run_corpus("twemoji", files);
}

TEST(read_svg_corpus, all_openmoji_files) {
  const auto files = svg::test::svg_files_under(test::npm_clipart_path("openmoji"));
  if (files.empty()) GTEST_SKIP() << "openmoji is not installed";
  run_corpus("openmoji", files);
}
