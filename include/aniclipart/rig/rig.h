// rig::Rig — the result of rigging a normalized scene: keypoints and bones, one mesh per layer with
// the keypoints as vertices, and every path point bound to a triangle. Canvas pixels, x right, y down.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"
#include "aniclipart/rig/bind_points.h"
#include "aniclipart/rig/layers.h"
#include "aniclipart/rig/triangulate.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::rig {

/// One layer's mesh and handles.
struct RigLayer {
  std::string name;
  std::vector<int> paths;              ///< indices into the scene's paths, ascending
  std::vector<int> keypoint_indices;   ///< indices into Rig::keypoints used as this layer's handles
  std::vector<int> keypoint_vertices;  ///< mesh vertex of each of those keypoints
  Mesh mesh;
};

/// What a rig was made from: an SVG (paths bound to the mesh) or a PNG (a texture carried by the mesh).
enum class SourceKind { Svg, Png };

/// A bitmap rig's source image at full resolution and where it lies on the canvas.
struct BitmapSource {
  imageio::ImageRgba8 image;     ///< straight RGBA8, the PNG as read (the warp's texture)
  double texture_scale = 1;      ///< texture pixels per canvas pixel
  double texture_offset_x = 0;   ///< texture pixel coordinates of the canvas origin:
  double texture_offset_y = 0;   ///< texture point = canvas point · texture_scale + offset
};

struct Rig {
  SourceKind source_kind = SourceKind::Svg;     ///< Png: `bitmap` holds the image; no contours/bindings
  BitmapSource bitmap;                          ///< only for source_kind == Png
  double width = 0, height = 0;                 ///< canvas size
  std::vector<svg::Vec2> keypoints;             ///< #K by 2
  std::vector<std::array<int, 2>> bones;        ///< #B by 2
  double min_angle = 20, max_area = 30;         ///< the mesh quality bounds asked for
  bool automatic = true;                        ///< keypoints detected (true) or given (false)
  bool subdivided = false;                      ///< path segments were split at mesh edges
  std::string rig_template = "none";            ///< how the keypoints were placed: "human" (the 13-point person
                                                ///< template), "none" (template-free), "given" (files), "pose" (COCO pose)
  std::vector<std::string> keypoint_names;      ///< #K names ("head", "left_elbow", …), or empty when unnamed
  std::vector<RigLayer> layers;                 ///< at least one
  std::vector<svg::Contour> contours;           ///< the bound contours, all paths in order (after subdivision)
  std::vector<int> contour_path;                ///< path index of each contour
  std::vector<PointBinding> bindings;           ///< one per point of `contours`, in order
  std::vector<std::string> warnings;            ///< repairs made and templates refused, one line each
  std::vector<std::string> notes;               ///< how the keypoints were chosen (template decision), one line each
};

/// Which keypoint layout automatic rigs use: the person template when the silhouette has a person's
/// layout (Auto), always tried (Human: a warning says why when it cannot be fitted), or never (None).
enum class RigTemplate { Auto, Human, None };

/// "auto", "human" or "none" → RigTemplate; throws usage_error naming the accepted values otherwise.
RigTemplate rig_template_from_name(const std::string& name);
/// The name of a RigTemplate ("auto", "human", "none").
std::string rig_template_name(RigTemplate t);

struct RigOptions {
  double rho = 0.75;             ///< simplification strength: a skeleton branch keeps a bend deviating more than
                                 ///< rho × the local inscribed radius from its chord (larger → fewer keypoints)
  RigTemplate rig_template = RigTemplate::Auto;  ///< automatic rigs: person template (docs/rigging.md)
  double min_angle = 20;         ///< mesh minimum angle, degrees
  double max_area = 30;          ///< mesh maximum triangle area, canvas px²
  double raster_scale = 2;       ///< silhouette rendered at this × the canvas
  double skeleton_epsilon = 2.5; ///< Douglas–Peucker ε for the skeleton outline, canvas px (official: 5 at 512)
  double mesh_epsilon = 0.5;     ///< Douglas–Peucker ε for the mesh outline, canvas px (official: 1 at 512)
  double min_region_area = 4;    ///< silhouette regions and holes smaller than this (px²) get no skeleton / are filled
  double keypoint_tolerance = 3; ///< given keypoints up to this far outside the silhouette are enclosed (px)
  int max_keypoints = 60;        ///< automatic rigs: ρ is raised until K ≤ this
  bool subdivide = false;        ///< split path segments at mesh edges before binding
  double bitmap_canvas = 256;    ///< bitmap rigs: the square canvas (px) the image's longer side is fitted into
  double alpha_threshold = 0.5;  ///< bitmap rigs: alpha above this is the silhouette
};

