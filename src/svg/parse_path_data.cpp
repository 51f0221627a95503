#include "aniclipart/svg/parse_path_data.h"

#include <cstring>

#include "aniclipart/svg/arc_to_cubics.h"
#include "svg/number_lexer.h"

namespace aniclipart::svg {

namespace {

using detail::Cursor;
using detail::NumberStatus;

bool is_command(char ch) { return ch != '\0' && std::strchr("MmLlHhVvCcSsQqTtAaZz", ch) != nullptr; }
bool starts_number(char ch) { return (ch >= '0' && ch <= '9') || ch == '.' || ch == '-' || ch == '+'; }

int arg_count(char cmd) {
  switch (cmd | 0x20) {  // lower case
    case 'm': case 'l': case 't': return 2;
    case 'h': case 'v': return 1;
    case 'c': return 6;
    case 's': case 'q': return 4;
    case 'a': return 7;
    default: return 0;
  }
}

class Builder {
 public:
  explicit Builder(PathData& out) : out_(out) {}

  void move_to(Vec2 p) {
    flush();
    points_.assign(1, p);
    ends_.clear();
    cur_ = start_ = p;
  }
  void close() {
    if (points_.empty()) return;
    Contour c;
    c.points = std::move(points_);
    c.closed = true;
    out_.contours.push_back(std::move(c));
    out_.vertex_ends.push_back(std::move(ends_));
    points_.clear();
    ends_.clear();
    cur_ = start_;
  }
  void cubic(Vec2 c1, Vec2 c2, Vec2 p) {
    begin();
    points_.push_back(c1);
    points_.push_back(c2);
    points_.push_back(p);
    ends_.push_back(1);
    cur_ = p;
  }
  void line(Vec2 p) {
    const Cubic q = line_cubic(cur_, p);
    cubic(q[1], q[2], q[3]);
  }
  void arc(double rx, double ry, double rot, bool large, bool sweep, Vec2 p) {
    arcs_.clear();
    arc_to_cubics(cur_, rx, ry, rot, large, sweep, p, arcs_);
    for (const Cubic& q : arcs_) {
      cubic(q[1], q[2], q[3]);
      ends_.back() = &q == &arcs_.back();
    }
    cur_ = p;
  }
  void flush() {
    if (points_.size() > 1) {
      Contour c;
      c.points = std::move(points_);
      out_.contours.push_back(std::move(c));
      out_.vertex_ends.push_back(std::move(ends_));
    }
    points_.clear();
    ends_.clear();
  }
  Vec2 cur() const { return cur_; }

 private:
  // After Z, a drawing command starts a new subpath at the closed subpath's start.
  void begin() {
    if (points_.empty()) {
      points_.push_back(cur_);
      ends_.clear();
    }
  }
  PathData& out_;
  std::vector<Vec2> points_;
  std::vector<char> ends_;
  std::vector<Cubic> arcs_;
  Vec2 cur_, start_;
};

}  // namespace

PathData parse_path_data(std::string_view d) {
  PathData r;
  Builder b(r);
  Cursor c(d);
  char cmd = 0, prev = 0;
  Vec2 last_c2, last_q;  // reflection sources for S and T
  auto fail = [&](const char* what) {
    r.error = what;
    r.error_offset = static_cast<size_t>(c.p - d.data());
  };
  detail::skip_ws(c);
  if (c.at_end()) return r;
  if (c.peek() != 'M' && c.peek() != 'm') {
    fail("path data does not begin with a moveto");
    return r;
  }
  while (true) {
    detail::skip_ws(c);
    if (c.at_end()) break;
    const char ch = c.peek();
    if (is_command(ch)) {
      cmd = ch;
      ++c.p;
    } else if (cmd != 0 && (cmd | 0x20) != 'z' && starts_number(ch)) {
      if (cmd == 'M') cmd = 'L';
      if (cmd == 'm') cmd = 'l';
    } else {
      fail("unexpected character in path data");
      break;
    }
    if ((cmd | 0x20) == 'z') {
      b.close();
      ++r.command_count;
      prev = cmd;
      continue;
    }
    const int n = arg_count(cmd);
    double a[7];
    bool ok = true;
    detail::skip_ws(c);
    for (int i = 0; i < n && ok; ++i) {
      if (i > 0) detail::skip_comma_ws(c);
      if ((cmd | 0x20) == 'a' && (i == 3 || i == 4)) {
        bool f = false;
        ok = detail::read_flag(c, f);
        a[i] = f ? 1 : 0;
        if (!ok) fail("bad arc flag in path data");
        continue;
      }
      const NumberStatus st = detail::read_number(c, a[i]);
      if (st == NumberStatus::OutOfRange) {
        r.out_of_range = true;
        fail("number out of range or not finite in path data");
        ok = false;
      } else if (st == NumberStatus::Invalid) {
        fail("expected a number in path data");
        ok = false;
      }
    }
    if (!ok) break;
    const bool rel = cmd >= 'a';
    const Vec2 o = rel ? b.cur() : Vec2{0, 0};
    const Vec2 cur = b.cur();
    switch (cmd | 0x20) {
      case 'm':
        b.move_to(Vec2{o.x + a[0], o.y + a[1]});
        break;
      case 'l':
        b.line(Vec2{o.x + a[0], o.y + a[1]});
        break;
      case 'h':
        b.line(Vec2{rel ? cur.x + a[0] : a[0], cur.y});
        break;
      case 'v':
        b.line(Vec2{cur.x, rel ? cur.y + a[0] : a[0]});
        break;
      case 'c': {
        const Vec2 c1{o.x + a[0], o.y + a[1]}, c2{o.x + a[2], o.y + a[3]}, p{o.x + a[4], o.y + a[5]};
        b.cubic(c1, c2, p);
        last_c2 = c2;
        break;
      }
      case 's': {
        const char pl = static_cast<char>(prev | 0x20);
        const Vec2 c1 = (pl == 'c' || pl == 's') ? Vec2{2 * cur.x - last_c2.x, 2 * cur.y - last_c2.y} : cur;
        const Vec2 c2{o.x + a[0], o.y + a[1]}, p{o.x + a[2], o.y + a[3]};
        b.cubic(c1, c2, p);
        last_c2 = c2;
        break;
      }
      case 'q':
      case 't': {
        const char pl = static_cast<char>(prev | 0x20);
        Vec2 q, p;
        if ((cmd | 0x20) == 'q') {
          q = Vec2{o.x + a[0], o.y + a[1]};
          p = Vec2{o.x + a[2], o.y + a[3]};
        } else {
          q = (pl == 'q' || pl == 't') ? Vec2{2 * cur.x - last_q.x, 2 * cur.y - last_q.y} : cur;
          p = Vec2{o.x + a[0], o.y + a[1]};
        }
        const Vec2 c1{cur.x + 2.0 / 3.0 * (q.x - cur.x), cur.y + 2.0 / 3.0 * (q.y - cur.y)};
        const Vec2 c2{p.x + 2.0 / 3.0 * (q.x - p.x), p.y + 2.0 / 3.0 * (q.y - p.y)};
        b.cubic(c1, c2, p);
        last_q = q;
        break;
      }
      case 'a':
        b.arc(a[0], a[1], a[2], a[3] != 0, a[4] != 0, Vec2{o.x + a[5], o.y + a[6]});
        break;
    }
    ++r.command_count;
    prev = cmd;
    detail::skip_comma_ws(c);
  }
  b.flush();
  return r;
}

}  // namespace aniclipart::svg
