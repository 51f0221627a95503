// Layers: groups of paths rigged with their own outline, keypoints and mesh (AniClipart's
// `*_layer.json`, reference-implementation.md §8), or derived from the SVG's top-level groups.
#pragma once

#include <string>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::rig {

/// One layer: which paths (0-based indices into scene.paths) and which keypoints it uses.
struct LayerSpec {
  std::string name;
  std::vector<int> paths;             ///< 0-based, ascending
  std::vector<int> keypoint_indices;  ///< 0-based indices into the rig's keypoints, ascending; empty
                                      ///< = detect / assign automatically
};

/// Parses AniClipart's layer JSON: an array of {"layer": name, "path_index": [1-based],
/// "control_index": [1-based]}. Indices are converted to 0-based and sorted. Throws
/// input_error(file, …) for malformed JSON, non-integer or < 1 indices, and — when the counts are
/// ≥ 0 — indices above path_count / keypoint_count, a path in two layers or a path in no layer.
std::vector<LayerSpec> read_layer_json_string(const std::string& text, int path_count, int keypoint_count,
                                              const std::string& file = "");
std::vector<LayerSpec> read_layer_json_file(const std::string& path, int path_count, int keypoint_count);

/// Writes layers in the same format (1-based indices).
std::string layer_json_string(const std::vector<LayerSpec>& layers);

/// One layer per run of consecutive paths sharing the same outermost group (Path::groups[0]; paths
/// outside any group form runs of their own), named after the group id (or "layer<i>"). Paint order
/// is kept, since layers are runs of the paint order. Keypoint indices are left empty.
std::vector<LayerSpec> layers_from_groups(const svg::Scene& scene);

/// Checks that `layers` partitions the scene's paths (each path in exactly one layer) and that the
/// keypoint indices are within [0, keypoint_count). Throws input_error(file, …) naming the problem.
void check_layers(const std::vector<LayerSpec>& layers, int path_count, int keypoint_count, const std::string& file);

}  // namespace aniclipart::rig
