// UTF-8, character classes, lower case and NFC from generated tables.
#include "models/text/unicode.h"

#include <algorithm>

namespace aniclipart::models::unicode {
namespace {

struct UnicodeRange {
  uint32_t start;
  uint8_t flags;
};
struct LowerMap {
  uint32_t cp;
  uint32_t to[3];
};
struct CombiningRange {
  uint32_t first, last;
  uint8_t ccc;
};
struct DecompMap {
  uint32_t cp;
  uint32_t to[2];
};
struct CompMap {
  uint32_t a, b, c;
};
#include "models/text/unicode_tables.inc"

constexpr char32_t kSBase = 0xAC00, kLBase = 0x1100, kVBase = 0x1161, kTBase = 0x11A7;
constexpr int kLCount = 19, kVCount = 21, kTCount = 28, kNCount = kVCount * kTCount, kSCount = kLCount * kNCount;

uint8_t ccc(char32_t cp) {
  const auto* end = kCombining + sizeof(kCombining) / sizeof(kCombining[0]);
  auto it = std::upper_bound(kCombining, end, cp, [](char32_t c, const CombiningRange& r) { return c < r.first; });
  if (it == kCombining) return 0;
  --it;
  return cp <= it->last ? it->ccc : 0;
}

void decompose(char32_t cp, std::vector<char32_t>& out) {
  if (cp >= kSBase && cp < kSBase + kSCount) {
    const int s = cp - kSBase;
    out.push_back(kLBase + s / kNCount);
    out.push_back(kVBase + (s % kNCount) / kTCount);
    if (s % kTCount) out.push_back(kTBase + s % kTCount);
    return;
  }
  const auto* end = kDecomp + sizeof(kDecomp) / sizeof(kDecomp[0]);
  auto it = std::lower_bound(kDecomp, end, cp, [](const DecompMap& d, char32_t c) { return d.cp < c; });
  if (it == end || it->cp != cp) {
    out.push_back(cp);
    return;
  }
  decompose(it->to[0], out);
  if (it->to[1]) decompose(it->to[1], out);
}

char32_t compose(char32_t a, char32_t b) {
  if (a >= kLBase && a < kLBase + kLCount && b >= kVBase && b < kVBase + kVCount)
    return kSBase + ((a - kLBase) * kVCount + (b - kVBase)) * kTCount;
  if (a >= kSBase && a < kSBase + kSCount && (a - kSBase) % kTCount == 0 && b > kTBase && b < kTBase + kTCount)
    return a + (b - kTBase);
  const auto* end = kCompose + sizeof(kCompose) / sizeof(kCompose[0]);
  auto it = std::lower_bound(kCompose, end, std::make_pair(a, b), [](const CompMap& m, const std::pair<char32_t, char32_t>& k) {
    return m.a != k.first ? m.a < k.first : m.b < k.second;
  });
  return (it != end && it->a == a && it->b == b) ? it->c : 0;
}

bool cased(char32_t cp) {
  // Approximation of Unicode "Cased" for the Final_Sigma context: letters with a case mapping.
  return (flags(cp) & kLetter) != 0;
}

}  // namespace

std::vector<char32_t> decode_utf8(const std::string& s) {
  std::vector<char32_t> out;
  out.reserve(s.size());
  const char32_t mins[4] = {0, 0x80, 0x800, 0x10000};
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    bool ok = n >= 0 && i + n < s.size();
    char32_t cp = ok ? (n == 0 ? c : (c & (0x3F >> n))) : 0;
    for (int k = 1; ok && k <= n; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      ok = (cc & 0xC0) == 0x80;
      cp = (cp << 6) | (cc & 0x3F);
    }
    if (!ok || cp < mins[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp < 0xE000)) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    out.push_back(cp);
    i += n + 1;
  }
  return out;
}

void append_utf8(std::string& out, char32_t cp) {
  if (cp < 0x80) {
    out.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

std::string encode_utf8(const std::vector<char32_t>& cps) {
  std::string out;
  for (char32_t cp : cps) append_utf8(out, cp);
  return out;
}

uint8_t flags(char32_t cp) {
  const auto* end = kClassRanges + sizeof(kClassRanges) / sizeof(kClassRanges[0]);
  auto it = std::upper_bound(kClassRanges, end, cp, [](char32_t c, const UnicodeRange& r) { return c < r.start; });
  return it == kClassRanges ? 0 : (it - 1)->flags;
}

bool is_cjk(char32_t cp) {
  return (cp >= 0x4E00 && cp <= 0x9FFF) || (cp >= 0x3400 && cp <= 0x4DBF) || (cp >= 0x20000 && cp <= 0x2A6DF) ||
         (cp >= 0x2A700 && cp <= 0x2B73F) || (cp >= 0x2B740 && cp <= 0x2B81F) || (cp >= 0x2B820 && cp <= 0x2CEAF) ||
         (cp >= 0xF900 && cp <= 0xFAFF) || (cp >= 0x2F800 && cp <= 0x2FA1F);
}

std::vector<char32_t> lower(const std::vector<char32_t>& s) {
  std::vector<char32_t> out;
  out.reserve(s.size());
  const auto* end = kLower + sizeof(kLower) / sizeof(kLower[0]);
  for (size_t i = 0; i < s.size(); ++i) {
    const char32_t cp = s[i];
    if (cp == 0x03A3) {  // Final_Sigma: Σ after a cased letter and not before one → ς
      const bool before = i > 0 && cased(s[i - 1]);
      const bool after = i + 1 < s.size() && cased(s[i + 1]);
      out.push_back(before && !after ? 0x03C2 : 0x03C3);
      continue;
    }
    auto it = std::lower_bound(kLower, end, cp, [](const LowerMap& m, char32_t c) { return m.cp < c; });
    if (it == end || it->cp != cp) {
      out.push_back(cp);
      continue;
    }
    for (uint32_t t : it->to)
      if (t) out.push_back(t);
  }
  return out;
}

std::vector<char32_t> nfc(const std::vector<char32_t>& s) {
  std::vector<char32_t> d;
  d.reserve(s.size());
  for (char32_t cp : s) decompose(cp, d);
  // Canonical ordering: stable sort of each run of non-starters by combining class.
  for (size_t i = 0; i < d.size();) {
    if (ccc(d[i]) == 0) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < d.size() && ccc(d[j]) != 0) ++j;
    std::stable_sort(d.begin() + i, d.begin() + j, [](char32_t a, char32_t b) { return ccc(a) < ccc(b); });
    i = j;
  }
  // Canonical composition: a character joins the last starter unless a character between them has combining
  // class 0 or ≥ its own (after ordering, the last kept character has the largest class of those between).
  std::vector<char32_t> out;
  out.reserve(d.size());
  size_t starter = static_cast<size_t>(-1);
  for (char32_t cp : d) {
    const int c = ccc(cp);
    if (starter != static_cast<size_t>(-1)) {
      const bool adjacent = out.size() == starter + 1;
      const int last = ccc(out.back());
      if (adjacent || (last != 0 && last < c)) {
        const char32_t composed = compose(out[starter], cp);
        if (composed) {
          out[starter] = composed;
          continue;
        }
      }
    }
    if (c == 0) starter = out.size();
    out.push_back(cp);
  }
  return out;
}

}  // namespace aniclipart::models::unicode
