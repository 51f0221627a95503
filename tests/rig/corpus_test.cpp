// Automatic rigging on real clipart: openclipart people/animals and twemoji. Prints the success
// rate, the share of rigs with one skeleton per mesh part and bones inside, the distribution of K
// and of the rig time. The default suite runs a small sample; the `slow` build
// (ANICLIPART_RIG_FULL_CORPUS) runs every openclipart people/animals file and 200 twemoji.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_quality.h"
#include "aniclipart/rig/silhouette.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "rig/corpus.h"
#include "rig/rig_checks.h"

namespace aniclipart::rig {
namespace {

struct CorpusStats {
  int files = 0, unreadable = 0, ok = 0, skeletons = 0, human = 0;
  std::vector<int> ks;
  std::vector<double> ms;
  std::vector<std::string> failures;
};

CorpusStats run_corpus(const std::vector<std::string>& files, const char* label) {
  CorpusStats st;
  const RigOptions o;
  for (const auto& f : files) {
    ++st.files;
    svg::Scene scene;
    try {
      scene = svg::normalize(svg::read_svg_file(f));
    } catch (const Error& e) {
      ++st.unreadable;
      st.failures.push_back(std::string("[svg] ") + e.what());
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const Rig r = rig_scene(scene, o, nullptr, {}, f);
      st.ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      std::string why;
      const int k = static_cast<int>(r.keypoints.size());
      if (k < 3 || k > 60) why = "K = " + std::to_string(k) + " outside [3, 60]";
      if (why.empty()) test::rig_problems(scene, r, o, true, &why);
      if (why.empty()) {
        // Automatic keypoints lie on the shape (up to the skeleton outline's simplification).
        const Mask sil = render_silhouette(scene, {}, SilhouetteOptions{});
        for (size_t i = 0; i < r.keypoints.size() && why.empty(); ++i)
          if (distance_to_foreground(sil, r.keypoints[i]) > o.skeleton_epsilon + 0.5)
            why = "keypoint " + std::to_string(i) + " lies off the shape";
      }
      if (why.empty()) {
        ++st.ok;
        st.ks.push_back(k);
        // The rig can make the motion: one skeleton per part (a tree without a template), bones inside.
        const RigQuality q = assess_rig(r);
        if (q.one_skeleton_per_part() && q.mean_inside >= 0.95) {
          ++st.skeletons;
        } else {
          st.failures.push_back(f + ": skeleton: " + std::to_string(q.connected_parts) + "/" + std::to_string(q.parts) +
                                " parts connected, bones inside " + std::to_string(q.mean_inside) +
                                (q.problems.empty() ? "" : "; " + q.problems[0]));
        }
        st.human += r.rig_template == "human";
      } else {
        st.failures.push_back(f + ": invalid rig: " + why);
      }
    } catch (const Error& e) {
      st.ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      EXPECT_FALSE(std::string(e.what()).empty());
      st.failures.push_back(std::string("[rig] ") + e.what());
    }
  }
  std::sort(st.ks.begin(), st.ks.end());
  std::vector<double> ms = st.ms;
  std::sort(ms.begin(), ms.end());
  auto pct = [](const auto& v, double p) { return v.empty() ? 0.0 : static_cast<double>(v[std::min(v.size() - 1, static_cast<size_t>(p * v.size()))]); };
  std::printf("[%s] %d files: %d valid rigs (%.1f%%), %d unreadable SVGs\n", label, st.files, st.ok,
              st.files ? 100.0 * st.ok / st.files : 0.0, st.unreadable);
  const int readable = st.files - st.unreadable;
  std::printf("[%s] %d of %d (%.1f%%) with one skeleton per part and bones >= 95%% inside; person template on %d\n",
              label, st.skeletons, readable, readable ? 100.0 * st.skeletons / readable : 0.0, st.human);
  std::printf("[%s] K: min %.0f, p25 %.0f, median %.0f, p75 %.0f, max %.0f\n", label, pct(st.ks, 0), pct(st.ks, 0.25),
              pct(st.ks, 0.5), pct(st.ks, 0.75), st.ks.empty() ? 0.0 : st.ks.back() * 1.0);
  std::map<int, int> hist;
  for (int k : st.ks) hist[std::min(k / 5 * 5, 60)]++;
  std::printf("[%s] K histogram:", label);
  for (const auto& [b, n] : hist) std::printf(" %d-%d:%d", b, b + 4, n);
  std::printf("\n[%s] rig time ms: median %.1f, p95 %.1f, max %.1f\n", label, pct(ms, 0.5), pct(ms, 0.95),
              ms.empty() ? 0.0 : ms.back());
  for (const auto& m : st.failures) std::printf("[%s] failure: %s\n", label, m.c_str());
  return st;
}

void expect_rate(const CorpusStats& st, double rate, double skeleton_rate) {
  if (st.files == 0) GTEST_SKIP() << "clipart folder not installed";
  EXPECT_GE(st.ok, rate * st.files) << st.ok << " of " << st.files;
  EXPECT_GE(st.skeletons, skeleton_rate * (st.files - st.unreadable)) << st.skeletons << " of " << st.files - st.unreadable;
}

#ifdef ANICLIPART_RIG_FULL_CORPUS
TEST(RigCorpus, OpenclipartPeopleAnimalsAll) {
  expect_rate(run_corpus(test::openclipart_sample(100000), "openclipart"), 0.95, 0.95);
}
TEST(RigCorpus, Twemoji200) { expect_rate(run_corpus(test::twemoji_sample(200), "twemoji"), 0.95, 0.95); }
#else
TEST(RigCorpus, OpenclipartSample10) { expect_rate(run_corpus(test::openclipart_sample(10), "openclipart"), 0.9, 0.8); }
TEST(RigCorpus, TwemojiSample10) { expect_rate(run_corpus(test::twemoji_sample(10), "twemoji"), 0.9, 0.8); }
#endif

}  // namespace
}  // namespace aniclipart::rig
