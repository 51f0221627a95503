// Variance-based median cut: colours are counted in 2^18 bins (6 bits per channel) that keep the sum
// of their exact colours; the box with the largest squared error is split along its widest axis at
// the cut that minimises the squared error, until there are as many boxes as palette entries; the
// box means are then refined by k-means over the bins.
#include "aniclipart/video/palette.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "aniclipart/core/error.h"

namespace aniclipart::video {
namespace {

constexpr int kBins = 1 << 18;

struct Entry {
  double c[3];
  double count;
};

struct Box {
  size_t begin, end;
  double sse;      // total weighted squared error around the mean
  int axis;        // axis of largest variance
};

Box make_box(const std::vector<Entry>& e, size_t begin, size_t end) {
  double n = 0, s[3] = {0, 0, 0}, s2[3] = {0, 0, 0};
  for (size_t i = begin; i < end; ++i)
    for (int a = 0; a < 3; ++a) {
      s[a] += e[i].count * e[i].c[a];
      s2[a] += e[i].count * e[i].c[a] * e[i].c[a];
    }
  for (size_t i = begin; i < end; ++i) n += e[i].count;
  Box b{begin, end, 0, 0};
  double best = -1;
  for (int a = 0; a < 3; ++a) {
    const double var = std::max(0.0, s2[a] - s[a] * s[a] / n);
    b.sse += var;
    if (var > best) best = var, b.axis = a;
  }
  return b;
}

Rgb8 mean_color(const std::vector<Entry>& e, const Box& b) {
  double n = 0, s[3] = {0, 0, 0};
  for (size_t i = b.begin; i < b.end; ++i) {
    n += e[i].count;
    for (int a = 0; a < 3; ++a) s[a] += e[i].count * e[i].c[a];
  }
  auto ch = [&](int a) { return static_cast<uint8_t>(std::clamp(std::lround(s[a] / n), 0L, 255L)); };
  return {ch(0), ch(1), ch(2)};
}

const std::array<int, 64>& bayer8() {
  static const std::array<int, 64> m = [] {
    std::array<int, 64> t{};
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        // Bit-reversed interleave of x^y and y gives the classic recursive Bayer matrix.
        int v = 0;
        const int xy = x ^ y;
        for (int bit = 0; bit < 3; ++bit) {
          v = (v << 1) | ((xy >> (2 - bit)) & 1);
          v = (v << 1) | ((y >> (2 - bit)) & 1);
        }
        t[y * 8 + x] = v;
      }
    return t;
  }();
  return m;
}

}  // namespace

ColorHistogram::ColorHistogram() : count_(kBins, 0), sum_(3 * kBins, 0), distinct_(1024, ~0u) {}

void ColorHistogram::add(const uint8_t* rgb, const uint8_t* mask, size_t n) {
  uint32_t last = ~0u;
  for (size_t i = 0; i < n; ++i) {
    if (mask && !mask[i]) continue;
    const uint32_t r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
    const uint32_t bin = ((r >> 2) << 12) | ((g >> 2) << 6) | (b >> 2);
    ++count_[bin];
    sum_[3 * bin] += r, sum_[3 * bin + 1] += g, sum_[3 * bin + 2] += b;
    const uint32_t c = (r << 16) | (g << 8) | b;
    if (many_ || c == last) continue;
    last = c;
    // Linear probing in a 1024-slot table (at most 257 entries: never full).
    uint32_t slot = (c * 2654435761u) >> 22;
    while (distinct_[slot] != ~0u && distinct_[slot] != c) slot = (slot + 1) & 1023;
    if (distinct_[slot] == ~0u) {
      distinct_[slot] = c;
      if (++n_distinct_ > 256) many_ = true;
    }
  }
}

