// Medial trees of silhouette parts: parts and their distance fields (OpenCV), the straight skeleton
// made one tree, spur pruning, junction merging, branches.
#include "aniclipart/rig/medial_tree.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <tuple>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "aniclipart/rig/straight_skeleton.h"
#include "union_find.h"

namespace aniclipart::rig {

namespace {

// A mutable tree: adjacency sets with dead nodes, compacted back into a MedialTree at the end.
struct WorkTree {
  std::vector<svg::Vec2> nodes;
  std::vector<double> radius;
  std::vector<std::vector<int>> adj;
  std::vector<bool> alive;

  explicit WorkTree(const MedialTree& t) : nodes(t.nodes), radius(t.radius), adj(t.neighbours()), alive(t.nodes.size(), true) {}

  int degree(int n) const { return static_cast<int>(adj[n].size()); }
  void unlink(int a, int b) {
    adj[a].erase(std::remove(adj[a].begin(), adj[a].end(), b), adj[a].end());
    adj[b].erase(std::remove(adj[b].begin(), adj[b].end(), a), adj[b].end());
  }
  void link(int a, int b) {
    if (a == b || std::find(adj[a].begin(), adj[a].end(), b) != adj[a].end()) return;
    adj[a].push_back(b);
    adj[b].push_back(a);
  }
  // Walks from `start` through `next` along degree-2 nodes to the first node of degree ≠ 2.
  std::vector<int> walk(int start, int next) const {
    std::vector<int> path{start};
    int prev = start, cur = next;
    while (true) {
      path.push_back(cur);
      if (degree(cur) != 2) return path;
      const int nxt = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
      prev = cur;
      cur = nxt;
    }
  }
  // Walks from `start` through `next` along the tree, at junctions on along the neighbour that turns
  // least, until a leaf or until the walk is longer than `max_len`.
  std::vector<int> straight_walk(int start, int next, double max_len) const {
    std::vector<int> path{start, next};
    double len = svg::length(nodes[next] - nodes[start]);
    while (len <= max_len && degree(path.back()) >= 2) {
      const int cur = path.back(), prev = path[path.size() - 2];
      const svg::Vec2 in = nodes[cur] - nodes[prev];
      int best = -1;
      double best_cos = -2;
      for (int m : adj[cur]) {
        if (m == prev) continue;
        const svg::Vec2 out = nodes[m] - nodes[cur];
        const double c = (in.x * out.x + in.y * out.y) / std::max(svg::length(in) * svg::length(out), 1e-12);
        if (c > best_cos) best_cos = c, best = m;
      }
      len += svg::length(nodes[best] - nodes[cur]);
      path.push_back(best);
    }
    return path;
  }
  double length(const std::vector<int>& path) const {
    double l = 0;
    for (size_t i = 1; i < path.size(); ++i) l += svg::length(nodes[path[i]] - nodes[path[i - 1]]);
    return l;
  }
  MedialTree compact() const {
    MedialTree t;
    std::vector<int> index(nodes.size(), -1);
    for (size_t n = 0; n < nodes.size(); ++n)
      if (alive[n]) {
        index[n] = static_cast<int>(t.nodes.size());
        t.nodes.push_back(nodes[n]);
        t.radius.push_back(radius[n]);
      }
    for (size_t n = 0; n < nodes.size(); ++n)
      if (alive[n])
        for (int m : adj[n])
          if (alive[m] && static_cast<int>(n) < m) t.edges.push_back({index[n], index[m]});
    std::sort(t.edges.begin(), t.edges.end());
    return t;
  }
};

double polyline_length(const std::vector<svg::Vec2>& nodes, const std::vector<int>& path) {
  double l = 0;
  for (size_t i = 1; i < path.size(); ++i) l += svg::length(nodes[path[i]] - nodes[path[i - 1]]);
  return l;
}

}  // namespace

// ---- parts ------------------------------------------------------------------------------------

double ShapePart::radius_at(svg::Vec2 p) const {
  const svg::Vec2 q = mask.to_mask(p);
  const double fx = q.x - 0.5, fy = q.y - 0.5;
  const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
  const double tx = fx - x0, ty = fy - y0;
  auto at = [&](int x, int y) -> double {
    if (x < 0 || y < 0 || x >= mask.width || y >= mask.height) return 0;
    return depth[static_cast<size_t>(y) * mask.width + x];
  };
  return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x0 + 1, y0)) + ty * ((1 - tx) * at(x0, y0 + 1) + tx * at(x0 + 1, y0 + 1));
}

