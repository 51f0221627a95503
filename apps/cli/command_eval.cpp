// `aniclipart eval anim.json… --prompt "…" --clip DIR --xclip DIR [--json] [--size 224]`: the paper's five
// evaluation numbers (CLIP visual identity, X-CLIP text–video alignment, motion vibrancy, temporal
// consistency, geometric deviation), and `aniclipart eval motion anim.json… [--json]`: the vector metrics
// only. Both take animation files or folders of runs (every anim.json below) and print one table.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/playback.h"
#include "aniclipart/core/error.h"
#include "aniclipart/eval/animation_metrics.h"
#include "aniclipart/eval/clip_scores.h"
#include "commands.h"

namespace aniclipart::cli {
namespace {

namespace fs = std::filesystem;

struct EvalMotionArgs {
  std::vector<std::string> inputs;
  bool json = false, summary = false;
};

// Mean and median of the finite values (NaN when there are none).
std::pair<double, double> mean_median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return {NAN, NAN};
  double sum = 0;
  for (double x : v) sum += x;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return {sum / static_cast<double>(n), n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2])};
}

// The summary rows of a table: per column (key → values) the mean and the median.
nlohmann::json summary_of(const nlohmann::json& rows, const std::vector<std::string>& keys) {
  nlohmann::json mean = nlohmann::json::object(), median = nlohmann::json::object();
  for (const auto& k : keys) {
    std::vector<double> v;
    for (const auto& r : rows) v.push_back(r.contains(k) && r[k].is_number() ? r[k].get<double>() : NAN);
    const auto [m, md] = mean_median(v);
    mean[k] = std::isfinite(m) ? nlohmann::json(m) : nlohmann::json(nullptr);
    median[k] = std::isfinite(md) ? nlohmann::json(md) : nlohmann::json(nullptr);
  }
  return {{"items", rows}, {"count", rows.size()}, {"mean", mean}, {"median", median}};
}

double num(const nlohmann::json& j, const char* k) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN; }