namespace {

// A cut of box entries [begin, end) (sorted along `axis`) minimising the two halves' squared error
// along that axis: SSE(left) + SSE(right) = Σc² − S_l²/n_l − S_r²/n_r, so maximise S_l²/n_l + S_r²/n_r.
size_t best_cut(const std::vector<Entry>& e, size_t begin, size_t end, int axis) {
  double n = 0, s = 0;
  for (size_t i = begin; i < end; ++i) n += e[i].count, s += e[i].count * e[i].c[axis];
  double nl = 0, sl = 0, best = -1;
  size_t cut = begin + 1;
  for (size_t i = begin; i + 1 < end; ++i) {
    nl += e[i].count, sl += e[i].count * e[i].c[axis];
    const double nr = n - nl, sr = s - sl;
    const double score = sl * sl / nl + sr * sr / nr;
    if (score > best) best = score, cut = i + 1;
  }
  return cut;
}

// Lloyd iterations: each bin goes to its nearest palette colour, each colour moves to the mean of its bins.
void refine(const std::vector<Entry>& e, std::vector<std::array<double, 3>>& centers, int iterations) {
  const size_t k = centers.size();
  for (int it = 0; it < iterations; ++it) {
    std::vector<std::array<double, 4>> acc(k, {0, 0, 0, 0});
    for (const Entry& x : e) {
      size_t best = 0;
      double bd = std::numeric_limits<double>::max();
      for (size_t j = 0; j < k; ++j) {
        const double dr = x.c[0] - centers[j][0], dg = x.c[1] - centers[j][1], db = x.c[2] - centers[j][2];
        const double d = dr * dr + dg * dg + db * db;
        if (d < bd) bd = d, best = j;
      }
      for (int a = 0; a < 3; ++a) acc[best][a] += x.count * x.c[a];
      acc[best][3] += x.count;
    }
    for (size_t j = 0; j < k; ++j)
      if (acc[j][3] > 0)
        for (int a = 0; a < 3; ++a) centers[j][a] = acc[j][a] / acc[j][3];
  }
}

}  // namespace

Palette ColorHistogram::palette(int max_colors) const {
  ANICLIPART_CHECK(max_colors >= 1 && max_colors <= 256, "max_colors must be in 1..256, got ", max_colors);
  Palette p;
  if (!many_ && n_distinct_ <= static_cast<size_t>(max_colors)) {
    std::vector<uint32_t> colors;
    for (uint32_t c : distinct_)
      if (c != ~0u) colors.push_back(c);
    std::sort(colors.begin(), colors.end());
    for (uint32_t c : colors)
      p.colors.push_back({static_cast<uint8_t>(c >> 16), static_cast<uint8_t>(c >> 8), static_cast<uint8_t>(c)});
    if (p.colors.empty()) p.colors.push_back({0, 0, 0});
    p.exact = true;
    return p;
  }
  std::vector<Entry> e;
  for (int bin = 0; bin < kBins; ++bin)
    if (count_[bin]) {
      const double n = static_cast<double>(count_[bin]);
      e.push_back({{sum_[3 * bin] / n, sum_[3 * bin + 1] / n, sum_[3 * bin + 2] / n}, n});
    }
  std::vector<Box> boxes{make_box(e, 0, e.size())};
  while (static_cast<int>(boxes.size()) < max_colors) {
    int pick = -1;
    for (size_t i = 0; i < boxes.size(); ++i)
      if (boxes[i].end - boxes[i].begin > 1 && (pick < 0 || boxes[i].sse > boxes[pick].sse)) pick = static_cast<int>(i);
    if (pick < 0 || boxes[pick].sse <= 0) break;
    const Box b = boxes[pick];
    const int a = b.axis;
    std::sort(e.begin() + b.begin, e.begin() + b.end, [a](const Entry& x, const Entry& y) { return x.c[a] < y.c[a]; });
    const size_t cut = best_cut(e, b.begin, b.end, a);
    boxes[pick] = make_box(e, b.begin, cut);
    boxes.push_back(make_box(e, cut, b.end));
  }
  std::vector<std::array<double, 3>> centers;
  for (const Box& b : boxes) {
    const Rgb8 m = mean_color(e, b);
    centers.push_back({static_cast<double>(m.r), static_cast<double>(m.g), static_cast<double>(m.b)});
  }
  refine(e, centers, 4);
  for (const auto& c : centers) {
    auto ch = [](double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); };
    p.colors.push_back({ch(c[0]), ch(c[1]), ch(c[2])});
  }
  return p;
}

PaletteMapper::PaletteMapper(const Palette& palette) : palette_(palette), cache_(size_t{1} << 16, ~0u) {
  ANICLIPART_CHECK(!palette.colors.empty() && palette.colors.size() <= 256, "palette must have 1..256 colours, got ",
                   palette.colors.size());
  for (size_t i = 0; i < palette.colors.size(); ++i) by_red_.push_back(static_cast<uint8_t>(i));
  std::stable_sort(by_red_.begin(), by_red_.end(),
                   [this](uint8_t a, uint8_t b) { return palette_.colors[a].r < palette_.colors[b].r; });
}