bool ShapePart::contains(svg::Vec2 p) const {
  const svg::Vec2 q = mask.to_mask(p);
  const int c = static_cast<int>(std::floor(q.x)), r = static_cast<int>(std::floor(q.y));
  return c >= 0 && r >= 0 && c < mask.width && r < mask.height && mask.pixels[static_cast<size_t>(r) * mask.width + c];
}

double ShapePart::inside_fraction(svg::Vec2 a, svg::Vec2 b) const {
  const double len = svg::length(b - a) * mask.scale;
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.25)));
  int in = 0;
  for (int k = 0; k < n; ++k) in += contains(a + ((k + 0.5) / n) * (b - a)) ? 1 : 0;
  return static_cast<double>(in) / n;
}

std::vector<ShapePart> split_parts(const Mask& mask, double min_area, int join_radius) {
  std::vector<ShapePart> parts;
  if (mask.width <= 0 || mask.height <= 0) return parts;
  cv::Mat src(mask.height, mask.width, CV_8UC1, const_cast<uint8_t*>(mask.pixels.data()));
  cv::Mat grouped;  // a fresh buffer: `src` is the caller's mask
  if (join_radius > 0)
    cv::dilate(src, grouped, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * join_radius + 1, 2 * join_radius + 1)));
  else
    grouped = src;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(grouped, labels, stats, centroids, 8, CV_32S);
  // Areas and boxes count the mask's own pixels of each group.
  std::vector<int> count(n, 0), bx0(n, mask.width), by0(n, mask.height), bx1(n, -1), by1(n, -1);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      if (!mask.pixels[static_cast<size_t>(y) * mask.width + x]) continue;
      const int l = labels.at<int>(y, x);
      ++count[l];
      bx0[l] = std::min(bx0[l], x), by0[l] = std::min(by0[l], y), bx1[l] = std::max(bx1[l], x), by1[l] = std::max(by1[l], y);
    }
  const double px_area = 1.0 / (mask.scale * mask.scale);
  for (int l = 1; l < n; ++l) {
    const double area = count[l] * px_area;
    if (count[l] == 0 || area < min_area) continue;
    // Crop to the part's box plus a background border, so the distance field is local.
    const int border = 2;
    const int x0 = bx0[l] - border, y0 = by0[l] - border;
    const int w = bx1[l] - bx0[l] + 1 + 2 * border, h = by1[l] - by0[l] + 1 + 2 * border;
    ShapePart part;
    part.area = area;
    part.mask.width = w;
    part.mask.height = h;
    part.mask.scale = mask.scale;
    part.mask.offset_x = mask.offset_x - x0;
    part.mask.offset_y = mask.offset_y - y0;
    part.mask.pixels.assign(static_cast<size_t>(w) * h, 0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int sx = x + x0, sy = y + y0;
        if (sx >= 0 && sy >= 0 && sx < mask.width && sy < mask.height && labels.at<int>(sy, sx) == l &&
            mask.pixels[static_cast<size_t>(sy) * mask.width + sx])
          part.mask.pixels[static_cast<size_t>(y) * w + x] = 255;
      }
    cv::Mat pm(h, w, CV_8UC1, part.mask.pixels.data()), dist;
    cv::distanceTransform(pm, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    part.depth.resize(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) part.depth[static_cast<size_t>(y) * w + x] = dist.at<float>(y, x) / static_cast<float>(mask.scale);
    parts.push_back(std::move(part));
  }
  std::stable_sort(parts.begin(), parts.end(), [](const ShapePart& a, const ShapePart& b) { return a.area > b.area; });
  return parts;
}