// anim.json files named directly, and every */anim.json (recursively, sorted) of a folder.
std::vector<std::string> animation_files(const std::vector<std::string>& inputs) {
  std::vector<std::string> out;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (auto it = fs::recursive_directory_iterator(in, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
        if (it->is_regular_file() && it->path().filename() == "anim.json") found.push_back(it->path().string());
      if (ec) throw input_error(in, str_cat("cannot list the folder: ", ec.message()));
      if (found.empty()) throw input_error(in, "no anim.json under this folder");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else {
      out.push_back(in);
    }
  }
  return out;
}

void run_eval_motion(const EvalMotionArgs& a) {
  const std::vector<std::string> files = animation_files(a.inputs);
  nlohmann::json rows = nlohmann::json::array();
  std::vector<eval::MotionMetrics> metrics;
  for (const auto& f : files) {
    const anim::Animation an = anim::read_animation(f);
    const eval::MotionMetrics m = eval::animation_motion_metrics(anim::play(an, f));
    metrics.push_back(m);
    rows.push_back({{"file", f},
                    {"motion_vibrancy", m.motion_vibrancy},
                    {"temporal_consistency", m.temporal_consistency},
                    {"geometric_deviation", std::isnan(m.geometric_deviation) ? nlohmann::json(nullptr)
                                                                               : nlohmann::json(m.geometric_deviation)},
                    {"frames", m.frames},
                    {"keypoints", m.keypoints},
                    {"points", m.points}});
  }
  const std::vector<std::string> keys{"motion_vibrancy", "temporal_consistency", "geometric_deviation"};
  if (a.json) {
    std::cout << (a.summary ? summary_of(rows, keys) : rows.size() == 1 ? rows[0] : rows).dump(2) << "\n";
    return;
  }
  // "↑"/"↓" are 3 bytes but 1 column: header widths are 2 more than the number columns.
  int name_w = 9;
  for (const auto& f : files) name_w = std::max(name_w, static_cast<int>(f.size()));
  std::printf("%-*s %18s %22s %22s\n", name_w, "animation", "vibrancy (px)↑", "temporal cons. (px)↓",
              "geom. dev. (rad/px)↓");
  for (size_t i = 0; i < files.size(); ++i)
    std::printf("%-*s %16.4f %20.4f %20.6f\n", name_w, files[i].c_str(), metrics[i].motion_vibrancy,
                metrics[i].temporal_consistency, metrics[i].geometric_deviation);
  if (files.size() > 1) {
    const nlohmann::json s = summary_of(rows, keys);
    for (const char* which : {"mean", "median"})
      std::printf("%-*s %16.4f %20.4f %20.6f\n", name_w, (std::string(which) + " of " + std::to_string(files.size())).c_str(),
                  num(s[which], "motion_vibrancy"), num(s[which], "temporal_consistency"),
                  num(s[which], "geometric_deviation"));
  }
}

struct EvalArgs {
  std::vector<std::string> inputs;
  std::string prompt, clip, xclip, xclip_text = "conditioned";
  int size = 224;
  bool json = false, summary = false;
};

// The prompt of an animation: --prompt, else its settings' "prompt" (written by `aniclipart animate`).
std::string animation_prompt(const anim::Animation& an, const std::string& given) {
  if (!given.empty()) return given;
  const nlohmann::json s = nlohmann::json::parse(an.settings_json, nullptr, /*allow_exceptions=*/false);
  if (s.is_object() && s.contains("prompt") && s["prompt"].is_string()) return s["prompt"].get<std::string>();
  return "";
}

nlohmann::json number_or_null(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

std::string cell(double v, int width, int precision) {
  char buf[64];
  if (std::isnan(v)) std::snprintf(buf, sizeof buf, "%*s", width, "-");
  else std::snprintf(buf, sizeof buf, "%*.*f", width, precision, v);
  return buf;
}

void run_eval(const EvalArgs& a) {
  if (a.inputs.empty()) throw usage_error("eval: give anim.json files or folders of runs (or use `eval motion`)");
  eval::XClipText which = eval::XClipText::Conditioned;
  if (a.xclip_text == "plain") which = eval::XClipText::Plain;
  else if (a.xclip_text != "conditioned")
    throw usage_error("--xclip-text must be conditioned or plain, got '" + a.xclip_text + "'");
  const std::vector<std::string> files = animation_files(a.inputs);
  // Models first, so that a bad folder fails before any work.
  std::unique_ptr<eval::ClipScorer> clip;
  std::unique_ptr<eval::XClipScorer> xclip;
  if (!a.clip.empty()) clip = std::make_unique<eval::ClipScorer>(eval::load_clip_scorer(a.clip));
  if (!a.xclip.empty()) xclip = std::make_unique<eval::XClipScorer>(eval::load_xclip_scorer(a.xclip));

  nlohmann::json rows = nlohmann::json::array();
  struct Row {
    double identity, alignment;
    eval::MotionMetrics m;
  };
  std::vector<Row> table;
  for (const auto& f : files) {
    const anim::Animation an = anim::read_animation(f);
    const anim::Playback pb = anim::play(an, f);
    Row r{NAN, NAN, eval::animation_motion_metrics(pb)};
    const std::string prompt = animation_prompt(an, a.prompt);
    if (clip || xclip) {
      const std::vector<imageio::ImageRgba8> frames = anim::render_frames(pb, a.size, a.size, std::nullopt);
      if (clip) r.identity = eval::visual_identity(clip->model, clip->processor, frames);
      if (xclip) {
        if (prompt.empty())
          throw input_error(f, "no prompt for the X-CLIP alignment: pass --prompt (the animation's settings have none)");
        r.alignment = eval::text_video_alignment(xclip->model, xclip->tokenizer, xclip->processor, frames, prompt, which);
      }
    }
    table.push_back(r);
    rows.push_back({{"file", f},
                    {"prompt", prompt.empty() ? nlohmann::json(nullptr) : nlohmann::json(prompt)},
                    {"clip_identity", number_or_null(r.identity)},
                    {"xclip_alignment", number_or_null(r.alignment)},
                    {"motion_vibrancy", r.m.motion_vibrancy},
                    {"temporal_consistency", r.m.temporal_consistency},
                    {"geometric_deviation", number_or_null(r.m.geometric_deviation)},
                    {"frames", r.m.frames},
                    {"keypoints", r.m.keypoints},
                    {"points", r.m.points}});
  }
  const std::vector<std::string> keys{"clip_identity", "xclip_alignment", "motion_vibrancy", "temporal_consistency",
                                      "geometric_deviation"};
  if (a.json) {
    std::cout << (a.summary ? summary_of(rows, keys) : rows.size() == 1 ? rows[0] : rows).dump(2) << "\n";
    return;
  }
  // One row per run; the first column as wide as the longest path ("↑"/"↓" are 3 bytes, 1 column).
  int name_w = 9;
  for (const auto& f : files) name_w = std::max(name_w, static_cast<int>(f.size()));
  std::printf("%-*s %16s %17s %17s %23s %23s\n", name_w, "animation", "CLIP identity↑", "X-CLIP align.↑",
              "vibrancy (px)↑", "temporal cons. (px)↓", "geom. dev. (rad/px)↓");
  for (size_t i = 0; i < files.size(); ++i) {
    const Row& r = table[i];
    std::printf("%-*s %s %s %s %s %s\n", name_w, files[i].c_str(), cell(r.identity, 14, 4).c_str(),
                cell(r.alignment, 15, 4).c_str(), cell(r.m.motion_vibrancy, 15, 4).c_str(),
                cell(r.m.temporal_consistency, 21, 4).c_str(), cell(r.m.geometric_deviation, 21, 6).c_str());
  }
  if (files.size() > 1) {  // the paper-table rows
    const nlohmann::json s = summary_of(rows, keys);
    for (const char* which : {"mean", "median"}) {
      const nlohmann::json& m = s[which];
      std::printf("%-*s %s %s %s %s %s\n", name_w, (std::string(which) + " of " + std::to_string(files.size())).c_str(),
                  cell(num(m, "clip_identity"), 14, 4).c_str(), cell(num(m, "xclip_alignment"), 15, 4).c_str(),
                  cell(num(m, "motion_vibrancy"), 15, 4).c_str(), cell(num(m, "temporal_consistency"), 21, 4).c_str(),
                  cell(num(m, "geometric_deviation"), 21, 6).c_str());
    }
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "eval", "evaluate animations: CLIP visual identity, X-CLIP text-video alignment and the vector motion metrics");
  cmd->require_subcommand(0, 1);
  auto args = std::make_shared<EvalArgs>();
  cmd->add_option("anim", args->inputs, "anim.json files, or folders of runs (every anim.json below; one table)");
  cmd->add_option("--prompt", args->prompt, "the text prompt (default: the \"prompt\" of each animation's settings)");
  cmd->add_option("--clip", args->clip,
                  "CLIP ViT-B/32 folder (openai/clip-vit-base-patch32: config.json, model.safetensors, "
                  "preprocessor_config.json) for the visual identity");
  cmd->add_option("--xclip", args->xclip,
                  "X-CLIP B/32 folder (microsoft/xclip-base-patch32: config.json, model.safetensors, "
                  "preprocessor_config.json, vocab.json, merges.txt) for the text-video alignment");
  cmd->add_option("--size", args->size, "render size of the frames in pixels (square, canvas scaled to fit)")
      ->check(CLI::Range(8, 4096))
      ->capture_default_str();
  cmd->add_option("--xclip-text", args->xclip_text,
                  "X-CLIP text embedding: conditioned (the model's video-conditioned prompts) | plain (get_text_features)")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "print JSON (an object for one animation, else an array) instead of a table");
  cmd->add_flag("--summary", args->summary, "with --json: {items, count, mean, median} (the table always ends with them)");
  auto margs = std::make_shared<EvalMotionArgs>();
  CLI::App* motion = cmd->add_subcommand(
      "motion", "motion vibrancy, temporal consistency and geometric deviation (the paper's vector metrics)");
  motion->add_option("anim", margs->inputs, "anim.json files, or folders of runs (every anim.json below)")->required();
  motion->add_flag("--json", margs->json, "print JSON instead of a table");
  motion->add_flag("--summary", margs->summary, "with --json: {items, count, mean, median} (the table always ends with them)");
  motion->callback([margs] { run_eval_motion(*margs); });
  cmd->callback([args, motion] {
    if (motion->parsed()) {
      if (!args->inputs.empty()) throw usage_error("eval motion: put the animation files after `motion`");
      return;
    }
    run_eval(*args);
  });
}

}  // namespace aniclipart::cli
