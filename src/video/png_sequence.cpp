#include "aniclipart/video/png_sequence.h"

#include <cctype>
#include <filesystem>
#include <system_error>

#include "aniclipart/core/error.h"
#include "aniclipart/video/frames.h"

namespace aniclipart::video {
namespace {

// A printf-style pattern with one integer conversion, split into what comes before and after it.
struct Pattern {
  std::string before, after;
  int width = 0;
  bool zero = false;
};

// Returns false when `s` has no conversion at all (then it names a directory); throws on a pattern
// that is not exactly one %d / %0Nd (plus literal %%).
bool parse_pattern(const std::string& s, Pattern& p) {
  int conversions = 0;
  std::string* out = &p.before;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      *out += s[i];
      continue;
    }
    if (i + 1 < s.size() && s[i + 1] == '%') {
      *out += '%';
      ++i;
      continue;
    }
    size_t j = i + 1;
    bool zero = false;
    if (j < s.size() && s[j] == '0') zero = true, ++j;
    int width = 0;
    while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j])) && width < 100) width = width * 10 + (s[j++] - '0');
    if (j >= s.size() || s[j] != 'd' || width > 32)
      throw usage_error("write_png_sequence: '" + s + "': only %d or %0Nd (N ≤ 32) may follow % (write %% for a literal %)");
    if (++conversions > 1) throw usage_error("write_png_sequence: '" + s + "' has more than one %d");
    p.zero = zero;
    p.width = width;
    out = &p.after;
    i = j;
  }
  return conversions == 1;
}

std::string expand(const Pattern& p, size_t index) {
  std::string digits = std::to_string(index);
  if (static_cast<int>(digits.size()) < p.width) digits.insert(0, p.width - digits.size(), p.zero ? '0' : ' ');
  return p.before + digits + p.after;
}

}  // namespace

std::vector<std::string> write_png_sequence(const std::string& dir_or_pattern,
                                            const std::vector<imageio::ImageRgba8>& frames) {
  check_frames(frames, "write_png_sequence", dir_or_pattern);
  Pattern pattern;
  if (!parse_pattern(dir_or_pattern, pattern)) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path dir(dir_or_pattern);
    if (!fs::is_directory(dir, ec)) {
      if (fs::exists(dir, ec)) throw input_error(dir_or_pattern, "exists and is not a directory");
      if (!fs::create_directory(dir, ec) && !fs::is_directory(dir))
        throw input_error(dir_or_pattern, "cannot create the directory: " + ec.message());
    }
    pattern = Pattern{(dir / "frame_").string(), ".png", 4, true};
  }
  std::vector<std::string> paths;
  for (size_t i = 0; i < frames.size(); ++i) paths.push_back(expand(pattern, i));
  for (size_t i = 0; i < frames.size(); ++i) imageio::write_png(paths[i], frames[i]);
  return paths;
}

}  // namespace aniclipart::video