// ---- the tree ---------------------------------------------------------------------------------

std::vector<std::vector<int>> MedialTree::neighbours() const {
  std::vector<std::vector<int>> adj(nodes.size());
  for (const auto& e : edges) {
    adj[e[0]].push_back(e[1]);
    adj[e[1]].push_back(e[0]);
  }
  for (auto& a : adj) std::sort(a.begin(), a.end());
  return adj;
}

namespace {

// Joins the forest's trees by shortest 8-connected pixel paths through the part (breadth first from
// every node of the tree holding node 0 to the first pixel holding a node of another tree), adding
// the path (one node every 2 mask pixels) to the tree. Stops when every tree is joined or no path
// exists (pieces of a group separated by background).
void join_through_shape(const ShapePart& part, MedialTree& t, UnionFind& forest) {
  const int W = part.mask.width, H = part.mask.height;
  auto pixel_of = [&](svg::Vec2 p) {
    const svg::Vec2 q = part.mask.to_mask(p);
    const int c = static_cast<int>(std::floor(q.x)), r = static_cast<int>(std::floor(q.y));
    return c >= 0 && r >= 0 && c < W && r < H && part.mask.pixels[static_cast<size_t>(r) * W + c] ? r * W + c : -1;
  };
  while (true) {
    std::vector<int> node_at(static_cast<size_t>(W) * H, -1);
    const int root = forest.find(0);
    std::vector<int> parent(static_cast<size_t>(W) * H, -2), queue;
    bool others = false;
    for (int v = 0; v < static_cast<int>(t.nodes.size()); ++v) {
      const int px = pixel_of(t.nodes[v]);
      if (px < 0) continue;
      if (forest.find(v) == root) {
        if (parent[px] == -2) parent[px] = -1, queue.push_back(px);
      } else {
        node_at[px] = v;
        others = true;
      }
    }
    if (!others || queue.empty()) return;
    int hit = -1;
    for (size_t q = 0; q < queue.size() && hit < 0; ++q) {
      const int p = queue[q], x = p % W, y = p / W;
      for (int dy = -1; dy <= 1 && hit < 0; ++dy)
        for (int dx = -1; dx <= 1 && hit < 0; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if ((!dx && !dy) || nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
          const int np = ny * W + nx;
          if (parent[np] != -2 || !part.mask.pixels[np]) continue;
          parent[np] = p;
          if (node_at[np] >= 0) hit = np;
          queue.push_back(np);
        }
    }
    if (hit < 0) return;
    // The path back to a root-tree pixel; its first pixel is a root-tree node's pixel.
    std::vector<int> path;
    for (int p = hit; p >= 0; p = parent[p]) path.push_back(p);
    int start = -1;
    for (int v = 0; v < static_cast<int>(t.nodes.size()) && start < 0; ++v)
      if (forest.find(v) == root && pixel_of(t.nodes[v]) == path.back()) start = v;
    int prev = start;
    for (size_t k = path.size() - 1; k-- > 1;) {
      if ((path.size() - 1 - k) % 2 != 0) continue;
      const svg::Vec2 p = part.mask.to_canvas(path[k] % W + 0.5, path[k] / W + 0.5);
      t.nodes.push_back(p);
      t.radius.push_back(part.radius_at(p));
      const int id = forest.add();
      forest.unite(prev, id);
      t.edges.push_back({std::min(prev, id), std::max(prev, id)});
      prev = id;
    }
    const int target = node_at[hit];
    forest.unite(prev, target);
    t.edges.push_back({std::min(prev, target), std::max(prev, target)});
  }
}

// The deepest pixel centre of the part (optionally only those inside `poly`), in canvas px.
svg::Vec2 deepest_point(const ShapePart& part, const OutlinePolygon* poly) {
  double best = -1;
  svg::Vec2 at{0, 0};
  for (int y = 0; y < part.mask.height; ++y)
    for (int x = 0; x < part.mask.width; ++x) {
      const size_t i = static_cast<size_t>(y) * part.mask.width + x;
      if (!part.mask.pixels[i] || part.depth[i] <= best) continue;
      const svg::Vec2 p = part.mask.to_canvas(x + 0.5, y + 0.5);
      if (poly && !point_in_outline(*poly, p)) continue;
      best = part.depth[i];
      at = p;
    }
  return at;
}

}  // namespace

MedialTree medial_tree(const ShapePart& part, double epsilon, double min_region_area) {
  constexpr double kOpenedShare = 0.85;         // opening may remove at most 15 % of the pixels
  constexpr size_t kMaxSkeletonVertices = 400;  // the unopened outlines' vertex budget
  constexpr size_t kMaxHoles = 12;              // holes kept per outline for the skeleton
  constexpr double kMinHoleShare = 0.005;       // … each at least this share of the outline's area
  // The opened mask (1-px necks and spurs cut, so rings do not touch themselves), unless opening
  // removes thin parts of the shape (line art, stick figures): then the mask as it is.
  const Mask opened = open_mask(part.mask, 1);
  std::vector<OutlinePolygon> outlines = trace_outlines(opened, epsilon, min_region_area, min_region_area);
  const std::vector<OutlinePolygon> plain = trace_outlines(part.mask, epsilon, 0.0, min_region_area);
  const auto pixels = [](const Mask& m) { return std::count(m.pixels.begin(), m.pixels.end(), uint8_t{255}); };
  // Rings that only became simple near the raw contour have thousands of vertices, on which CGAL's
  // straight skeleton takes minutes: the unopened outlines are used only when they stay small.
  size_t plain_vertices = 0;
  for (const auto& poly : plain) {
    plain_vertices += poly.outer.size();
    for (const auto& h : poly.holes) plain_vertices += h.size();
  }
  if (!plain.empty() && plain_vertices <= kMaxSkeletonVertices &&
      (outlines.empty() || pixels(opened) < kOpenedShare * pixels(part.mask)))
    outlines = plain;
  std::vector<svg::Vec2> nodes;
  std::vector<std::array<int, 2>> edges;
  for (OutlinePolygon poly : outlines) {
    // Holes that matter for the skeleton's shape only (the largest few, ≥ 2 % of the outline's area):
    // dozens of small gaps between drawn pieces make CGAL's straight skeleton take minutes and would
    // only add cycles that are cut again.
    const double outer_area = std::abs(signed_area(poly.outer));
    std::stable_sort(poly.holes.begin(), poly.holes.end(), [](const auto& a, const auto& b) {
      return std::abs(signed_area(a)) > std::abs(signed_area(b));
    });
    if (poly.holes.size() > kMaxHoles) poly.holes.resize(kMaxHoles);
    poly.holes.erase(std::remove_if(poly.holes.begin(), poly.holes.end(),
                                    [&](const auto& h) { return std::abs(signed_area(h)) < kMinHoleShare * outer_area; }),
                     poly.holes.end());
    const SkeletonGraph g = interior_skeleton(poly);
    const int base = static_cast<int>(nodes.size());
    if (g.nodes.empty()) {
      nodes.push_back(deepest_point(part, &poly));
      continue;
    }
    nodes.insert(nodes.end(), g.nodes.begin(), g.nodes.end());
    for (const auto& e : g.edges) edges.push_back({e[0] + base, e[1] + base});
  }
  if (nodes.empty()) nodes.push_back(deepest_point(part, nullptr));
  // Merge coincident nodes (CGAL emits several skeleton vertices for one multi-way event).
  const size_t n = nodes.size();
  UnionFind same(n);
  std::vector<size_t> by_x(n);
  std::iota(by_x.begin(), by_x.end(), 0);
  std::sort(by_x.begin(), by_x.end(), [&](size_t a, size_t b) { return nodes[a].x < nodes[b].x; });
  constexpr double kSame = 1e-3;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n && nodes[by_x[j]].x - nodes[by_x[i]].x < kSame; ++j)
      if (svg::length(nodes[by_x[i]] - nodes[by_x[j]]) < kSame) same.unite(static_cast<int>(by_x[i]), static_cast<int>(by_x[j]));
  std::vector<int> index(n, -1);
  MedialTree t;
  for (size_t i = 0; i < n; ++i)
    if (same.find(static_cast<int>(i)) == static_cast<int>(i)) {
      index[i] = static_cast<int>(t.nodes.size());
      t.nodes.push_back(nodes[i]);
    }
  for (size_t i = 0; i < n; ++i) index[i] = index[same.find(static_cast<int>(i))];
  for (const auto& p : t.nodes) t.radius.push_back(part.radius_at(p));
  // Maximum spanning forest on the radius: cycles around holes are cut where the shape is thinnest.
  struct Candidate { double weight, length; int a, b; };
  std::vector<Candidate> cand;
  for (const auto& e : edges) {
    const int a = index[e[0]], b = index[e[1]];
    if (a == b) continue;
    cand.push_back({std::min(t.radius[a], t.radius[b]), svg::length(t.nodes[a] - t.nodes[b]), std::min(a, b), std::max(a, b)});
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& l, const Candidate& r) {
    if (l.weight != r.weight) return l.weight > r.weight;
    return std::tie(l.a, l.b) < std::tie(r.a, r.b);
  });
  UnionFind forest(t.nodes.size());
  for (const auto& c : cand)
    if (forest.unite(c.a, c.b)) t.edges.push_back({c.a, c.b});
  // Join the pieces (outlines the opening split, nodes of skeleton-less outlines, parts of a group)
  // by paths through the shape where one exists, else by their closest nodes.
  join_through_shape(part, t, forest);
  std::vector<Candidate> links;
  for (int a = 0; a < static_cast<int>(t.nodes.size()); ++a)
    for (int b = a + 1; b < static_cast<int>(t.nodes.size()); ++b)
      if (forest.find(a) != forest.find(b)) links.push_back({0, svg::length(t.nodes[a] - t.nodes[b]), a, b});
  std::sort(links.begin(), links.end(), [](const Candidate& l, const Candidate& r) {
    if (l.length != r.length) return l.length < r.length;
    return std::tie(l.a, l.b) < std::tie(r.a, r.b);
  });
  for (const auto& c : links)
    if (forest.unite(c.a, c.b)) t.edges.push_back({c.a, c.b});
  std::sort(t.edges.begin(), t.edges.end());
  return t;
}

