// The studio's workspace on disk: projects/<id>/ (source.svg|source.png, rig.json, project.json) and
// runs/<id>/ (an animate run folder plus studio.json). Every path the server touches is built here from
// validated ids, so no request can name a file outside the workspace. Private to the studio module.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace aniclipart::studio {

/// An id that names no project or run (HTTP 404).
struct NotFound : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A fresh id: `prefix` then 10 random lowercase hex digits ("p3f9a…" for projects, "r…" for runs).
std::string new_id(char prefix);

/// True for ids new_id(prefix) makes (exactly that alphabet and length): anything else, including
/// "..", "/", "%2e", is rejected before a path is formed.
bool valid_id(const std::string& id, char prefix);

/// A display name from an uploaded file name: its last path component, control characters and
/// quotes removed, at most 80 bytes; "clipart" when nothing is left.
std::string display_name(const std::string& raw);

class Workspace {
 public:
  /// Creates root/projects and root/runs. Throws input_error(root, …) when that fails.
  explicit Workspace(const std::filesystem::path& root);
  const std::filesystem::path& root() const { return root_; }
  /// root/projects/<id> (id validated: NotFound otherwise; not checked to exist).
  std::filesystem::path project_dir(const std::string& id) const;
  /// root/runs/<id> (id validated likewise).
  std::filesystem::path run_dir(const std::string& id) const;
  std::filesystem::path projects_root() const { return root_ / "projects"; }
  std::filesystem::path runs_root() const { return root_ / "runs"; }

 private:
  std::filesystem::path root_;
};

}  // namespace aniclipart::studio
