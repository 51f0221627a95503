// Keypoint and skeleton files in AniClipart's formats (`*_keypoint.svg`, `*_skeleton.txt`) and
// COCO-17 poses from pose detectors (JSON). Points in the file's own user units unless said.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::rig {

/// Keypoints read from a file, in the file's user units.
struct KeypointFile {
  std::vector<svg::Vec2> points;  ///< #K by 2
  double view_width = 0, view_height = 0;  ///< the file's viewBox (or width/height) size; 0 if absent
  double view_x = 0, view_y = 0;           ///< viewBox origin
};

/// Parses a keypoint SVG: the centres (cx, cy) of its <circle> elements in document order; circles
/// inside XML comments are not elements and so are skipped. Throws input_error(file, …) for XML
/// errors, a missing or non-numeric cx/cy, a circle under a transform, or no circle at all.
KeypointFile read_keypoint_svg_string(const std::string& text, const std::string& file = "");
KeypointFile read_keypoint_svg_file(const std::string& path);

/// Maps points given in a frame (origin x0, y0; size w × h, e.g. a keypoint file's viewBox that
/// matches the clipart's) onto the normalized N × N canvas the way svg::normalize maps the
/// clipart: uniform scale N / max(w, h) about the frame's centre, which lands at (N/2, N/2).
std::vector<svg::Vec2> frame_to_canvas(const std::vector<svg::Vec2>& points, double x0, double y0, double w, double h,
                                       double canvas_size);

/// Parses a skeleton file: one bone "i j" (0-based keypoint indices) a line; blank lines and lines
/// starting with '#' are ignored. Throws input_error(file, …) naming the line for anything else, for
/// i == j, and — when keypoint_count ≥ 0 — for indices outside [0, keypoint_count). Duplicate bones
/// (either order) are dropped. Returns #B by 2, each pair as written.
std::vector<std::array<int, 2>> read_skeleton_string(const std::string& text, int keypoint_count,
                                                     const std::string& file = "");
std::vector<std::array<int, 2>> read_skeleton_file(const std::string& path, int keypoint_count);

/// Writes keypoints as AniClipart does: <circle fill="black" r="4.4" cx cy/> in index order inside
/// <svg viewBox="0 0 width height">; coordinates as given (canvas pixels for an exported rig).
std::string keypoint_svg_string(const std::vector<svg::Vec2>& points, double width, double height);
/// "i j\n" per bone.
std::string skeleton_string(const std::vector<std::array<int, 2>>& bones);

/// A pose from a detector's JSON, reduced to AniClipart's 13-point human layout: the 5 COCO face
/// points (nose, eyes, ears) are merged into their mean at index 0, then shoulders, elbows, wrists,
/// hips, knees, ankles (left, right). Bones: the standard 14 of reference-implementation.md §6.2.
struct Pose13 {
  std::vector<svg::Vec2> points;           ///< 13 by 2, file units
  std::vector<std::array<int, 2>> bones;   ///< 14 by 2
};

/// Accepts: a flat list of 51 (x, y, score) or 34 (x, y) numbers; a list of 17 [x, y] or [x, y, s];
/// an object with "keypoints" holding either; a list of such objects (the one with the highest
/// "score" is used); or {"instance_info": [...]} / {"predictions": [[...]]} wrappers holding them.
/// Throws input_error(file, …) for anything else or for non-finite coordinates.
Pose13 read_coco_pose_string(const std::string& text, const std::string& file = "");
Pose13 read_coco_pose_file(const std::string& path);

/// Merges 17 COCO keypoints (#17 by 2) into the 13-point layout (face = mean of points 0–4).
Pose13 merge_coco17(const std::vector<svg::Vec2>& coco17);

}  // namespace aniclipart::rig