/// Given keypoints (instead of automatic detection): positions, bones, and optionally layers.
struct KeypointInput {
  std::vector<svg::Vec2> keypoints;       ///< #K by 2, canvas pixels
  std::vector<std::array<int, 2>> bones;  ///< #B by 2 (may be empty)
  std::vector<std::string> names;         ///< #K keypoint names, or empty
  std::string rig_template = "none";      ///< "human", "none", "given" or "pose" (Rig::rig_template)
  std::vector<std::string> notes;         ///< why a template was or was not used (become Rig::notes)
  std::vector<std::string> warnings;      ///< a template asked for and refused, with why (become Rig::warnings)
};

/// Rigs `scene` (normalized: canvas pixels). `keypoints` null → automatic keypoints
/// (detect_keypoints; every mesh part then holds one skeleton). `layers` empty → one layer with all paths;
/// otherwise each layer is outlined, meshed and bound on its own (layers without keypoint indices
/// get their keypoints detected, or, with given keypoints, those inside their outline).
/// Throws input_error(source, …) for empty silhouettes, keypoints outside the shape, coinciding
/// keypoints, bad bone indices, bad layers; never returns a rig with an unbound point.
Rig rig_scene(const svg::Scene& scene, const RigOptions& options, const KeypointInput* keypoints = nullptr,
              const std::vector<LayerSpec>& layers = {}, const std::string& source = "");

/// Rigs a bitmap (straight RGBA8, e.g. imageio::read_png) from its alpha channel. Canvas: a square
/// of `options.bitmap_canvas` px; the image is scaled uniformly so its longer side fills it and is
/// centred (as svg::normalize places an SVG; rig::frame_to_canvas maps image pixels the same way),
/// and kept at full resolution as the texture (Rig::bitmap). Silhouette: alpha > alpha_threshold,
/// sampled bilinearly at raster_scale × the canvas; then the SVG route's stages: keypoints (given,
/// in canvas px, or detected), a mesh outline grown by 3 mask px (1.5 canvas px at raster_scale 2)
/// past the silhouette and traced with ε = mesh_epsilon, so it lies 1–1.5 px outside the 50 %
/// contour and the texture's transparent border carries the edge when warping; the quality mesh
/// with the keypoints as vertices. Always one layer ("all", no paths); no contours or bindings.
/// Throws input_error(source, …) for an empty image, one without transparency (every pixel
/// opaque: no alpha to take a silhouette from), a fully transparent one, and the keypoint errors
/// of rig_scene.
Rig rig_bitmap(const imageio::ImageRgba8& image, const RigOptions& options, const KeypointInput* keypoints = nullptr,
               const std::string& source = "");

/// True for rigs made from a bitmap (rig_bitmap, or rig.json with "source": {"kind": "png"}).
inline bool is_bitmap_rig(const Rig& rig) { return rig.source_kind == SourceKind::Png; }

/// Automatic keypoints and bones of the given paths (empty = all), without meshing: per silhouette
/// part a pruned medial tree (medial_tree.h); the person template (human_template.h) on the figure
/// when `options.rig_template` allows and it fits (13 named keypoints, the official 14 bones), else
/// per part the template-free keypoints (limb ends, junctions, width-relative bends, evenly spaced
/// joints on long straight runs) joined by bones along the tree, each ≥ 95 % inside the part. Parts
/// without a skeleton get three points on their long axis; tiny parts or parts past the K budget
/// get none (the mesh stage ties them to a neighbour). `rig_template`, `names`, `notes` and
/// `warnings` of the result say which layout was used and why. Deterministic.
KeypointInput detect_keypoints(const svg::Scene& scene, const std::vector<int>& paths, const RigOptions& options);

struct Mask;
/// The same from an already rendered silhouette mask (rig/silhouette.h).
KeypointInput keypoints_from_mask(const Mask& mask, const RigOptions& options);

/// All points of the given contours, flattened in order (#P by 2).
std::vector<svg::Vec2> contour_points(const std::vector<svg::Contour>& contours);

}  // namespace aniclipart::rig
