// Medial trees: the straight skeleton of one connected part of a silhouette as a single tree with
// the shape's inscribed radius at every node; spur pruning and junction merging relative to that
// radius; the tree's branches. The template-free keypoints and the human template both start here.
// Canvas pixels, x right, y down.
#pragma once

#include <array>
#include <vector>

#include "aniclipart/rig/outline.h"
#include "aniclipart/rig/silhouette.h"

namespace aniclipart::rig {

/// One 8-connected part of a silhouette mask, with the distance from every pixel to the background.
struct ShapePart {
  Mask mask;                 ///< this part's pixels only (same frame as the source mask)
  std::vector<float> depth;  ///< per mask pixel: Euclidean distance to the nearest background pixel, canvas px
  double area = 0;           ///< canvas px²

  /// Bilinearly interpolated depth at canvas point `p` (0 off the part): the inscribed radius there.
  double radius_at(svg::Vec2 p) const;
  /// True when `p` falls on a foreground pixel of this part.
  bool contains(svg::Vec2 p) const;
  /// Fraction of the segment a–b (sampled every ¼ mask pixel) that falls on this part's pixels, in [0, 1].
  double inside_fraction(svg::Vec2 a, svg::Vec2 b) const;
};

/// The parts of `mask` with area ≥ `min_area` canvas px², by decreasing area (ties: the part whose
/// first pixel in row-major order comes first). A part is an 8-connected component, or with
/// `join_radius` > 0 the union of the components less than about 2 × join_radius mask pixels apart
/// (a head drawn a hair's breadth off the body).
std::vector<ShapePart> split_parts(const Mask& mask, double min_area, int join_radius = 0);

/// A tree embedded in the canvas: node positions, inscribed radius, edges.
struct MedialTree {
  std::vector<svg::Vec2> nodes;           ///< #N by 2
  std::vector<double> radius;             ///< #N, inscribed radius at each node, canvas px
  std::vector<std::array<int, 2>> edges;  ///< #N−1 by 2, i < j, sorted; connected and acyclic

  /// Adjacency lists (#N lists of neighbour indices, ascending).
  std::vector<std::vector<int>> neighbours() const;
};

/// The medial tree of one part: the interior straight skeleton (inner bisectors) of the part's
/// opened mask (or of the mask itself when opening would remove thin parts of it) traced with
/// Douglas–Peucker `epsilon` (canvas px). Coincident nodes are merged; cycles (around holes) are
/// cut at their narrowest edge (maximum spanning tree on the radius); pieces the opening split apart
/// are joined by pixel paths through the shape (by their closest nodes where none exists). A part whose outline has no
/// skeleton gets a single node at its deepest pixel. Never empty for a part with pixels.
/// Deterministic.
MedialTree medial_tree(const ShapePart& part, double epsilon, double min_region_area);

/// Removes insignificant leaf branches, the least significant first, until every leaf branch
/// (leaf … first junction) sticks out of the junction's inscribed circle by at least
/// max(`ratio` × junction radius, `min_length`): protrusion = branch length + leaf radius −
/// junction radius. A tree with two leaves (a path) is left as it is. Keeps one tree.
void prune_spurs(MedialTree& tree, double ratio, double min_length);

/// Joins sibling branches that run side by side without background between them (the straight
/// skeleton splits a wide limb or a dress from a notch at its end, far from where the shape really
/// forks). For every junction and pair of its branches, the branches are walked together by arc
/// length while the segment between their points stays ≥ 98 % inside the part; when that lasts
/// longer than `ratio` × the junction's radius, both prefixes are replaced by their midline and the
/// junction moves to where they part. Repeats until nothing changes. Keeps one tree.
void zip_fused_branches(MedialTree& tree, const ShapePart& part, double ratio);

/// Removes leaves shallower than `min_depth` canvas px (skeleton ends the simplified outline put on or
/// past the shape's edge) until every leaf is at least that deep or two nodes are left.
void trim_shallow_ends(MedialTree& tree, double min_depth);

/// Contracts every path between two junctions (degree ≥ 3) shorter than `ratio` × the larger of
/// their radii into one node, placed at the deepest node of that path. Keeps one tree.
void merge_junctions(MedialTree& tree, double ratio);

/// The tree's branches: maximal paths whose inner nodes have degree 2, each from a node of degree
/// ≠ 2 to another, as node index lists (a single node for a one-node tree). Deterministic order.
std::vector<std::vector<int>> tree_branches(const MedialTree& tree);

/// The nodes of the path from `from` to `to` in the tree, both included.
std::vector<int> tree_path(const MedialTree& tree, int from, int to);

/// Length of a polyline through the given tree nodes, canvas px.
double path_length(const MedialTree& tree, const std::vector<int>& path);

}  // namespace aniclipart::rig