void prune_spurs(MedialTree& tree, double ratio, double min_length) {
  WorkTree w(tree);
  while (true) {
    std::vector<int> leaves;
    for (size_t i = 0; i < w.nodes.size(); ++i)
      if (w.alive[i] && w.degree(static_cast<int>(i)) == 1) leaves.push_back(static_cast<int>(i));
    if (leaves.size() <= 2) break;
    double worst = std::numeric_limits<double>::infinity();
    std::vector<int> worst_path;
    for (int leaf : leaves) {
      const std::vector<int> path = w.walk(leaf, w.adj[leaf][0]);
      const int j = path.back();
      const double protrusion = w.length(path) + w.radius[leaf] - w.radius[j];
      const double need = std::max(ratio * w.radius[j], min_length);
      const double score = protrusion / std::max(need, 1e-9);
      if (score < worst) worst = score, worst_path = path;
    }
    if (worst >= 1) break;
    for (size_t k = 0; k + 1 < worst_path.size(); ++k) {
      const int v = worst_path[k];
      w.unlink(v, worst_path[k + 1]);
      w.alive[v] = false;
    }
  }
  tree = w.compact();
}

void trim_shallow_ends(MedialTree& tree, double min_depth) {
  WorkTree w(tree);
  size_t alive = tree.nodes.size();
  bool changed = true;
  while (changed && alive > 2) {
    changed = false;
    for (size_t v = 0; v < w.nodes.size() && alive > 2; ++v)
      if (w.alive[v] && w.degree(static_cast<int>(v)) == 1 && w.radius[v] < min_depth) {
        w.unlink(static_cast<int>(v), w.adj[v][0]);
        w.alive[v] = false;
        --alive;
        changed = true;
      }
  }
  tree = w.compact();
}

