// The person template: recognise head, arms and legs among a medial tree's limb ends, then place
// AniClipart's 13 keypoints on the tree.
#include "aniclipart/rig/human_template.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "aniclipart/core/error.h"

namespace aniclipart::rig {

const std::vector<std::string>& human_keypoint_names() {
  static const std::vector<std::string> names{"head",       "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
                                              "left_wrist", "right_wrist",   "left_hip",       "right_hip",  "left_knee",
                                              "right_knee", "left_ankle",    "right_ankle"};
  return names;
}

const std::vector<std::array<int, 2>>& human_bones() {
  static const std::vector<std::array<int, 2>> bones{{11, 9}, {9, 7}, {12, 10}, {10, 8}, {7, 8}, {1, 7}, {2, 8},
                                                     {1, 2},  {1, 3}, {2, 4},   {3, 5},  {4, 6}, {0, 1}, {0, 2}};
  return bones;
}

namespace {

constexpr double kShoulderDrop = 0.5;   // shoulders sit this × the chest's half-width below the neck
constexpr double kHeadToChest = 0.48;
constexpr double kSpreadInside = 0.75;  // a shoulder or hip stays as wide as its bones allow at this share inside  // a head's radius is at least this × the torso's widest radius

enum Joint : int {
  kHead, kLShoulder, kRShoulder, kLElbow, kRElbow, kLWrist, kRWrist, kLHip, kRHip, kLKnee, kRKnee, kLAnkle, kRAnkle
};

// Breadth-first search from one node: parents and distances along the tree.
struct Reach {
  int source = -1;
  std::vector<int> parent;
  std::vector<double> dist;
};

Reach reach_from(const MedialTree& t, const std::vector<std::vector<int>>& adj, int source) {
  Reach r;
  r.source = source;
  r.parent.assign(t.nodes.size(), -2);
  r.dist.assign(t.nodes.size(), 0);
  std::vector<int> queue{source};
  r.parent[source] = -1;
  for (size_t q = 0; q < queue.size(); ++q) {
    const int v = queue[q];
    for (int m : adj[v])
      if (r.parent[m] == -2) {
        r.parent[m] = v;
        r.dist[m] = r.dist[v] + svg::length(t.nodes[m] - t.nodes[v]);
        queue.push_back(m);
      }
  }
  return r;
}

// Nodes from r.source to `to`, both included.
std::vector<int> path_to(const Reach& r, int to) {
  std::vector<int> p;
  for (int v = to; v >= 0; v = r.parent[v]) p.push_back(v);
  std::reverse(p.begin(), p.end());
  return p;
}

// The node where the paths of a, b and c meet: the node of path(a, b) closest to c.
int median(const Reach& a, int b, const Reach& c) {
  int best = b;
  for (int v = b; v >= 0; v = a.parent[v])
    if (c.dist[v] < c.dist[best]) best = v;
  return best;
}

// A polyline along tree nodes with arc-length parametrisation.
struct Polyline {
  std::vector<svg::Vec2> p;
  std::vector<double> s;  // cumulative arc length
  Polyline(const MedialTree& t, const std::vector<int>& nodes) {
    for (int v : nodes) {
      s.push_back(p.empty() ? 0.0 : s.back() + svg::length(t.nodes[v] - p.back()));
      p.push_back(t.nodes[v]);
    }
  }
  double length() const { return s.empty() ? 0.0 : s.back(); }
  svg::Vec2 at(double arc) const {
    if (p.size() == 1 || arc <= 0) return p.front();
    if (arc >= s.back()) return p.back();
    const size_t k = static_cast<size_t>(std::upper_bound(s.begin(), s.end(), arc) - s.begin());
    const double seg = s[k] - s[k - 1];
    const double t = seg > 0 ? (arc - s[k - 1]) / seg : 0;
    return p[k - 1] + t * (p[k] - p[k - 1]);
  }
  // The arc position in (a, b) of the vertex farthest from the chord at(a)–at(b), and that distance.
  std::pair<double, double> farthest_from_chord(double a, double b) const {
    const svg::Vec2 u = at(a), w = at(b);
    const svg::Vec2 d = w - u;
    const double L = svg::length(d);
    double best = 0, where = 0.5 * (a + b);
    for (size_t k = 0; k < p.size(); ++k) {
      if (s[k] <= a || s[k] >= b) continue;
      const svg::Vec2 q = p[k] - u;
      const double dev = L > 1e-9 ? std::abs(q.x * d.y - q.y * d.x) / L : svg::length(q);
      if (dev > best) best = dev, where = s[k];
    }
    return {where, best};
  }
};

double median_radius(const ShapePart& part, const Polyline& line, double from, double to) {
  std::vector<double> r;
  const int n = 9;
  for (int k = 0; k < n; ++k) r.push_back(part.radius_at(line.at(from + (to - from) * (k + 0.5) / n)));
  std::nth_element(r.begin(), r.begin() + n / 2, r.end());
  return r[n / 2];
}

svg::Vec2 unit(svg::Vec2 v) {
  const double l = svg::length(v);
  return l > 1e-12 ? (1.0 / l) * v : svg::Vec2{0, 0};
}

double clamp1(double v) { return std::max(-1.0, std::min(1.0, v)); }

// One assignment of limb ends to roles, with what was measured for it.
struct Layout {
  int head = -1, arm[2] = {-1, -1}, leg[2] = {-1, -1};  // indices into the limb ends
  // tree nodes:
  int hips = -1, attach[2] = {-1, -1}, shoulders = -1;
  double score = -std::numeric_limits<double>::infinity();
  bool upright = false, clear_head = false, symmetric = false, plausible = false;
  double gravity = 0, cos_head = 0, head_ratio = 0, head_to_chest = 0;
};

// Distance from p to the segment a–b.
double segment_distance(svg::Vec2 p, svg::Vec2 a, svg::Vec2 b) {
  const svg::Vec2 d = b - a;
  const double l2 = d.x * d.x + d.y * d.y;
  const double t = l2 > 0 ? std::max(0.0, std::min(1.0, ((p.x - a.x) * d.x + (p.y - a.y) * d.y) / l2)) : 0.0;
  return svg::length(p - (a + t * d));
}

// Candidates for a limb's middle joint (elbow, knee) and end (wrist, ankle) along its polyline from
// arc `from` to arc `tip`, most likely first: the best fit of the path by two straight pieces (joint
// at the bend, or the middle of a straight limb; end at the tip), by three (a hand or foot at an
// angle: the end is the last bend; first when it fits clearly better and its last piece is short),
// and the two-piece joint with the end at the farthest bend past it.
struct JointEnd {
  svg::Vec2 joint, end;
};

std::vector<JointEnd> limb_joints(const Polyline& line, double from, double tip) {
  constexpr int n = 40;
  std::vector<svg::Vec2> p(n + 1);
  for (int q = 0; q <= n; ++q) p[q] = line.at(from + (tip - from) * q / n);
  std::vector<double> err((n + 1) * (n + 1), 0.0);  // err[a][b]: farthest sample between a and b from chord a–b
  for (int a = 0; a <= n; ++a)
    for (int b = a + 2; b <= n; ++b) {
      double e = 0;
      for (int q = a + 1; q < b; ++q) e = std::max(e, segment_distance(p[q], p[a], p[b]));
      err[a * (n + 1) + b] = e;
    }
  auto E = [&](int a, int b) { return err[a * (n + 1) + b]; };
  double best2 = 1e300, best3 = 1e300;
  int k2 = n / 2, i3 = 0, j3 = 0;
  // An elbow or knee lies in the middle half of its limb.
  for (int k = n / 4; k <= 3 * n / 4; ++k) {
    const double e = std::max(E(0, k), E(k, n));
    if (e < best2) best2 = e, k2 = k;
  }
  for (int i = n / 5; i <= 7 * n / 10; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double e = std::max({E(0, i), E(i, j), E(j, n)});
      if (e < best3) best3 = e, i3 = i, j3 = j;
    }
  const double chord = svg::length(p[n] - p[0]);
  const JointEnd two{best2 > 0.06 * chord ? p[k2] : p[n / 2], p[n]};
  // The two-piece joint with the end at the last bend past it (a hand or foot folded at the wrist).
  int j2 = k2 + 1;
  double far = -1;
  for (int q = k2 + 1; q < n; ++q)
    if (segment_distance(p[q], p[k2], p[n]) > far) far = segment_distance(p[q], p[k2], p[n]), j2 = q;
  const JointEnd folded{two.joint, p[std::min(j2, n)]};
  const JointEnd three{p[i3], p[j3]};
  if (best3 < 0.5 * best2 && best2 > 0.08 * chord && n - j3 < 0.4 * n) return {three, two, folded};
  return {two, folded, three};
}

}  // namespace

HumanFit fit_human_template(const MedialTree& tree, const ShapePart& part, bool forced) {
  HumanFit fit;
  const auto adj = tree.neighbours();
  std::vector<int> leaves;
  for (size_t i = 0; i < tree.nodes.size(); ++i)
    if (adj[i].size() == 1) leaves.push_back(static_cast<int>(i));
  if (leaves.size() < 5) {
    fit.why = str_cat("the shape has ", leaves.size(), " limb ends; a person needs 5 (head, two arms, two legs)");
    return fit;
  }
  // The 7 limb ends that stick out most (protrusion as prune_spurs measures it).
  struct End { int node; double protrusion; };
  std::vector<End> ends;
  for (const auto& branch : tree_branches(tree)) {
    const int a = branch.front(), b = branch.back();
    const int leaf = adj[a].size() == 1 ? a : b, root = leaf == a ? b : a;
    if (adj[leaf].size() != 1) continue;
    ends.push_back({leaf, path_length(tree, branch) + tree.radius[leaf] - tree.radius[root]});
    if (adj[root].size() == 1) ends.push_back({root, path_length(tree, branch) + tree.radius[root] - tree.radius[leaf]});
  }
  std::sort(ends.begin(), ends.end(), [](const End& l, const End& r) { return l.node < r.node; });
  std::stable_sort(ends.begin(), ends.end(), [](const End& a, const End& b) { return a.protrusion > b.protrusion; });
  if (ends.size() > 7) ends.resize(7);
  std::vector<Reach> reach;
  for (const auto& e : ends) reach.push_back(reach_from(tree, adj, e.node));
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : tree.nodes) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  const double extent = std::max({x1 - x0, y1 - y0, 1e-6});

