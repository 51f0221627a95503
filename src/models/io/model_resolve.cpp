// Model resolution: directory, $ANICLIPART_MODEL, Hugging Face hub cache layout.
#include "aniclipart/models/io/model_resolve.h"

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "aniclipart/core/error.h"

namespace fs = std::filesystem;

namespace aniclipart::models {
namespace {

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}
bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

std::vector<fs::path> hub_cache_dirs() {
  std::vector<fs::path> dirs;
  if (!env("HF_HUB_CACHE").empty()) dirs.emplace_back(env("HF_HUB_CACHE"));
  if (!env("HUGGINGFACE_HUB_CACHE").empty()) dirs.emplace_back(env("HUGGINGFACE_HUB_CACHE"));
  if (!env("HF_HOME").empty()) dirs.push_back(fs::path(env("HF_HOME")) / "hub");
  if (!env("XDG_CACHE_HOME").empty()) dirs.push_back(fs::path(env("XDG_CACHE_HOME")) / "huggingface" / "hub");
  if (!env("HOME").empty()) dirs.push_back(fs::path(env("HOME")) / ".cache" / "huggingface" / "hub");
  return dirs;
}

bool looks_like_repo_id(const std::string& s) {
  const auto slash = s.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= s.size() || s.find('/', slash + 1) != std::string::npos)
    return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' || c == '/' || c == '@'))
      return false;
  return true;
}

std::string read_trimmed(const fs::path& p) {
  std::ifstream in(p);
  std::string s;
  std::getline(in, s);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

ResolvedModel finish(const fs::path& dir, std::string how, std::vector<std::string> searched) {
  ResolvedModel m;
  m.root = dir.string();
  m.how = std::move(how);
  m.searched = std::move(searched);
  m.is_pipeline = is_file(dir / "model_index.json");
  if (!m.is_pipeline && !is_file(dir / "config.json"))
    throw input_error(m.root, "not a model folder: it has neither model_index.json (diffusers pipeline) nor config.json");
  return m;
}

}  // namespace

ResolvedModel resolve_model(const std::string& spec_in) {
  std::vector<std::string> searched;
  std::string spec = spec_in;
  std::string how = "directory";
  if (spec.empty()) {
    spec = env("ANICLIPART_MODEL");
    searched.push_back("$ANICLIPART_MODEL");
    if (spec.empty())
      throw input_error("", "no model given: pass --model DIR or a Hugging Face repo id, or set $ANICLIPART_MODEL");
    how = "$ANICLIPART_MODEL";
  }
  searched.push_back(spec);
  if (is_dir(spec)) return finish(spec, how, searched);
  if (looks_like_repo_id(spec)) {
    std::string repo = spec, revision = "main";
    if (auto at = repo.find('@'); at != std::string::npos) {
      revision = repo.substr(at + 1);
      repo = repo.substr(0, at);
    }
    const std::string how_prefix = how == "directory" ? "" : how + ": ";
    std::string folder = "models--" + repo;
    folder.replace(folder.find('/'), 1, "--");
    for (const fs::path& cache : hub_cache_dirs()) {
      const fs::path base = cache / folder;
      searched.push_back(base.string());
      if (!is_dir(base / "snapshots")) continue;
      std::string rev = is_file(base / "refs" / revision) ? read_trimmed(base / "refs" / revision) : revision;
      if (is_dir(base / "snapshots" / rev)) return finish(base / "snapshots" / rev, how_prefix + "Hugging Face cache " + base.string(), searched);
      // No ref: accept the only snapshot there is.
      std::vector<fs::path> snaps;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(base / "snapshots", ec))
        if (e.is_directory()) snaps.push_back(e.path());
      if (snaps.size() == 1 && revision == "main")
        return finish(snaps[0], how_prefix + "Hugging Face cache " + base.string(), searched);
    }
  }
  std::string msg = "model not found; looked at:";
  for (const auto& s : searched) msg += "\n  " + s;
  msg += "\n(give a model directory, or a Hugging Face repo id already in the hub cache; nothing is downloaded)";
  throw input_error(spec, msg);
}

std::string component_dir(const ResolvedModel& model, const std::string& component) {
  const fs::path sub = fs::path(model.root) / component;
  if (model.is_pipeline || is_dir(sub)) return sub.string();
  return model.root;
}

void require_files(const std::string& dir, const std::vector<std::string>& required, const std::string& what) {
  std::vector<std::string> missing;
  for (const auto& entry : required) {
    bool found = false;
    size_t start = 0;
    while (start <= entry.size()) {
      size_t bar = entry.find('|', start);
      if (bar == std::string::npos) bar = entry.size();
      if (is_file(fs::path(dir) / entry.substr(start, bar - start))) found = true;
      start = bar + 1;
    }
    if (!found) missing.push_back(entry);
  }
  if (missing.empty()) return;
  std::string msg = str_cat("incomplete ", what, ": missing");
  for (size_t i = 0; i < missing.size(); ++i) msg += (i ? ", " : " ") + missing[i];
  throw input_error(dir, msg);
}

}  // namespace aniclipart::models