namespace {

// Point at arc length `s` along the polyline through `path`'s nodes (clamped to its ends).
svg::Vec2 along(const std::vector<svg::Vec2>& nodes, const std::vector<int>& path, double s) {
  for (size_t k = 1; k < path.size(); ++k) {
    const double seg = svg::length(nodes[path[k]] - nodes[path[k - 1]]);
    if (s <= seg) return nodes[path[k - 1]] + (seg > 0 ? s / seg : 0.0) * (nodes[path[k]] - nodes[path[k - 1]]);
    s -= seg;
  }
  return nodes[path.back()];
}

}  // namespace

void zip_fused_branches(MedialTree& tree, const ShapePart& part, double ratio) {
  WorkTree w(tree);
  const double step = 0.5;
  for (int round = 0; round < 64; ++round) {
    bool changed = false;
    for (size_t j = 0; j < w.nodes.size() && !changed; ++j) {
      if (!w.alive[j] || w.degree(static_cast<int>(j)) < 3) continue;
      const std::vector<int> around = w.adj[j];
      for (size_t x = 0; x < around.size() && !changed; ++x)
        for (size_t y = x + 1; y < around.size() && !changed; ++y) {
          const double limit = 1e9;
          const std::vector<int> pa = w.straight_walk(static_cast<int>(j), around[x], limit);
          const std::vector<int> pb = w.straight_walk(static_cast<int>(j), around[y], limit);
          const double la = w.length(pa), lb = w.length(pb);
          const double reach = std::min(la, lb);
          const double need = std::max(ratio * w.radius[j], 2 * step);
          // Most sibling pairs part right at the junction: test the required length first.
          if (reach < need ||
              part.inside_fraction(along(w.nodes, pa, need), along(w.nodes, pb, need)) < 0.98)
            continue;
          double fused = 0;
          for (double s = step; s <= reach; s += step) {
            if (part.inside_fraction(along(w.nodes, pa, s), along(w.nodes, pb, s)) < 0.98) break;
            fused = s;
          }
          if (fused < need) continue;
          // Replace both prefixes [0, fused] by their midline j → … → m; m takes both remainders, and
          // branches that left a removed junction (an arm off a dress) hang from the midline there.
          std::vector<std::pair<int, double>> sides;  // (node, arc where it attached)
          auto cut = [&](const std::vector<int>& path) {
            // Returns the first node strictly beyond `fused` (or the path's end), unlinking and killing the
            // inner nodes before it.
            std::vector<double> arc{0};
            size_t k = 1;
            for (; k < path.size(); ++k) {
              arc.push_back(arc.back() + svg::length(w.nodes[path[k]] - w.nodes[path[k - 1]]));
              if (arc.back() > fused || k + 1 == path.size()) break;
            }
            for (size_t q = 1; q < k; ++q)
              for (int m : std::vector<int>(w.adj[path[q]]))
                if (m != path[q - 1] && m != path[q + 1]) {
                  sides.push_back({m, arc[q]});
                  w.unlink(path[q], m);
                }
            for (size_t q = 0; q < k; ++q) w.unlink(path[q], path[q + 1]);
            for (size_t q = 1; q < k; ++q) w.alive[path[q]] = false;
            return path[k];
          };
          const int rest_a = cut(pa), rest_b = cut(pb);
          int prev = static_cast<int>(j);
          const int pieces = std::max(1, static_cast<int>(std::ceil(fused / 2.0)));
          std::vector<int> midline{prev};
          for (int q = 1; q <= pieces; ++q) {
            const double s = fused * q / pieces;
            const svg::Vec2 p = 0.5 * (along(w.nodes, pa, s) + along(w.nodes, pb, s));
            w.nodes.push_back(p);
            w.radius.push_back(part.radius_at(p));
            w.adj.emplace_back();
            w.alive.push_back(true);
            const int id = static_cast<int>(w.nodes.size()) - 1;
            w.link(prev, id);
            prev = id;
            midline.push_back(id);
          }
          w.link(prev, rest_a);
          w.link(prev, rest_b);
          for (const auto& [node, at] : sides)
            w.link(midline[std::min<size_t>(midline.size() - 1, static_cast<size_t>(std::lround(at / fused * pieces)))], node);
          changed = true;
        }
    }
    if (!changed) break;
  }
  tree = w.compact();
}