uint8_t PaletteMapper::nearest(int r, int g, int b) {
  const uint32_t key = (static_cast<uint32_t>(r) << 16) | (static_cast<uint32_t>(g) << 8) | static_cast<uint32_t>(b);
  uint32_t& slot = cache_[(key * 2654435761u) >> 16];
  if ((slot >> 8) == key && slot != ~0u) return static_cast<uint8_t>(slot & 0xff);
  // Entries sorted by red: search outwards from r and stop once the red distance alone exceeds
  // the best squared distance found (ties go to the lower palette index, as a full scan would).
  const size_t n = by_red_.size();
  size_t hi = std::lower_bound(by_red_.begin(), by_red_.end(), r,
                               [this](uint8_t i, int v) { return palette_.colors[i].r < v; }) -
              by_red_.begin();
  size_t lo = hi;  // candidates: [0, lo) below, [hi, n) above
  int best = -1, best_d = std::numeric_limits<int>::max();
  auto consider = [&](uint8_t i) {
    const Rgb8& c = palette_.colors[i];
    const int dr = r - c.r, dg = g - c.g, db = b - c.b;
    const int d = dr * dr + dg * dg + db * db;
    if (d < best_d || (d == best_d && i < best)) best_d = d, best = i;
  };
  while (lo > 0 || hi < n) {
    bool progressed = false;
    if (hi < n) {
      const int dr = palette_.colors[by_red_[hi]].r - r;
      if (dr * dr <= best_d) consider(by_red_[hi++]), progressed = true;
      else hi = n;
    }
    if (lo > 0) {
      const int dr = r - palette_.colors[by_red_[lo - 1]].r;
      if (dr * dr <= best_d) consider(by_red_[--lo]), progressed = true;
      else lo = 0;
    }
    if (!progressed && lo == 0 && hi == n) break;
  }
  slot = (key << 8) | static_cast<uint32_t>(best);
  return static_cast<uint8_t>(best);
}

std::vector<uint8_t> PaletteMapper::map(const uint8_t* rgb, const uint8_t* mask, int width, int height, Dither dither,
                                        uint8_t masked_index) {
  const size_t n = static_cast<size_t>(width) * height;
  std::vector<uint8_t> out(n, masked_index);
  if (palette_.exact) dither = Dither::None;
  if (dither == Dither::None) {
    for (size_t i = 0; i < n; ++i)
      if (!mask || mask[i]) out[i] = nearest(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
    return out;
  }
  if (dither == Dither::Ordered) {
    // Amplitude: half the palette's typical spacing (median distance to the nearest other entry);
    // larger amplitudes push pixels off the colours the palette covers (measured: more error).
    std::vector<double> spacing;
    const auto& pc = palette_.colors;
    for (size_t i = 0; i < pc.size(); ++i) {
      double best = 1e9;
      for (size_t j = 0; j < pc.size(); ++j) {
        if (i == j) continue;
        const double dr = pc[i].r - pc[j].r, dg = pc[i].g - pc[j].g, db = pc[i].b - pc[j].b;
        best = std::min(best, std::sqrt(dr * dr + dg * dg + db * db));
      }
      spacing.push_back(best);
    }
    std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
    const double amplitude = std::clamp(0.5 * spacing[spacing.size() / 2], 2.0, 16.0);
    const auto& m = bayer8();
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        if (mask && !mask[i]) continue;
        const int off = static_cast<int>(std::lround(((m[(y & 7) * 8 + (x & 7)] + 0.5) / 64.0 - 0.5) * amplitude));
        auto ch = [&](int c) { return std::clamp(rgb[3 * i + c] + off, 0, 255); };
        out[i] = nearest(ch(0), ch(1), ch(2));
      }
    return out;
  }
  // Floyd–Steinberg, serpentine; errors in 1/16 units.
  std::vector<int> cur(3 * (width + 2), 0), next(3 * (width + 2), 0);
  for (int y = 0; y < height; ++y) {
    std::fill(next.begin(), next.end(), 0);
    const bool ltr = (y % 2) == 0;
    for (int k = 0; k < width; ++k) {
      const int x = ltr ? k : width - 1 - k;
      const size_t i = static_cast<size_t>(y) * width + x;
      if (mask && !mask[i]) continue;
      int v[3];
      for (int c = 0; c < 3; ++c) v[c] = std::clamp(rgb[3 * i + c] + (cur[3 * (x + 1) + c] + 8) / 16, 0, 255);
      const uint8_t idx = nearest(v[0], v[1], v[2]);
      out[i] = idx;
      const Rgb8& q = palette_.colors[idx];
      const int err[3] = {v[0] - q.r, v[1] - q.g, v[2] - q.b};
      const int fwd = ltr ? 1 : -1;
      for (int c = 0; c < 3; ++c) {
        cur[3 * (x + 1 + fwd) + c] += err[c] * 7;
        next[3 * (x + 1 - fwd) + c] += err[c] * 3;
        next[3 * (x + 1) + c] += err[c] * 5;
        next[3 * (x + 1 + fwd) + c] += err[c] * 1;
      }
    }
    std::swap(cur, next);
  }
  return out;
}

}  // namespace aniclipart::video
