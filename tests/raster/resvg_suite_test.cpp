// resvg's conformance suite (tests/data/resvg, vendored by scripts/vendor-resvg-suite.sh): every case
// of the categories we claim or extend to, rendered at the reference PNG's size (300 px wide) and
// compared with resvg's reference render in premultiplied RGBA. A case passes within 1/255 mean
// absolute difference (the criterion of our librsvg agreement tests).
//
// tests/data/resvg-expected-failures.txt lists the cases known to fail, each with the reason; every
// other case must pass, and a listed case that passes fails the test too (so the list stays exact).
// ANICLIPART_RESVG_ALL=1 ignores the list and reports every failing case (to rewrite the list with
// tests/tools/resvg_expected_failures.py).
// With ANICLIPART_RESVG_REPORT=<file.md> the test also renders every case with rsvg-convert (librsvg)
// and writes the per-category pass counts of both renderers to that file (docs/svg.md quotes them),
// and every case's two differences to <file.md>.cases.tsv.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/svg/read_svg.h"
#include "support/rsvg_reference.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using namespace aniclipart;

namespace {

// The categories of the suite: those the renderer claims (in scope since the first release) and
// those issue #16 extends it to.
const std::set<std::string> kInScope = {
    "shapes/circle", "shapes/ellipse", "shapes/line", "shapes/path", "shapes/polygon", "shapes/polyline",
    "shapes/rect", "painting/color", "painting/display", "painting/fill", "painting/fill-opacity",
    "painting/fill-rule", "painting/opacity", "painting/stroke", "painting/stroke-dasharray",
    "painting/stroke-dashoffset", "painting/stroke-linecap", "painting/stroke-linejoin",
    "painting/stroke-miterlimit", "painting/stroke-opacity", "painting/stroke-width", "painting/visibility",
    "paint-servers/linearGradient", "paint-servers/radialGradient", "paint-servers/stop",
    "paint-servers/stop-color", "paint-servers/stop-opacity", "structure/a", "structure/defs", "structure/g",
    "structure/style", "structure/style-attribute", "structure/svg", "structure/symbol",
    "structure/transform", "structure/use"};

struct SuiteCase {
  std::string category;  // e.g. "structure/svg"
  std::string name;      // file stem
  std::string svg() const { return test::data_path("resvg/tests/" + category + "/" + name + ".svg"); }
  std::string png() const { return test::data_path("resvg/tests/" + category + "/" + name + ".png"); }
  std::string key() const { return category + "/" + name; }
};
void PrintTo(const SuiteCase& c, std::ostream* os) { *os << c.key(); }

std::vector<SuiteCase> suite_cases() {
  std::vector<SuiteCase> out;
  const fs::path root = test::data_path("resvg/tests");
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() != ".svg") continue;
    fs::path png = e.path();
    png.replace_extension(".png");
    if (!fs::exists(png)) continue;  // a resource, not a case
    out.push_back({fs::relative(e.path().parent_path(), root).generic_string(), e.path().stem().string()});
  }
  std::sort(out.begin(), out.end(), [](const SuiteCase& a, const SuiteCase& b) { return a.key() < b.key(); });
  return out;
}

// case key → reason, from tests/data/resvg-expected-failures.txt ("key  # reason" lines).
const std::map<std::string, std::string>& expected_failures() {
  static const std::map<std::string, std::string> list = [] {
    std::map<std::string, std::string> m;
    std::ifstream in(test::data_path("resvg-expected-failures.txt"));
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const size_t hash = line.find('#');
      std::string key = line.substr(0, hash);
      key.erase(key.find_last_not_of(" \t") + 1);
      m[key] = hash == std::string::npos ? "" : line.substr(hash + 1);
    }
    return m;
  }();
  return list;
}

at::Tensor premultiplied_render(const svg::Scene& scene, int width, int height) {
  const at::Tensor ours = raster::render_scene(scene, raster::fit_options(scene, width, height));
  const at::Tensor b = raster::to_straight_rgba8(ours);
  imageio::ImageRgba8 img{width, height, {}};
  img.pixels.assign(b.data_ptr<uint8_t>(), b.data_ptr<uint8_t>() + b.numel());
  return test::premultiplied(img);
}

// Mean absolute difference against the reference, or a negative value when the file is refused.
double ours_against_reference(const SuiteCase& c, const imageio::ImageRgba8& ref, std::string* error) {
  try {
    const svg::Scene scene = svg::read_svg_file(c.svg());
    return test::mean_abs_diff_255(premultiplied_render(scene, ref.width, ref.height), test::premultiplied(ref));
  } catch (const std::exception& e) {
    *error = e.what();
    return -1;
  }
}

