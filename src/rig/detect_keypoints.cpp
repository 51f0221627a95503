// Automatic keypoints of a silhouette: per connected part one medial tree, pruned, then either the
// person template or the template-free keypoints (limb ends, junctions, bends) with bones along
// the tree that stay inside the shape.
#include <algorithm>
#include <cmath>
#include <limits>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/human_template.h"
#include "aniclipart/rig/medial_tree.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/silhouette.h"

namespace aniclipart::rig {

namespace {

// Tuning (docs/rigging.md, stage 2 "Keypoints"); lengths in canvas px.
constexpr double kMinDepth = 0.75;         // skeleton ends shallower than this (on or past the edge) are trimmed
constexpr double kSpurRatio = 0.8;         // a limb end is kept when it sticks out ≥ this × the junction radius
constexpr double kSpurMin = 4.0;           // … and ≥ this many px
constexpr double kJunctionRatio = 1.0;     // junctions closer than this × their radius are one
constexpr double kZipRatio = 3.0;          // sibling branches fused longer than this × the junction radius are joined
constexpr double kBendMin = 2.0;           // a bend deviates ≥ this many px from its chord
constexpr double kMaxBone = 0.6;           // runs longer than this × √(part area) (at ρ 0.75) get evenly spaced joints
constexpr double kMinBone = 0.18;          // bones shorter than this × √(part area) are contracted
constexpr double kBoneInside = 0.95;       // a bone less inside than this is split along the tree
constexpr double kSmallPartShare = 0.004;  // parts below this share of the largest (or kSmallPartArea) get no keypoints
constexpr double kSmallPartArea = 12;      // px²
constexpr int kFigureJoin = 4;             // mask px: parts closer than about twice this form one figure for the template
constexpr double kFigureExtra = 0.8;       // … when they add at most this share of the largest part's area

// One part's keypoints (part-local indices) and bones.
struct PartKeypoints {
  std::vector<svg::Vec2> points;
  std::vector<std::array<int, 2>> bones;
  std::vector<std::string> names;
};

// Three points on the long axis of a part without a usable skeleton (a disc, a blob): the deepest
// pixel and the two core pixels (depth ≥ ½ the deepest) farthest apart, chained end–centre–end.
PartKeypoints axis_keypoints(const ShapePart& part) {
  struct Sample { svg::Vec2 p; double depth; };
  std::vector<Sample> samples;
  double deepest = 0;
  svg::Vec2 c{0, 0};
  for (int y = 0; y < part.mask.height; ++y)
    for (int x = 0; x < part.mask.width; ++x) {
      const size_t i = static_cast<size_t>(y) * part.mask.width + x;
      if (!part.mask.pixels[i]) continue;
      const svg::Vec2 p = part.mask.to_canvas(x + 0.5, y + 0.5);
      samples.push_back({p, part.depth[i]});
      if (part.depth[i] > deepest) deepest = part.depth[i], c = p;
    }
  PartKeypoints out;
  if (samples.empty()) return out;
  auto farthest = [&](svg::Vec2 from) {
    svg::Vec2 best = from;
    double d = 0;
    for (const auto& s : samples)
      if (s.depth >= 0.5 * deepest && svg::length(s.p - from) > d + 1e-9) d = svg::length(s.p - from), best = s.p;
    return best;
  };
  const svg::Vec2 a = farthest(c), b = farthest(a);
  const double min_sep = 1.0;
  if (svg::length(a - c) > min_sep) out.points.push_back(a);
  out.points.push_back(c);
  if (svg::length(b - c) > min_sep && svg::length(b - a) > min_sep) out.points.push_back(b);
  for (size_t i = 1; i < out.points.size(); ++i) out.bones.push_back({static_cast<int>(i) - 1, static_cast<int>(i)});
  if (out.points.size() < 2) out = {};
  return out;
}

// Contracts bones shorter than `min_length`, shortest first, into the end of higher degree (the
// midpoint for two of equal degree; a short limb end goes into its inner neighbour), when every bone
// of the merged keypoint stays ≥ kBoneInside inside the part. Keeps a tree a tree.
void contract_short_bones(PartKeypoints& kp, const ShapePart& part, double min_length) {
  while (true) {
    const size_t n = kp.points.size();
    std::vector<int> degree(n, 0);
    for (const auto& b : kp.bones) ++degree[b[0]], ++degree[b[1]];
    std::vector<size_t> order(kp.bones.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto len = [&](size_t b) { return svg::length(kp.points[kp.bones[b][0]] - kp.points[kp.bones[b][1]]); };
    std::stable_sort(order.begin(), order.end(), [&](size_t l, size_t r) { return len(l) < len(r); });
    bool merged = false;
    for (size_t bi : order) {
      const int a = kp.bones[bi][0], c = kp.bones[bi][1];
      if (len(bi) >= min_length) continue;
      if (degree[a] < 2 && degree[c] < 2) continue;  // an isolated bone keeps its two points
      const svg::Vec2 at = degree[a] > degree[c] ? kp.points[a] : degree[c] > degree[a] ? kp.points[c]
                                                                                         : 0.5 * (kp.points[a] + kp.points[c]);
      bool inside = part.contains(at);
      for (const auto& b : kp.bones) {
        if (!inside) break;
        if ((b[0] == a || b[0] == c) != (b[1] == a || b[1] == c)) {
          const int other = (b[0] == a || b[0] == c) ? b[1] : b[0];
          inside = part.inside_fraction(at, kp.points[other]) >= kBoneInside;
        }
      }
      if (!inside) continue;
      // c goes into a; indices above c shift down.
      kp.points[a] = at;
      std::vector<std::array<int, 2>> bones;
      for (auto b : kp.bones) {
        for (int& e : b) e = e == c ? a : e;
        if (b[0] == b[1]) continue;
        for (int& e : b) e = e > c ? e - 1 : e;
        bones.push_back({std::min(b[0], b[1]), std::max(b[0], b[1])});
      }
      kp.points.erase(kp.points.begin() + c);
      if (!kp.names.empty()) kp.names.erase(kp.names.begin() + c);
      std::sort(bones.begin(), bones.end());
      bones.erase(std::unique(bones.begin(), bones.end()), bones.end());
      kp.bones = std::move(bones);
      merged = true;
      break;
    }
    if (!merged) return;
  }
}

// Template-free keypoints of one part: every node of degree ≠ 2 of the pruned tree, and along each
// branch the vertices where it bends by more than `tolerance` × the local radius (Douglas–Peucker
// with a width-relative tolerance); bones follow the branches and are split along them until each
// is ≥ kBoneInside inside the part.
PartKeypoints free_keypoints(const MedialTree& tree, const ShapePart& part, double tolerance) {
  if (tree.nodes.size() < 2) return axis_keypoints(part);
  const double max_bone = kMaxBone * std::sqrt(part.area) * tolerance / 0.75;
  std::vector<int> index(tree.nodes.size(), -1);
  PartKeypoints out;
  auto keep = [&](int v) {
    if (index[v] < 0) {
      index[v] = static_cast<int>(out.points.size());
      out.points.push_back(tree.nodes[v]);
    }
    return index[v];
  };
  auto deviation = [&](int v, int a, int b) {
    const svg::Vec2 d = tree.nodes[b] - tree.nodes[a], q = tree.nodes[v] - tree.nodes[a];
    const double L = svg::length(d);
    return L > 1e-9 ? std::abs(q.x * d.y - q.y * d.x) / L : svg::length(q);
  };
  for (const auto& branch : tree_branches(tree)) {
    // Douglas–Peucker on the branch's nodes with a tolerance relative to the local width.
    std::vector<bool> kept(branch.size(), false);
    kept.front() = kept.back() = true;
    std::vector<std::pair<size_t, size_t>> todo{{0, branch.size() - 1}};
    while (!todo.empty()) {
      const auto [lo, hi] = todo.back();
      todo.pop_back();
      double worst = 0;
      size_t at = 0;
      for (size_t k = lo + 1; k < hi; ++k) {
        const int v = branch[k];
        const double need = std::max(tolerance * tree.radius[v], kBendMin);
        const double excess = deviation(v, branch[lo], branch[hi]) / need;
        if (excess > worst) worst = excess, at = k;
      }
      if (worst > 1) {
        kept[at] = true;
        todo.push_back({lo, at});
        todo.push_back({at, hi});
      }
    }
    // Bones between consecutive kept nodes, split along the branch while they leave the shape.
    std::vector<size_t> stops;
    for (size_t k = 0; k < branch.size(); ++k)
      if (kept[k]) stops.push_back(k);
    for (size_t s = 0; s + 1 < stops.size(); ++s) {
      std::vector<std::pair<size_t, size_t>> spans{{stops[s], stops[s + 1]}};
      // A long straight run gets evenly spaced joints (a straight arm still has an elbow).
      {
        std::vector<double> arc{0};
        for (size_t k = stops[s] + 1; k <= stops[s + 1]; ++k)
          arc.push_back(arc.back() + svg::length(tree.nodes[branch[k]] - tree.nodes[branch[k - 1]]));
        const int pieces = static_cast<int>(std::ceil(arc.back() / max_bone - 1e-9));
        if (pieces > 1) {
          spans.clear();
          size_t prev = stops[s];
          for (int q = 1; q <= pieces; ++q) {
            size_t at = stops[s + 1];
            if (q < pieces) {
              const double want = arc.back() * q / pieces;
              at = prev;
              for (size_t k = prev + 1; k < stops[s + 1]; ++k)
                if (std::abs(arc[k - stops[s]] - want) < std::abs(arc[at - stops[s]] - want)) at = k;
              if (at == prev) continue;  // no tree node between: the run is one edge
            }
            spans.push_back({prev, at});
            prev = at;
          }
          std::reverse(spans.begin(), spans.end());
        }
      }
      while (!spans.empty()) {
        const auto [lo, hi] = spans.back();
        spans.pop_back();
        const int a = branch[lo], b = branch[hi];
        if (hi > lo + 1 && part.inside_fraction(tree.nodes[a], tree.nodes[b]) < kBoneInside) {
          size_t at = lo + 1;
          double worst = -1;
          for (size_t k = lo + 1; k < hi; ++k)
            if (deviation(branch[k], a, b) > worst) worst = deviation(branch[k], a, b), at = k;
          spans.push_back({at, hi});
          spans.push_back({lo, at});
          continue;
        }
        const int ia = keep(a), ib = keep(b);
        out.bones.push_back({std::min(ia, ib), std::max(ia, ib)});
      }
    }
  }
  std::sort(out.bones.begin(), out.bones.end());
  out.bones.erase(std::unique(out.bones.begin(), out.bones.end()), out.bones.end());
  contract_short_bones(out, part, kMinBone * std::sqrt(part.area));
  return out;
}

// Splits the longest bone at the middle of its segment until there are `target` points (a part
// whose tree is a single bone still gets a middle point to bend at).
void split_longest_bone(PartKeypoints& kp, size_t target) {
  while (kp.points.size() < target && !kp.bones.empty()) {
    size_t best = 0;
    for (size_t b = 1; b < kp.bones.size(); ++b)
      if (svg::length(kp.points[kp.bones[b][0]] - kp.points[kp.bones[b][1]]) >
          svg::length(kp.points[kp.bones[best][0]] - kp.points[kp.bones[best][1]]))
        best = b;
    const auto bone = kp.bones[best];
    const int m = static_cast<int>(kp.points.size());
    kp.points.push_back(0.5 * (kp.points[bone[0]] + kp.points[bone[1]]));
    if (!kp.names.empty()) kp.names.push_back("");
    kp.bones[best] = {bone[0], m};
    kp.bones.push_back({bone[1], m});
  }
}

// A part's medial tree with its shallow ends trimmed, spurs pruned and close junctions merged.
MedialTree pruned_tree(const ShapePart& part, const RigOptions& o) {
  MedialTree t = medial_tree(part, o.skeleton_epsilon, o.min_region_area);
  trim_shallow_ends(t, kMinDepth);
  prune_spurs(t, kSpurRatio, kSpurMin);
  merge_junctions(t, kJunctionRatio);
  return t;
}

}  // namespace

KeypointInput keypoints_from_mask(const Mask& mask, const RigOptions& o) {
  KeypointInput kp;
  std::vector<ShapePart> parts = split_parts(mask, o.min_region_area);
  if (parts.empty()) parts = split_parts(mask, 0.0);
  if (parts.empty()) return kp;
  std::vector<MedialTree> trees;
  for (const auto& part : parts) trees.push_back(pruned_tree(part, o));
  const double small = std::max(kSmallPartArea, kSmallPartShare * parts[0].area);
  // The person template first (its parts are then fixed), the template-free keypoints for the rest.
  std::vector<PartKeypoints> placed(parts.size());
  std::vector<bool> fixed(parts.size(), false);
  kp.rig_template = "none";
  if (o.rig_template != RigTemplate::None) {
    // The figure is the largest part, or the largest group of parts less than a few pixels apart (a
    // head drawn a hair's breadth off its body is still the figure's head): the better fit wins.
    const bool forced = o.rig_template == RigTemplate::Human;
    const std::vector<ShapePart> groups = split_parts(mask, o.min_region_area, kFigureJoin);
    HumanFit fit;
    const ShapePart* figure = &parts[0];
    const std::vector<const ShapePart*> candidates{&parts[0], groups.empty() ? &parts[0] : &groups[0]};
    for (const ShapePart* candidate : candidates) {
      // The group: only when it adds something, and not more than a big cartoon head's worth.
      if (candidate != &parts[0] &&
          (candidate->area <= parts[0].area * (1 + 1e-9) || candidate->area > (1 + kFigureExtra) * parts[0].area))
        continue;
      const MedialTree tree = candidate == &parts[0] ? trees[0] : pruned_tree(*candidate, o);
      // On its tree, and on the tree with fused sibling branches joined (a dress, legs drawn
      // together; after a first merge of junctions up to 1 or 2 radii apart).
      std::vector<MedialTree> variants{tree};
      for (const double merge : {1.0, 2.0}) {
        MedialTree zipped = tree;
        merge_junctions(zipped, merge);
        zip_fused_branches(zipped, *candidate, kZipRatio);
        prune_spurs(zipped, kSpurRatio, kSpurMin);
        merge_junctions(zipped, kJunctionRatio);
        variants.push_back(std::move(zipped));
      }
      for (const auto& v : variants) {
        HumanFit f = fit_human_template(v, *candidate, forced);
        // With the group, only the head may lie off the largest part (a head drawn apart from its
        // body); limbs drawn as separate pieces are no person's layout.
        if (f.ok && candidate != &parts[0])
          for (size_t k = 1; k < f.keypoints.size() && f.ok; ++k)
            if (!parts[0].contains(f.keypoints[k])) {
              f.ok = false;
              f.why = "the parts drawn apart from the largest one are not a head";
            }
        if (f.ok ? (!fit.ok || f.score > fit.score) : (!fit.ok && fit.why.empty())) {
          fit = std::move(f);
          figure = candidate;
        }
      }
    }
    if (fit.ok) {
      bool first = true;
      for (size_t i = 0; i < parts.size(); ++i) {
        const size_t px = static_cast<size_t>(std::find(parts[i].mask.pixels.begin(), parts[i].mask.pixels.end(), 255) -
                                              parts[i].mask.pixels.begin());
        const svg::Vec2 p = parts[i].mask.to_canvas(px % parts[i].mask.width + 0.5, px / parts[i].mask.width + 0.5);
        if (!figure->contains(p)) continue;
        fixed[i] = true;  // the figure's parts: the template's keypoints go with the first of them
        if (!first) continue;
        first = false;
        placed[i].points = fit.keypoints;
        placed[i].bones = human_bones();
        placed[i].names = human_keypoint_names();
      }
      kp.rig_template = "human";
      kp.notes.push_back(str_cat("person template fitted (score ", std::lround(100 * fit.score) / 100.0, ")"));
    } else if (forced) {
      kp.warnings.push_back("person template not used: " + fit.why + "; keypoints placed without a template");
    } else {
      kp.notes.push_back("no person layout (" + fit.why + "): keypoints placed without a template");
    }
  }
  // Template-free parts; the tolerance grows until the budget holds.
  double tolerance = std::max(o.rho, 1e-3);
  for (int attempt = 0;; ++attempt, tolerance *= 1.5) {
    size_t total = 0;
    for (size_t i = 0; i < parts.size(); ++i) {
      if (fixed[i]) {
        total += placed[i].points.size();
        continue;
      }
      placed[i] = parts[i].area < small && i > 0 ? PartKeypoints{} : free_keypoints(trees[i], parts[i], tolerance);
      total += placed[i].points.size();
    }
    if (static_cast<int>(total) <= o.max_keypoints || attempt >= 8) break;
  }
  // Within budget, largest parts first; parts left without keypoints are tied to a neighbour at the mesh stage.
  const int budget = std::max(o.max_keypoints, 3);
  size_t skipped = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    PartKeypoints& p = placed[i];
    if (p.points.size() < 2) {
      skipped += !fixed[i] && parts[i].area >= small;
      continue;
    }
    if (static_cast<int>(kp.keypoints.size() + p.points.size()) > budget) {
      ++skipped;
      continue;
    }
    const int base = static_cast<int>(kp.keypoints.size());
    for (size_t k = 0; k < p.points.size(); ++k) {
      kp.keypoints.push_back(p.points[k]);
      kp.names.push_back(p.names.empty() ? std::string() : p.names[k]);
    }
    for (const auto& b : p.bones) kp.bones.push_back({b[0] + base, b[1] + base});
  }
  if (skipped) kp.notes.push_back(str_cat(skipped, " part(s) got no keypoints of their own (over the budget of ", budget,
                                          " keypoints, or without a skeleton); they move with a neighbour"));
  if (kp.keypoints.size() < 3 && !kp.bones.empty()) {
    PartKeypoints all{kp.keypoints, kp.bones, kp.names};
    split_longest_bone(all, 3);
    kp.keypoints = all.points, kp.bones = all.bones, kp.names = all.names;
  }
  if (kp.keypoints.empty()) {
    const PartKeypoints a = axis_keypoints(parts[0]);
    kp.keypoints = a.points, kp.bones = a.bones;
    kp.names.assign(a.points.size(), "");
  }
  if (std::all_of(kp.names.begin(), kp.names.end(), [](const std::string& s) { return s.empty(); })) kp.names.clear();
  return kp;
}

RigTemplate rig_template_from_name(const std::string& name) {
  if (name == "auto") return RigTemplate::Auto;
  if (name == "human") return RigTemplate::Human;
  if (name == "none") return RigTemplate::None;
  throw usage_error(str_cat("--template must be auto, human or none, got \"", name, "\""));
}

std::string rig_template_name(RigTemplate t) {
  return t == RigTemplate::Human ? "human" : t == RigTemplate::None ? "none" : "auto";
}

KeypointInput detect_keypoints(const svg::Scene& scene, const std::vector<int>& paths, const RigOptions& o) {
  SilhouetteOptions so;
  so.scale = o.raster_scale;
  return keypoints_from_mask(render_silhouette(scene, paths, so), o);
}

}  // namespace aniclipart::rig
