// A rigged clipart: the rig (rig.json) together with the scene whose paths it deforms. The "bound
// scene" is the rig's scene (paints, z-order from "scene_svg") with the rig's bound contours as its
// path points, so its points are exactly the points the rig binds. Canvas pixels, x right, y down.
// Plain C++ (no LibTorch).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aniclipart/rig/rig.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::anim {

struct RiggedClipart {
  rig::Rig rig;
  std::string rig_json;     ///< the rig document (format "aniclipart-rig"), as read or written
  std::string scene_svg;    ///< the normalized scene the rig was made from (paints, z-order)
  svg::Scene scene;         ///< the bound scene: scene_svg's paths with the rig's bound contours
  /// scene_order[i] = index into the rig's binding order (rig.contours flattened) of the i-th point of
  /// `scene` in scene order (paths, contours, points). #P entries (none for a bitmap rig).
  std::vector<int64_t> scene_order;
};

/// One layer's handles: for each, its global keypoint index and its mesh vertex.
struct LayerHandles {
  std::vector<int64_t> keypoints;  ///< into rig.keypoints
  std::vector<int64_t> vertices;   ///< into the layer's mesh.vertices
};

/// Layer `layer` of `rig`'s handles, checked. Throws input_error(file, …) naming the layer when
/// keypoint_indices and keypoint_vertices differ in length or an entry is out of range.
LayerHandles layer_handles(const rig::Rig& rig, size_t layer, const std::string& file);

/// Throws input_error(file, …) unless every binding refers to an existing layer and triangle.
void check_bindings(const rig::Rig& rig, const std::string& file);

/// Parses a rig.json document (rig::rig_from_json) and builds its bound scene from "scene_svg".
/// Throws input_error(file, …) when the document is malformed, has no "scene_svg", or its contours
/// refer to paths the scene does not have.
RiggedClipart rigged_from_json(const std::string& rig_json, const std::string& file);

/// The bound scene of `rig` for the normalized scene `scene_svg` (see RiggedClipart::scene). A
/// bitmap rig (rig::is_bitmap_rig) has no paths: its scene is empty (canvas size only) and
/// `scene_svg` is ignored.
/// Throws input_error(file, …) on a mismatch between the rig and the scene.
RiggedClipart make_rigged(const rig::Rig& rig, const std::string& scene_svg, const std::string& file);

}  // namespace aniclipart::anim