double librsvg_against_reference(const SuiteCase& c, const imageio::ImageRgba8& ref) {
  const std::string out = test::temp_dir() + "/resvg_suite_rsvg_" + std::to_string(::getpid()) + ".png";
  const auto img = test::rsvg_render(c.svg(), out, "-w " + std::to_string(ref.width) + " -h " +
                                                        std::to_string(ref.height));
  if (!img || img->width != ref.width || img->height != ref.height) return -1;
  return test::mean_abs_diff_255(test::premultiplied(*img), test::premultiplied(ref));
}

struct Tally {
  int cases = 0, ours = 0, librsvg = 0;
};
std::mutex g_report_mutex;
std::map<std::string, Tally> g_report;
std::map<std::string, std::pair<double, double>> g_case_report;  // key → (ours, librsvg) mean |Δ|

class ResvgSuite : public testing::TestWithParam<SuiteCase> {};

}  // namespace

TEST_P(ResvgSuite, matches_reference_render) {
  const SuiteCase& c = GetParam();
  const imageio::ImageRgba8 ref = imageio::read_png(c.png());
  std::string error;
  const double mad = ours_against_reference(c, ref, &error);
  const bool pass = mad >= 0 && mad <= 1.0;
  RecordProperty("mean_abs_diff_255", std::to_string(mad));
  if (std::getenv("ANICLIPART_RESVG_REPORT")) {
    const double lib = test::have_rsvg_convert() ? librsvg_against_reference(c, ref) : -1;
    std::lock_guard<std::mutex> lock(g_report_mutex);
    Tally& t = g_report[c.category];
    t.cases++;
    t.ours += pass;
    t.librsvg += lib >= 0 && lib <= 1.0;
    g_case_report[c.key()] = {mad, lib};
  }
  const auto& known = expected_failures();
  const auto it = known.find(c.key());
  if (it == known.end() || std::getenv("ANICLIPART_RESVG_ALL")) {  // ALL: report every failing case
    EXPECT_TRUE(pass) << c.key() << ": mean |Δ| = " << mad << "/255" << (error.empty() ? "" : " (" + error + ")");
  } else {
    EXPECT_FALSE(pass) << c.key() << " now passes (mean |Δ| = " << mad
                       << "/255): remove it from tests/data/resvg-expected-failures.txt";
  }
}

INSTANTIATE_TEST_SUITE_P(resvg, ResvgSuite, testing::ValuesIn(suite_cases()),
                         [](const testing::TestParamInfo<SuiteCase>& i) {
                           std::string n = i.param.key();
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// Every listed expected failure names a case that exists (stale entries would hide nothing but
// mislead the counts).
TEST(ResvgSuiteList, expected_failures_name_existing_cases) {
  std::set<std::string> keys;
  for (const auto& c : suite_cases()) keys.insert(c.key());
  ASSERT_GT(keys.size(), 900u) << "tests/data/resvg is missing: run scripts/vendor-resvg-suite.sh";
  for (const auto& [key, reason] : expected_failures()) EXPECT_TRUE(keys.count(key)) << "no such case: " << key;
}

namespace {
// Writes the report after all cases ran (a global test environment's TearDown).
class ReportWriter : public testing::Environment {
 public:
  void TearDown() override {
    const char* path = std::getenv("ANICLIPART_RESVG_REPORT");
    if (!path || g_report.empty()) return;
    std::ostringstream md;
    Tally in_scope, extended;
    md << "| category | scope | cases | aniclipart | librsvg |\n|---|---|---:|---:|---:|\n";
    for (const auto& [cat, t] : g_report) {
      const bool in = kInScope.count(cat) > 0;
      md << "| " << cat << " | " << (in ? "claimed" : "extended") << " | " << t.cases << " | " << t.ours << " | "
         << t.librsvg << " |\n";
      Tally& sum = in ? in_scope : extended;
      sum.cases += t.cases;
      sum.ours += t.ours;
      sum.librsvg += t.librsvg;
    }
    md << "| **claimed categories** | | " << in_scope.cases << " | " << in_scope.ours << " | " << in_scope.librsvg
       << " |\n";
    md << "| **extended categories** | | " << extended.cases << " | " << extended.ours << " | " << extended.librsvg
       << " |\n";
    std::ofstream(path) << md.str();
    // Per case (key, ours, librsvg; −1 = refused), for finding what to fix next.
    std::ofstream tsv(std::string(path) + ".cases.tsv");
    for (const auto& [key, m] : g_case_report) tsv << key << '\t' << m.first << '\t' << m.second << '\n';
  }
};
const auto* const kReportWriter = testing::AddGlobalTestEnvironment(new ReportWriter);
}  // namespace