  Layout best, best_rejected;
  std::string topology_problem = "no assignment of the limb ends gives legs meeting at the hips and arms meeting the spine above them";
  const int n = static_cast<int>(ends.size());
  for (int mask = 0; mask < (1 << n); ++mask) {
    if (__builtin_popcount(static_cast<unsigned>(mask)) != 5) continue;
    std::vector<int> pick;
    for (int i = 0; i < n; ++i)
      if (mask & (1 << i)) pick.push_back(i);
    for (int h = 0; h < 5; ++h)
      for (int la = 0; la < 5; ++la)
        for (int lb = la + 1; lb < 5; ++lb) {
          if (la == h || lb == h) continue;
          int arms[2], k = 0;
          for (int i = 0; i < 5; ++i)
            if (i != h && i != la && i != lb) arms[k++] = i;
          const Reach& H = reach[pick[h]];
          const Reach& L0 = reach[pick[la]];
          const Reach& L1 = reach[pick[lb]];
          const int hips = median(L0, L1.source, H);
          const double spine = H.dist[hips];
          if (spine <= 1e-6) continue;
          Layout lay;
          lay.head = pick[h], lay.leg[0] = pick[la], lay.leg[1] = pick[lb], lay.arm[0] = pick[arms[0]],
          lay.arm[1] = pick[arms[1]], lay.hips = hips;
          bool valid = true;
          double t[2];
          for (int a = 0; a < 2 && valid; ++a) {
            const Reach& A = reach[lay.arm[a]];
            const int m0 = median(A, H.source, L0), m1 = median(A, H.source, L1);
            if (m0 != m1) valid = false;  // the arm leaves from a leg
            lay.attach[a] = m0;
            t[a] = spine - H.dist[m0];  // height of the attachment above the hips, along the spine
            if (t[a] < 0.15 * spine) valid = false;
          }
          if (!valid) continue;
          if (std::abs(t[0] - t[1]) > 0.45 * spine) continue;
          if (std::max(t[0], t[1]) < 0.1 * extent) continue;  // no torso between the hips and the shoulders
          lay.shoulders = t[0] >= t[1] ? lay.attach[0] : lay.attach[1];
          const double neck_len = H.dist[lay.shoulders];
          // Measures: widths, lengths, directions.
          const Polyline head_line(tree, path_to(H, lay.shoulders));  // head end … shoulders
          double head_r = 0;
          for (int q = 0; q < 8; ++q) head_r = std::max(head_r, part.radius_at(head_line.at(head_line.length() * q / 12.0)));
          double arm_r = 0, arm_len = 0, leg_r = 0, leg_len = 0;
          for (int a = 0; a < 2; ++a) {
            const Reach& A = reach[lay.arm[a]];
            const Polyline al(tree, path_to(A, lay.attach[a]));
            arm_r = std::max(arm_r, median_radius(part, al, 0, al.length()));
            arm_len += 0.5 * al.length();
            const Reach& L = reach[lay.leg[a]];
            const Polyline ll(tree, path_to(L, hips));
            leg_r += 0.5 * median_radius(part, ll, 0, ll.length());
            leg_len += 0.5 * ll.length();
          }
          const svg::Vec2 head_end = tree.nodes[H.source];
          const svg::Vec2 up = unit(tree.nodes[lay.shoulders] - tree.nodes[hips]);
          const svg::Vec2 to_head = unit(head_end - tree.nodes[lay.shoulders]);
          const double cos_head = up.x * to_head.x + up.y * to_head.y;
          const double feet_y = 0.5 * (tree.nodes[L0.source].y + tree.nodes[L1.source].y);
          const double gravity = (feet_y - head_end.y) / extent;
          const double head_ratio = std::log(std::max(head_r, 1e-3) / std::max(arm_r, 1e-3));
          lay.gravity = gravity, lay.cos_head = cos_head, lay.head_ratio = head_ratio;
          // A person's arms leave the torso on both sides of the spine (legs may both turn one way: feet).
          const svg::Vec2 across{-up.y, up.x};
          auto side_of = [&](const Reach& end, int root) {
            const Polyline line(tree, path_to(end, root));  // limb end … root
            const double L = line.length();
            const svg::Vec2 probe = line.at(L - std::min(part.radius_at(tree.nodes[root]), 0.3 * L));
            return (probe - tree.nodes[root]).x * across.x + (probe - tree.nodes[root]).y * across.y;
          };
          auto end_side = [&](const Reach& end, int root) {
            return (tree.nodes[end.source] - tree.nodes[root]).x * across.x + (tree.nodes[end.source] - tree.nodes[root]).y * across.y;
          };
          lay.symmetric = side_of(reach[lay.arm[0]], lay.attach[0]) * side_of(reach[lay.arm[1]], lay.attach[1]) < 0 ||
                          end_side(reach[lay.arm[0]], lay.attach[0]) * end_side(reach[lay.arm[1]], lay.attach[1]) < 0;
          bool legs_down = true;
          for (const Reach* L : {&L0, &L1}) {
            const svg::Vec2 d = unit(tree.nodes[L->source] - tree.nodes[hips]);
            legs_down = legs_down && d.x * up.x + d.y * up.y < -0.3;
          }
          lay.upright = gravity > 0.3 && up.y < -0.3 && legs_down && cos_head > 0;
          // The torso's widest point (chest or belly) against the head: a head is not a thin strand.
          double chest = 0;
          {
            const Polyline torso(tree, path_to(H, hips));  // head end … hips; the torso is the last part
            const double from = H.dist[lay.shoulders];
            for (int q = 0; q <= 12; ++q) chest = std::max(chest, part.radius_at(torso.at(from + (torso.length() - from) * q / 12.0)));
          }
          lay.head_to_chest = head_r / std::max(chest, 1e-3);
          const double torso_len = spine - neck_len;
          lay.clear_head = head_ratio > std::log(1.3) && cos_head > 0.3 && neck_len < leg_len && gravity > 0.3 &&
                           lay.head_to_chest > kHeadToChest && leg_len > 0.8 * torso_len;
          lay.score = 1.5 * gravity + 1.0 * cos_head + 1.0 * clamp1(head_ratio) +
                      0.5 * clamp1(std::log(std::max(leg_len, 1e-3) / std::max(arm_len, 1e-3))) +
                      0.5 * clamp1(std::log(std::max(leg_r, 1e-3) / std::max(arm_r, 1e-3))) -
                      (neck_len > leg_len ? 1.0 : 0.0);
          // Automatic use takes the best person-like layout; --template human the best of any.
          lay.plausible = lay.head_ratio >= std::log(1.25) && lay.head_to_chest >= kHeadToChest && lay.symmetric &&
                          (lay.upright || lay.clear_head);
          if ((forced || lay.plausible) && lay.score > best.score) best = lay;
          if (!lay.plausible && lay.score > best_rejected.score) best_rejected = lay;
        }
  }
  if (best.head < 0) {
    const Layout& r = best_rejected;
    fit.why = r.head < 0 ? topology_problem
              : r.head_ratio < std::log(1.25) || r.head_to_chest < kHeadToChest
                  ? "no limb end is a head (wider than the arms, not much thinner than the torso)"
              : !r.symmetric ? "the arms do not leave the torso on both sides (seen from the side?)"
                             : "the figure is neither upright nor has a clear head above its torso (lying or upside down?)";
    return fit;
  }
  fit.score = best.score;
  // Placement; the shoulders' height has three candidates, tried until every bone stays inside.
  const HumanFit base = fit;
  enum class ShoulderHeight { ArmRoots, BelowNeck, Junction };
  auto place = [&](ShoulderHeight height) {
    HumanFit fit = base;
    auto reach_of = [&](int end) -> const Reach& { return reach[end]; };
    std::vector<svg::Vec2> kp(13);
    const svg::Vec2 S = tree.nodes[best.shoulders], Hp = tree.nodes[best.hips];
    const svg::Vec2 up = unit(S - Hp);
    const svg::Vec2 side{-up.y, up.x};  // towards the figure's left when it faces the viewer
    // Head: the widest point past the neck.
    svg::Vec2 neck{0, 0};
    {
      const Polyline line(tree, path_to(reach_of(best.head), best.shoulders));  // head end … shoulders
      const double L = line.length();
      double neck_s = L, neck_r = std::numeric_limits<double>::infinity();
      for (int q = 1; q < 24; ++q) {
        const double s = L * q / 24.0;
        const double r = part.radius_at(line.at(s));
        if (r < neck_r) neck_r = r, neck_s = s;
      }
      double head_s = 0, head_r = -1;
      for (int q = 0; q <= 24; ++q) {
        const double s = neck_s * q / 24.0;
        const double r = part.radius_at(line.at(s));
        if (r > head_r) head_r = r, head_s = s;
      }
      kp[kHead] = line.at(head_s);
      neck = line.at(neck_s);
    }
    // The torso's half-width sideways at the shoulders and at the hips (capped by the chest's
    // inscribed radius, so a raised or horizontal arm does not count as torso).
    double chest_r = 0;
    {
      const Polyline spine(tree, path_to(reach_of(best.head), best.hips));  // head end … hips
      const double from = spine.length() - (reach_of(best.head).dist[best.hips] - reach_of(best.head).dist[best.shoulders]);
      for (int q = 0; q <= 16; ++q) chest_r = std::max(chest_r, part.radius_at(spine.at(from + (spine.length() - from) * q / 16.0)));
    }
    auto half_width = [&](svg::Vec2 from, svg::Vec2 dir) {
      double d = 0;
      while (d < 2 * chest_r && part.contains(from + (d + 0.25) * dir)) d += 0.25;
      return std::min(d, 1.2 * chest_r);
    };
    // Arms: shoulders on either side of the spine at the arms' height, elbow at the bend, wrist at the end.
    struct Limb {
      svg::Vec2 root, base, joint, end;  // base: where the limb leaves the torso
      double side = 0;
      std::vector<svg::Vec2> path;       // samples of the limb's medial path from the base to the end
    };
    auto limb = [&](int end, int attach, svg::Vec2 root) {
      std::vector<int> nodes = path_to(reach_of(end), attach);
      std::reverse(nodes.begin(), nodes.end());  // attachment … limb end
      const Polyline line(tree, nodes);
      const double L = line.length();
      // The limb starts where its path leaves the torso: past the junction's inscribed circle, and for
      // a thin limb on a wide torso past the point where the shape narrows to the limb's width.
      const double r0 = part.radius_at(line.at(0));
      const double limb_r = median_radius(part, line, 0.5 * L, L);
      double start = std::min(r0, 0.3 * L);
      if (limb_r < 0.4 * r0)  // a thin limb on a wide torso (a stick figure's arm)
        for (int q = 1; q <= 40; ++q) {
          const double s = 0.5 * L * q / 40;
          if (part.radius_at(line.at(s)) < 1.5 * limb_r) {
            start = std::max(start, s);
            break;
          }
        }
      Limb l;
      l.root = root;
      l.base = line.at(start);
      for (int q = 0; q <= 48; ++q) l.path.push_back(line.at(start + (L - start) * q / 48.0));
      const double end_r = part.radius_at(line.p.back());
      // Candidates, best first; the first whose two bones stay ≥ 90 % inside wins (else the most inside).
      std::vector<JointEnd> cands = limb_joints(line, start, std::max(start, L - end_r));
      double best_in = -1;
      for (const auto& c : cands) {
        if (svg::length(c.end - c.joint) < 0.2 * (L - start)) continue;  // a joint on the end moves nothing
        const double in = std::min(part.inside_fraction(l.base, c.joint), part.inside_fraction(c.joint, c.end));
        if (in > best_in + 1e-9) best_in = in, l.joint = c.joint, l.end = c.end;
        if (in >= 0.9) break;
      }
      const svg::Vec2 probe = line.at(start);
      l.side = (probe - S).x * side.x + (probe - S).y * side.y;
      return l;
    };
    Limb arm[2], leg[2];
    for (int a = 0; a < 2; ++a) arm[a] = limb(best.arm[a], best.attach[a], S);
    for (int l = 0; l < 2; ++l) leg[l] = limb(best.leg[l], best.hips, Hp);
    const int left_arm = arm[0].side >= arm[1].side ? 0 : 1;
    // Shoulders: on the torso's axis (through the chest, a quarter of the torso below the arms'
    // junction) at the junction's height, ± 0.8 × the chest's half-width (the narrower side: an arm
    // lying against the body widens the other).
    const double torso_len = reach_of(best.head).dist[best.hips] - reach_of(best.head).dist[best.shoulders];
    const svg::Vec2 chest = [&] {
      const Polyline spine(tree, path_to(reach_of(best.head), best.hips));  // head end … hips
      return spine.at(reach_of(best.head).dist[best.shoulders] + 0.25 * torso_len);
    }();
    const double chest_w = std::min(half_width(chest, side), half_width(chest, -1.0 * side));
    // At the height where the arms leave the torso, else just below the neck (the arms join the
    // spine lower when held against the body), else at the arms' junction.
    auto height_of = [&](svg::Vec2 p) { return (p - chest).x * up.x + (p - chest).y * up.y; };
    const double at_junction = height_of(S);
    const double shoulder_h = height == ShoulderHeight::ArmRoots
                                  ? 0.5 * (height_of(arm[0].base) + height_of(arm[1].base))
                              : height == ShoulderHeight::BelowNeck
                                  ? std::max(at_junction, height_of(neck) - kShoulderDrop * chest_w)
                                  : at_junction;
    const svg::Vec2 shoulder_c = chest + shoulder_h * up;
    kp[kLShoulder] = shoulder_c + (0.8 * chest_w) * side;
    kp[kRShoulder] = shoulder_c - (0.8 * chest_w) * side;
    const double shoulder_spread[] = {0.8, 0.6, 0.4, 0.2};
    kp[kLElbow] = arm[left_arm].joint, kp[kRElbow] = arm[1 - left_arm].joint;
    kp[kLWrist] = arm[left_arm].end, kp[kRWrist] = arm[1 - left_arm].end;
    // Legs: hips on either side of the crotch junction, a little below it.
    const double hip_r = part.radius_at(Hp);
    const svg::Vec2 hip_c = Hp - (0.4 * hip_r) * up;
    const int left_leg = (leg[0].joint - Hp).x * side.x + (leg[0].joint - Hp).y * side.y >=
                                 (leg[1].joint - Hp).x * side.x + (leg[1].joint - Hp).y * side.y
                             ? 0
                             : 1;
    // (An arm hanging close to the hips narrows one side: the chest's width bounds it from below.)
    const double hip_w = std::max(std::min(half_width(hip_c, side), half_width(hip_c, -1.0 * side)), 0.6 * chest_w);
    kp[kLHip] = hip_c + (0.5 * hip_w) * side;
    kp[kRHip] = hip_c - (0.5 * hip_w) * side;
    const double hip_spread[] = {0.5, 0.35, 0.2};
    kp[kLKnee] = leg[left_leg].joint, kp[kRKnee] = leg[1 - left_leg].joint;
    kp[kLAnkle] = leg[left_leg].end, kp[kRAnkle] = leg[1 - left_leg].end;
    // A shoulder or hip whose bones leave the shape (an arm raised close to the head, a narrow waist)
    // moves towards the torso's axis: the widest spread whose bones all stay ≥ 90 % inside.
    const auto& bones = human_bones();
    auto worst_bone_of = [&](int joint) {
      double w = 1;
      for (const auto& b : bones)
        if (b[0] == joint || b[1] == joint) w = std::min(w, part.inside_fraction(kp[b[0]], kp[b[1]]));
      return w;
    };
    auto spread = [&](int joint, svg::Vec2 centre, double width, double sign, const double* factors, int count,
                      svg::Vec2 limb_base, svg::Vec2 junction) {
      double best_w = -1;
      svg::Vec2 best_p = kp[joint];
      for (int i = 0; i <= count + 1; ++i) {
        const svg::Vec2 root = i == count ? limb_base : junction + 0.5 * (limb_base - junction);
        kp[joint] = i < count ? centre + (sign * factors[i] * width) * side : root;
        const double w = part.contains(kp[joint]) ? worst_bone_of(joint) : 0;
        if (w >= kSpreadInside) return;
        if (w > best_w) best_w = w, best_p = kp[joint];
      }
      kp[joint] = best_p;
    };
    // An elbow or knee whose bones leave the shape (an arm against the body: the silhouette hides the
    // upper arm) moves along its limb to the nearest place where both bones stay ≥ 90 % inside.
    auto bend_joint = [&](int root, int joint, int end, const Limb& l) {
      auto worst = [&](svg::Vec2 p) {
        return std::min(part.inside_fraction(kp[root], p), part.inside_fraction(p, kp[end]));
      };
      if (worst(kp[joint]) >= 0.9) return;
      // Only the middle half of the limb: a joint at its root or its end would move nothing.
      const size_t n = l.path.size();
      std::vector<svg::Vec2> cands(l.path.begin() + n / 4, l.path.begin() + 3 * n / 4 + 1);
      std::stable_sort(cands.begin(), cands.end(), [&](svg::Vec2 a, svg::Vec2 b) {
        return svg::length(a - kp[joint]) < svg::length(b - kp[joint]);
      });
      double best_w = worst(kp[joint]);
      svg::Vec2 best_p = kp[joint];
      for (const auto& c : cands) {
        if (svg::length(c - kp[end]) <= 1) continue;
        const double w = worst(c);
        if (w >= 0.9) {
          kp[joint] = c;
          return;
        }
        if (w > best_w + 1e-9) best_w = w, best_p = c;
      }
      kp[joint] = best_p;
    };
    for (int pass = 0; pass < 2; ++pass) {
      bend_joint(kLShoulder, kLElbow, kLWrist, arm[left_arm]);
      bend_joint(kRShoulder, kRElbow, kRWrist, arm[1 - left_arm]);
      bend_joint(kLHip, kLKnee, kLAnkle, leg[left_leg]);
      bend_joint(kRHip, kRKnee, kRAnkle, leg[1 - left_leg]);
      spread(kLShoulder, shoulder_c, chest_w, 1, shoulder_spread, 4, arm[left_arm].base, S);
      spread(kRShoulder, shoulder_c, chest_w, -1, shoulder_spread, 4, arm[1 - left_arm].base, S);
      spread(kLHip, hip_c, hip_w, 1, hip_spread, 3, leg[left_leg].base, Hp);
      spread(kRHip, hip_c, hip_w, -1, hip_spread, 3, leg[1 - left_leg].base, Hp);
    }

    // Every point distinct, every bone inside.
    const auto& names = human_keypoint_names();
    for (int i = 0; i < 13; ++i)
      for (int j = 0; j < i; ++j)
        if (svg::length(kp[i] - kp[j]) < 1.0) {
          fit.why = str_cat("the ", names[j], " and ", names[i], " fall on the same spot");
          return fit;
        }
    double sum = 0, worst = 1;
    int worst_bone = 0;
    for (size_t b = 0; b < bones.size(); ++b) {
      const double f = part.inside_fraction(kp[bones[b][0]], kp[bones[b][1]]);
      sum += f;
      if (f < worst) worst = f, worst_bone = static_cast<int>(b);
    }
    if (worst < 0.75 || sum / bones.size() < 0.95) {
      const auto& wb = bones[worst_bone];
      fit.why = str_cat("the ", names[wb[0]], "–", names[wb[1]], " bone would be only ", std::lround(100 * worst),
                        "% inside the shape (all bones: ", std::lround(100 * sum / bones.size()), "% on average)");
      return fit;
    }
    fit.ok = true;
    fit.keypoints = kp;
    return fit;
  };
  HumanFit placed;
  for (const ShoulderHeight h : {ShoulderHeight::ArmRoots, ShoulderHeight::BelowNeck, ShoulderHeight::Junction}) {
    HumanFit f = place(h);
    if (f.ok) return f;
    if (placed.why.empty()) placed = f;  // report the first variant's problem
  }
  return placed;
}

}  // namespace aniclipart::rig
