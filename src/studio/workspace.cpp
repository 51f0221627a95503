#include "studio/workspace.h"

#include <random>

#include "aniclipart/core/error.h"

namespace fs = std::filesystem;

namespace aniclipart::studio {

namespace {
constexpr size_t kIdDigits = 10;
}  // namespace

std::string new_id(char prefix) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  static const char* hex = "0123456789abcdef";
  std::string id(1, prefix);
  for (size_t i = 0; i < kIdDigits; ++i) id += hex[rng() % 16];
  return id;
}

bool valid_id(const std::string& id, char prefix) {
  if (id.size() != kIdDigits + 1 || id[0] != prefix) return false;
  for (size_t i = 1; i < id.size(); ++i) {
    const char c = id[i];
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

std::string display_name(const std::string& raw) {
  std::string base = raw;
  const auto slash = base.find_last_of("/\\");
  if (slash != std::string::npos) base = base.substr(slash + 1);
  std::string out;
  for (unsigned char c : base) {
    if (c < 0x20 || c == 0x7f || c == '"' || c == '\'' || c == '<' || c == '>' || c == '`') continue;
    out += static_cast<char>(c);
    if (out.size() >= 80) break;
  }
  while (!out.empty() && (out.front() == '.' || out.front() == ' ')) out.erase(out.begin());
  return out.empty() ? "clipart" : out;
}

Workspace::Workspace(const fs::path& root) : root_(fs::absolute(root).lexically_normal()) {
  std::error_code ec;
  fs::create_directories(root_ / "projects", ec);
  if (!ec) fs::create_directories(root_ / "runs", ec);
  if (ec) throw input_error(root_.string(), "cannot create the studio workspace: " + ec.message());
}

fs::path Workspace::project_dir(const std::string& id) const {
  if (!valid_id(id, 'p')) throw NotFound("no project " + display_name(id.substr(0, 40)));
  return root_ / "projects" / id;
}

fs::path Workspace::run_dir(const std::string& id) const {
  if (!valid_id(id, 'r')) throw NotFound("no run " + display_name(id.substr(0, 40)));
  return root_ / "runs" / id;
}

}  // namespace aniclipart::studio
