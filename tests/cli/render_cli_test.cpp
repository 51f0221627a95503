// `aniclipart render`: exit codes, messages naming the file, no output left behind on failure.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "aniclipart/imageio/png.h"
#include "support/cli_runner.h"
#include "test_paths.h"

namespace fs = std::filesystem;

namespace {

using aniclipart::test::CliRun;

CliRun run_cli(const std::string& args) { return aniclipart::test::run_cli(ANICLIPART_CLI, args); }

fs::path scratch() { return aniclipart::test::scratch_dir("cli_render"); }

void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

}  // namespace

TEST(render_cli, renders_the_example_at_its_own_size_and_on_a_canvas) {
  const fs::path d = scratch();
  const std::string in = std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg";
  CliRun r = run_cli("render " + in + " -o " + (d / "a.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  auto img = aniclipart::imageio::read_png((d / "a.png").string());
  EXPECT_EQ(img.width, 256);
  EXPECT_EQ(img.height, 256);
  r = run_cli("render " + in + " --canvas 64 -b white -o " + (d / "b.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  img = aniclipart::imageio::read_png((d / "b.png").string());
  EXPECT_EQ(img.width, 64);
  EXPECT_EQ(img.pixels[3], 255);  // opaque white background
  r = run_cli("render " + in + " -w 100 -o " + (d / "c.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(aniclipart::imageio::read_png((d / "c.png").string()).height, 100);
}

TEST(render_cli, bad_input_exits_2_naming_the_file_and_leaves_no_output) {
  const fs::path d = scratch();
  write(d / "not_xml.svg", "this is not < xml");
  write(d / "zero.svg", "<svg xmlns='http://www.w3.org/2000/svg' width='0' height='10'/>");
  write(d / "empty.svg", "");
  write(d / "not_svg.svg", "<html/>");
  for (const std::string name : {"missing.svg", "not_xml.svg", "zero.svg", "empty.svg", "not_svg.svg"}) {
    const fs::path out = d / (name + ".png");
    const CliRun r = run_cli("render " + (d / name).string() + " -o " + out.string());
    EXPECT_EQ(r.code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << "message should name the file: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << name;
  }
  // An unwritable output path is bad input too, and leaves nothing behind.
  const std::string in = std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg";
  const CliRun r = run_cli("render " + in + " -o " + (d / "no" / "dir" / "x.png").string());
  EXPECT_EQ(r.code, 2) << r.err;
  size_t files = 0;
  for (auto& e : fs::recursive_directory_iterator(d)) files += e.path().extension() == ".png" || e.path().string().find(".tmp-") != std::string::npos;
  EXPECT_EQ(files, 0u);
}

TEST(render_cli, usage_errors_exit_1) {
  const fs::path d = scratch();
  const std::string in = std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg";
  EXPECT_EQ(run_cli("render " + in).code, 1);                                        // no -o
  EXPECT_EQ(run_cli("render " + in + " -o " + (d / "x.png").string() + " --canvas 64 -w 10").code, 1);       // conflicting sizes
  EXPECT_EQ(run_cli("render " + in + " -o " + (d / "x.png").string() + " -b notacolour").code, 1);           // bad colour
  EXPECT_EQ(run_cli("render " + in + " -o " + (d / "x.png").string() + " --width -3").code, 1);              // bad number
  EXPECT_EQ(run_cli("nosuchcommand").code, 1);
}
