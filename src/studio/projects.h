// Studio projects: an uploaded clipart, its rig settings and rig.json, and live posing (ARAP/LBS on the
// project's mesh, deformers cached per rig). JSON views as docs/studio.md describes. Private to the studio.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "aniclipart/svg/scene.h"
#include "studio/workspace.h"

namespace aniclipart::studio {

/// The automatic rig's settings (as `aniclipart rig`).
struct RigSettings {
  std::string rig_template = "auto";  ///< auto | human | none
  double max_area = 30, min_angle = 20, rho = 0.75;
};

/// Keypoints and bones edited by hand (canvas pixels).
struct EditedRig {
  std::vector<svg::Vec2> keypoints;
  std::vector<std::array<int, 2>> bones;
  std::vector<std::string> names;  ///< empty, or one per keypoint
};

class ProjectStore {
 public:
  explicit ProjectStore(const Workspace& workspace) : ws_(workspace) {}

  /// A new project from uploaded bytes (PNG by its signature, else it must be an SVG document) named after
  /// `name`, rigged automatically. Throws input_error naming the upload for empty, unreadable or unriggable
  /// files; nothing is left on disk then. @return the project view.
  nlohmann::json create(const std::string& bytes, const std::string& name);
  /// {"projects": [{"id", "name", "kind"}…]}, newest first.
  nlohmann::json list() const;
  /// The project view: id, name, kind, canvas, settings, rig (keypoints, names, bones, template, layer
  /// meshes, warnings, notes), image_rect for PNGs. Error(BadInput) for an unknown id.
  nlohmann::json view(const std::string& id) const;
  /// The clipart to display: the normalized scene SVG (canvas coordinates) or the PNG; sets content_type.
  std::string source(const std::string& id, std::string& content_type) const;
  /// Re-rigs with `settings`: automatic keypoints, or the edited ones when given. On a rig error the old
  /// rig stays and the error propagates. @return the project view.
  nlohmann::json rig(const std::string& id, const RigSettings& settings, const std::optional<EditedRig>& edited);
  /// The project's rig.json text.
  std::string rig_json(const std::string& id) const;
  /// Replaces the rig by an uploaded rig.json (validated as `animate --rig` reads it). @return the view.
  nlohmann::json put_rig_json(const std::string& id, const std::string& text);
  /// Deforms the clipart to `keypoints` (#K canvas px) with "arap" or "lbs": {"svg"|"png", "layers", "ms"}.
  nlohmann::json pose(const std::string& id, const std::vector<svg::Vec2>& keypoints, const std::string& method);
  /// The files a run needs: the source clipart and the rig.json (Error(BadInput) for an unknown project).
  std::string source_path(const std::string& id) const;
  std::string rig_path(const std::string& id) const;

  struct PoseState;

 private:
  std::filesystem::path existing_dir(const std::string& id) const;
  // The cached deformers of `id` for rig.json text `text` (rebuilt when the rig changed).
  std::shared_ptr<PoseState> pose_state(const std::string& id, const std::string& text);
  // Builds the ARAP deformer of the current rig ahead of the first pose request.
  void warm_pose(const std::string& id);
  std::mutex& project_mutex(const std::string& id);
  const Workspace& ws_;
  std::mutex mu_;
  std::map<std::string, std::unique_ptr<std::mutex>> locks_;
  std::map<std::string, std::shared_ptr<PoseState>> poses_;
};

}  // namespace aniclipart::studio