void merge_junctions(MedialTree& tree, double ratio) {
  WorkTree w(tree);
  while (true) {
    double best = std::numeric_limits<double>::infinity();
    std::vector<int> best_path;
    for (size_t i = 0; i < w.nodes.size(); ++i) {
      if (!w.alive[i] || w.degree(static_cast<int>(i)) < 3) continue;
      for (int next : w.adj[i]) {
        const std::vector<int> path = w.walk(static_cast<int>(i), next);
        const int j = path.back();
        if (j <= static_cast<int>(i) || w.degree(j) < 3) continue;
        const double len = w.length(path);
        const double limit = ratio * std::max(w.radius[i], w.radius[j]);
        if (len < limit && len / std::max(limit, 1e-12) < best) best = len / std::max(limit, 1e-12), best_path = path;
      }
    }
    if (best_path.empty()) break;
    int keep = best_path[0];
    for (int v : best_path)
      if (w.radius[v] > w.radius[keep]) keep = v;
    for (int v : best_path) {
      if (v == keep) continue;
      const std::vector<int> around = w.adj[v];
      for (int u : around) {
        w.unlink(v, u);
        if (std::find(best_path.begin(), best_path.end(), u) == best_path.end()) w.link(keep, u);
      }
      w.alive[v] = false;
    }
    // Inner path nodes left linked to `keep` were unlinked above; `keep` keeps every outside neighbour.
  }
  tree = w.compact();
}

std::vector<std::vector<int>> tree_branches(const MedialTree& tree) {
  std::vector<std::vector<int>> out;
  if (tree.nodes.size() == 1) return {{0}};
  const WorkTree w(tree);
  for (int i = 0; i < static_cast<int>(tree.nodes.size()); ++i) {
    if (w.degree(i) == 2) continue;
    for (int next : w.adj[i]) {
      std::vector<int> path = w.walk(i, next);
      if (path.back() > i) out.push_back(std::move(path));
    }
  }
  return out;
}

std::vector<int> tree_path(const MedialTree& tree, int from, int to) {
  const auto adj = tree.neighbours();
  std::vector<int> parent(tree.nodes.size(), -2);
  std::vector<int> queue{from};
  parent[from] = -1;
  for (size_t q = 0; q < queue.size(); ++q)
    for (int m : adj[queue[q]])
      if (parent[m] == -2) parent[m] = queue[q], queue.push_back(m);
  std::vector<int> path;
  if (parent[to] == -2) return path;
  for (int v = to; v != -1; v = parent[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

double path_length(const MedialTree& tree, const std::vector<int>& path) { return polyline_length(tree.nodes, path); }

}  // namespace aniclipart::rig
