// Rig quality figures for docs/rigging.md and docs/BENCHMARKS.md (a report, not a Google Benchmark):
//   bench_rig_quality examples DIR   the official AniClipart examples (DIR = svg_input/ of
//                                    github:kingnobro/AniClipart): automatic rig of <name>_scaled.svg
//                                    without its keypoint files, against <name>_keypoint_scaled.svg
//   bench_rig_quality files F…       per file: K, template, its note (and --overlay DIR pictures)
//   bench_rig_quality corpus [N]     openclipart people + animals (all, or N) and twemoji (N or 200):
//                                    share of one-tree-per-part rigs with bones inside, K, time
// RIG_QUALITY_TRACE=1 names each corpus file before rigging it (to find one that takes long).
// Options after the mode: --template auto|human|none; examples: --overlay DIR writes <name>_ours.png
// and <name>_official.png (rig overlays of our keypoints and of the official ones).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/rig/keypoint_files.h"
#include "aniclipart/rig/overlay.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_quality.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "rig/corpus.h"

namespace {

using namespace aniclipart;
namespace fs = std::filesystem;

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * v.size()))];
}

int examples(const std::string& dir, const rig::RigOptions& o, const std::string& overlay_dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && fs::exists(e.path() / (e.path().filename().string() + "_scaled.svg")))
      names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::printf("| example | K ours / official | template | mean dist ours→official px | official→ours px | one skeleton per part | bones inside mean / min | ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const auto& n : names) {
    const std::string base = dir + "/" + n + "/" + n;
    try {
      const svg::Scene scene = svg::normalize(svg::read_svg_file(base + "_scaled.svg"));
      const auto t0 = std::chrono::steady_clock::now();
      const rig::Rig r = rig::rig_scene(scene, o, nullptr, {}, base + "_scaled.svg");
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const rig::RigQuality q = rig::assess_rig(r);
      const rig::KeypointFile kf = rig::read_keypoint_svg_file(base + "_keypoint_scaled.svg");
      std::printf("| %s | %zu / %zu | %s | %.2f | %.2f | %s | %.1f%% / %.1f%% | %.0f |\n", n.c_str(), r.keypoints.size(),
                  kf.points.size(), r.rig_template.c_str(), rig::mean_nearest_distance(r.keypoints, kf.points),
                  rig::mean_nearest_distance(kf.points, r.keypoints), q.one_skeleton_per_part() ? "yes" : "no",
                  100 * q.mean_inside, 100 * q.min_inside, ms);
      if (r.rig_template == "human" && kf.points.size() == 13) {
        // Per-joint error against the standard 13-point files (left/right may be mirrored: back views).
        static const int mirror[13] = {0, 2, 1, 4, 3, 6, 5, 8, 7, 10, 9, 12, 11};
        double e0 = 0, e1 = 0;
        for (int k = 0; k < 13; ++k)
          e0 += svg::length(r.keypoints[k] - kf.points[k]), e1 += svg::length(r.keypoints[mirror[k]] - kf.points[k]);
        const bool m = e1 < e0;
        std::fprintf(stderr, "  %s: joint errors%s:", n.c_str(), m ? " (mirrored)" : "");
        for (int k = 0; k < 13; ++k)
          std::fprintf(stderr, " %s %.1f", r.keypoint_names[m ? mirror[k] : k].c_str(),
                       svg::length(r.keypoints[m ? mirror[k] : k] - kf.points[k]));
        std::fprintf(stderr, "\n");
      }
      if (!overlay_dir.empty()) {
        fs::create_directories(overlay_dir);
        imageio::write_png(overlay_dir + "/" + n + "_ours.png", rig::render_rig_overlay(scene, r, 2));
        rig::KeypointInput given;
        given.keypoints = kf.points;
        given.bones = rig::read_skeleton_file(base + "_skeleton.txt", static_cast<int>(kf.points.size()));
        const rig::Rig official = rig::rig_scene(scene, o, &given, {}, base + "_scaled.svg");
        imageio::write_png(overlay_dir + "/" + n + "_official.png", rig::render_rig_overlay(scene, official, 2));
      }
      for (const auto& w : r.notes) std::fprintf(stderr, "  %s: note: %s\n", n.c_str(), w.c_str());
      for (const auto& w : r.warnings) std::fprintf(stderr, "  %s: warning: %s\n", n.c_str(), w.c_str());
      for (const auto& p : q.problems) std::fprintf(stderr, "  %s: problem: %s\n", n.c_str(), p.c_str());
    } catch (const Error& e) {
      std::printf("| %s | error: %s |\n", n.c_str(), e.what());
    }
  }
  return 0;
}

