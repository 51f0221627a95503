// The `inspect` and `normalize` commands, run as the built `aniclipart` binary: exit code 0 on good
// input, 2 and no output file on each kind of bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "aniclipart/svg/read_svg.h"
#include "support/cli_runner.h"
#include "test_paths.h"

namespace fs = std::filesystem;

namespace {

// This test's scratch folder (one per test and process: CTest runs the tests in parallel).
fs::path scratch() {
  const fs::path d = fs::path(aniclipart::test::temp_dir()) / ("aniclipart_svg_cli_" + aniclipart::test::current_test_id());
  fs::create_directories(d);
  return d;
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Runs the CLI with `args`; returns the exit status, stdout in `out`.
int run(const std::string& args, std::string* out = nullptr) {
  const aniclipart::test::CliRun r = aniclipart::test::run_cli(quote(ANICLIPART_CLI), args);
  if (out) *out = r.out;
  return r.code;
}

fs::path write_input(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

struct BadCase {
  const char* name;
  std::string text;
};

std::vector<BadCase> bad_cases() {
  std::string deep, bomb = "<rect id='l0' width='1' height='1'/>";
  for (int i = 0; i < 100000; ++i) deep += "<g>";
  for (int i = 0; i < 100000; ++i) deep += "</g>";
  for (int i = 1; i <= 12; ++i) {
    bomb += "<g id='l" + std::to_string(i) + "'>";
    for (int k = 0; k < 10; ++k) bomb += "<use href='#l" + std::to_string(i - 1) + "'/>";
    bomb += "</g>";
  }
  const std::string open = "<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'>";
  return {
      {"not_xml", "this is not xml"},
      {"empty", ""},
      {"not_svg", "<html><body/></html>"},
      {"zero_size", "<svg xmlns='http://www.w3.org/2000/svg' width='0' height='10'><rect width='1' height='1'/></svg>"},
      {"no_size_nothing_drawn", "<svg xmlns='http://www.w3.org/2000/svg'/>"},
      {"huge_number", open + "<path d='M0 0 L1e300 1'/></svg>"},
      {"overflow", open + "<path d='M0 0 L1e999 1'/></svg>"},
      {"nan", open + "<rect width='NaN' height='1'/></svg>"},
      {"deep", open + deep + "</svg>"},
      {"use_bomb", open + "<defs>" + bomb + "</defs><use href='#l12'/></svg>"},
  };
}

}  // namespace

TEST(cli_inspect, good_input_text_and_json) {
  const std::string in = aniclipart::test::data_path("svg/shapes.svg");
  std::string out;
  ASSERT_EQ(run("inspect " + quote(in), &out), 0);
  EXPECT_NE(out.find("size: 64 x 48 px"), std::string::npos) << out;
  EXPECT_NE(out.find("element=rect"), std::string::npos) << out;
  EXPECT_NE(out.find("totals: paths=4"), std::string::npos) << out;
  ASSERT_EQ(run("inspect --json " + quote(in), &out), 0);
  EXPECT_NE(out.find("\"width\": 64.0"), std::string::npos) << out;
  EXPECT_NE(out.find("\"segments\""), std::string::npos) << out;
}

TEST(cli_normalize, good_input_writes_a_readable_normalized_svg) {
  const fs::path o = scratch() / "normalized.svg";
  fs::remove(o);
  ASSERT_EQ(run("normalize " + quote(aniclipart::test::data_path("svg/shapes.svg")) + " -o " + quote(o.string()) +
                " --canvas 128 --max-segment 2"),
            0);
  const aniclipart::svg::Scene s = aniclipart::svg::read_svg_file(o.string());
  EXPECT_EQ(s.width, 128);
  EXPECT_EQ(s.paths.size(), 4u);
}

TEST(cli_normalize, bad_input_exits_2_and_writes_nothing) {
  for (const BadCase& c : bad_cases()) {
    const fs::path in = write_input(std::string(c.name) + ".svg", c.text);
    const fs::path o = scratch() / (std::string(c.name) + "_out.svg");
    fs::remove(o);
    EXPECT_EQ(run("normalize " + quote(in.string()) + " -o " + quote(o.string())), 2) << c.name;
    EXPECT_FALSE(fs::exists(o)) << c.name;
    EXPECT_EQ(run("inspect " + quote(in.string())), 2) << c.name;
  }
  const fs::path o = scratch() / "missing_out.svg";
  EXPECT_EQ(run("normalize " + quote((scratch() / "no_such_file.svg").string()) + " -o " + quote(o.string())), 2);
  EXPECT_FALSE(fs::exists(o));
}

TEST(cli_normalize, usage_errors_exit_1) {
  EXPECT_EQ(run("normalize " + quote(aniclipart::test::data_path("svg/shapes.svg")) + " -o x.svg --canvas 0"), 1);
  EXPECT_EQ(run("normalize"), 1);
}