int corpus(const std::vector<std::string>& files, const char* label, const rig::RigOptions& o) {
  int ok = 0, good = 0, errors = 0, human = 0;
  std::vector<double> ms, ks;
  for (const auto& f : files) {
    svg::Scene scene;
    try {
      scene = svg::normalize(svg::read_svg_file(f));
    } catch (const Error&) {
      continue;
    }
    ++ok;
    if (std::getenv("RIG_QUALITY_TRACE")) std::fprintf(stderr, "[%s] rigging %s\n", label, f.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const rig::Rig r = rig::rig_scene(scene, o, nullptr, {}, f);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (ms.back() > 1000) std::fprintf(stderr, "[%s] slow: %s took %.0f ms\n", label, f.c_str(), ms.back());
      const rig::RigQuality q = rig::assess_rig(r);
      ks.push_back(static_cast<double>(r.keypoints.size()));
      human += r.rig_template == "human";
      if (q.one_skeleton_per_part() && q.mean_inside >= 0.95) {
        ++good;
      } else {
        std::fprintf(stderr, "[%s] %s: trees %d/%d, inside mean %.2f min %.2f%s%s\n", label, f.c_str(), q.tree_parts,
                     q.parts, q.mean_inside, q.min_inside, q.problems.empty() ? "" : ": ",
                     q.problems.empty() ? "" : q.problems[0].c_str());
      }
    } catch (const Error& e) {
      ++errors;
      std::fprintf(stderr, "[%s] error: %s\n", label, e.what());
    }
  }
  std::printf("[%s] %d files: %d (%.1f%%) one skeleton per part (a tree unless templated) with bones ≥ 95%% inside on average; %d errors; "
              "person template on %d\n",
              label, ok, good, ok ? 100.0 * good / ok : 0.0, errors, human);
  std::printf("[%s] K median %.0f (p25 %.0f, p75 %.0f, max %.0f); rig time ms median %.1f, p95 %.1f, max %.1f\n", label,
              pct(ks, 0.5), pct(ks, 0.25), pct(ks, 0.75), pct(ks, 1.0), pct(ms, 0.5), pct(ms, 0.95), pct(ms, 1.0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s examples DIR | corpus [N] [--template auto|human|none]\n", argv[0]);
    return 1;
  }
  rig::RigOptions o;
  std::vector<std::string> pos;
  std::string overlay_dir;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--overlay") && i + 1 < argc) {
      overlay_dir = argv[++i];
    } else if (!std::strcmp(argv[i], "--template") && i + 1 < argc) {
      const std::string t = argv[++i];
      o.rig_template = t == "human" ? rig::RigTemplate::Human : t == "none" ? rig::RigTemplate::None : rig::RigTemplate::Auto;
    } else {
      pos.push_back(argv[i]);
    }
  }
  const std::string mode = argv[1];
  if (mode == "examples" && !pos.empty()) return examples(pos[0], o, overlay_dir);
  if (mode == "files") {  // per file: K, template and its note (tuning aid)
    for (const auto& f : pos) {
      try {
        const rig::Rig r = rig::rig_scene(svg::normalize(svg::read_svg_file(f)), o, nullptr, {}, f);
        const rig::RigQuality q = rig::assess_rig(r);
        std::printf("%s: K %zu, template %s, one skeleton per part %s, inside %.2f/%.2f%s%s\n", f.c_str(),
                    r.keypoints.size(), r.rig_template.c_str(), q.one_skeleton_per_part() ? "yes" : "no", q.mean_inside,
                    q.min_inside, r.notes.empty() ? "" : "; ", r.notes.empty() ? "" : r.notes[0].c_str());
        if (!overlay_dir.empty()) {
          fs::create_directories(overlay_dir);
          imageio::write_png(overlay_dir + "/" + fs::path(f).stem().string() + ".png",
                             rig::render_rig_overlay(svg::normalize(svg::read_svg_file(f)), r, 2));
        }
      } catch (const Error& e) {
        std::printf("%s: error: %s\n", f.c_str(), e.what());
      }
    }
    return 0;
  }
  if (mode == "corpus") {
    const size_t n = pos.empty() ? 100000 : std::stoul(pos[0]);
    corpus(test::openclipart_sample(n), "openclipart people+animals", o);
    corpus(test::twemoji_sample(pos.empty() ? 200 : n), "twemoji", o);
    return 0;
  }
  std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
  return 1;
}
