// Document size rules, each case checked against rsvg-convert 2.54.7 (`rsvg-convert in.svg -o
// out.png; file out.png`); the expected PNG sizes below are what it wrote.
#include "aniclipart/svg/document_size.h"

#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "test_util.h"

using namespace aniclipart;
using namespace aniclipart::svg;

namespace {
struct SizeCase {
  const char* root_attributes;
  const char* body;
  int png_w, png_h;  // rsvg-convert's output; 0 = "has no dimensions" error
};

const char* kRect = "<rect width='10' height='10'/>";
const char* kOffsetRect = "<rect x='5' y='7' width='10' height='20'/>";

const SizeCase kCases[] = {
    {"width='100' height='50'", kRect, 100, 50},
    {"width='10.4' height='10.6'", kRect, 11, 11},
    {"width='1in' height='2cm'", kRect, 96, 76},
    {"viewBox='0 0 30 40'", kRect, 30, 40},
    {"width='50%' height='100%' viewBox='0 0 30 40'", kRect, 30, 40},
    {"", kOffsetRect, 10, 20},
    {"width='100' viewBox='0 0 30 40'", kRect, 100, 134},
    {"height='100' viewBox='0 0 30 40'", kRect, 75, 100},
    {"width='10pt' height='10pc'", kRect, 14, 160},
    {"width='10em' height='10ex'", kRect, 120, 60},
    {"width='10mm' height='0.5'", kRect, 38, 1},
    {"width='0' height='10'", kRect, 0, 0},
    {"width='50%'", kRect, 10, 10},
    {"width='100'", kOffsetRect, 10, 20},
    {"", "<rect x='5' y='7' width='10' height='20' stroke='black' stroke-width='4'/>", 14, 24},
    {"", "<g transform='scale(2)'><rect x='-5' y='7' width='10' height='20'/></g>", 20, 40},
    {"width='10.0000001' height='10'", kRect, 10, 10},
    {"width='10.0000005' height='10'", kRect, 11, 10},
    {"width='10.000001' height='10'", kRect, 11, 10},
    {"viewBox='0 0 10.0000005 10'", kRect, 11, 10},
    {"width='30' height='30' viewBox='0 0 10 20'", kRect, 30, 30},
    {"width='10em' height='10ex' font-size='20'", kRect, 200, 100},
    {"width='10em' height='10ex' style='font-size:20px'", kRect, 200, 100},
    {"width='100' height='100%'", kRect, 10, 10},
    {"width='-10' height='10'", kRect, 10, 10},
    {"width='10qq' height='20'", kRect, 10, 10},
    {"viewBox='0 0 0 10'", kRect, 0, 0},
    {"viewBox='0 0 -10 10'", kRect, 0, 0},
    {"", "", 0, 0},
    {"width='10px' height=' 10 '", kRect, 10, 10},
    {"", "<rect x='10%' width='50%' height='20'/>", 1, 20},
};
}  // namespace

TEST(document_size, matches_rsvg_convert_on_every_case) {
  for (const SizeCase& c : kCases) {
    const std::string text = std::string("<svg xmlns='http://www.w3.org/2000/svg' ") + c.root_attributes + ">" +
                             c.body + "</svg>";
    if (c.png_w == 0) {
      try {
        read_svg_string(text, "t.svg");
        ADD_FAILURE() << "expected no size: " << text;
      } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::BadInput) << text;
      }
      continue;
    }
    const Scene s = read_svg_string(text, "t.svg");
    const PixelSize px = rsvg_output_size(s.width, s.height);
    EXPECT_EQ(px.width, c.png_w) << text;
    EXPECT_EQ(px.height, c.png_h) << text;
  }
}

TEST(document_size, natural_size_converts_units_in_double) {
  // The number is single precision (2 → 2.0f); the unit conversion is double, as in librsvg:
  // rsvg-convert -w 256 -h 256 -a on a 400pt × 375pt document writes 256 × 240 (not 241, which
  // 533.333313… px, the float-rounded size, would give).
  const Scene s = test::read("<svg xmlns='http://www.w3.org/2000/svg' width='1in' height='2cm'/>");
  EXPECT_EQ(s.width, 96);
  EXPECT_EQ(s.height, 2.0 * 96 / 2.54);
  const Scene t = test::read("<svg xmlns='http://www.w3.org/2000/svg' width='400pt' height='375pt'/>");
  OutputSizeRequest r;
  r.width = r.height = 256;
  r.keep_aspect_ratio = true;
  const PixelSize px = rsvg_output_size(t.width, t.height, r);
  EXPECT_EQ(px.width, 256);
  EXPECT_EQ(px.height, 240);
}

TEST(document_size, root_preserve_aspect_ratio_maps_the_view_box) {
  // rsvg-convert -f svg on this file draws the 10x10 rect at x 7.5..22.5, y 0..15.
  const Scene s = test::read("<svg xmlns='http://www.w3.org/2000/svg' width='30' height='30' viewBox='0 0 10 20'>"
                             "<rect width='10' height='10'/></svg>");
  const auto& p = s.paths.at(0).contours.at(0).points;
  EXPECT_VEC_EQ(p[0], 7.5, 0);
  EXPECT_VEC_EQ(p[6], 22.5, 15);
}

TEST(document_size, no_size_keeps_the_drawing_in_place) {
  // rsvg-convert sizes the PNG to the ink extents but does not move the drawing.
  const Scene s = test::read(std::string("<svg xmlns='http://www.w3.org/2000/svg'>") + kOffsetRect + "</svg>");
  EXPECT_EQ(s.width, 10);
  EXPECT_EQ(s.height, 20);
  EXPECT_VEC_EQ(s.paths.at(0).contours.at(0).points[0], 5, 7);
}

TEST(view_box_transform, every_alignment_meet_and_slice) {
  const ViewBox vb{0, 0, 10, 20};
  using A = PreserveAspectRatio::Align;
  struct Case {
    A align;
    bool slice;
    Affine expected;
  } cases[] = {
      {A::None, false, Affine{3, 0, 0, 1.5, 0, 0}},          {A::XMinYMin, false, Affine{1.5, 0, 0, 1.5, 0, 0}},
      {A::XMidYMin, false, Affine{1.5, 0, 0, 1.5, 7.5, 0}},  {A::XMaxYMin, false, Affine{1.5, 0, 0, 1.5, 15, 0}},
      {A::XMidYMid, false, Affine{1.5, 0, 0, 1.5, 7.5, 0}},  {A::XMinYMax, true, Affine{3, 0, 0, 3, 0, -30}},
      {A::XMidYMid, true, Affine{3, 0, 0, 3, 0, -15}},       {A::XMaxYMid, true, Affine{3, 0, 0, 3, 0, -15}},
      {A::XMinYMid, true, Affine{3, 0, 0, 3, 0, -15}},       {A::XMidYMax, false, Affine{1.5, 0, 0, 1.5, 7.5, 0}},
      {A::XMaxYMax, false, Affine{1.5, 0, 0, 1.5, 15, 0}},
  };
  for (const Case& c : cases) {
    PreserveAspectRatio par;
    par.align = c.align;
    par.slice = c.slice;
    EXPECT_EQ(view_box_transform(vb, par, 0, 0, 30, 30), c.expected) << static_cast<int>(c.align) << c.slice;
  }
  EXPECT_EQ(view_box_transform(ViewBox{5, 5, 10, 10}, PreserveAspectRatio{}, 1, 2, 20, 20),
            (Affine{2, 0, 0, 2, -9, -8}));
}

TEST(parse_preserve_aspect_ratio, syntax) {
  PreserveAspectRatio p;
  ASSERT_TRUE(parse_preserve_aspect_ratio("defer xMaxYMin slice", p));
  EXPECT_EQ(p.align, PreserveAspectRatio::Align::XMaxYMin);
  EXPECT_TRUE(p.slice);
  ASSERT_TRUE(parse_preserve_aspect_ratio(" none ", p));
  EXPECT_EQ(p.align, PreserveAspectRatio::Align::None);
  EXPECT_FALSE(parse_preserve_aspect_ratio("xmidymid", p));
  EXPECT_FALSE(parse_preserve_aspect_ratio("xMidYMid cover", p));
}

TEST(parse_view_box, syntax_and_empty) {
  ViewBox v;
  EXPECT_EQ(parse_view_box("0,0,10,20", v), ViewBoxStatus::Ok);
  EXPECT_EQ(v.h, 20);
  EXPECT_EQ(parse_view_box(" -1 -2 3e1 4 ", v), ViewBoxStatus::Ok);
  EXPECT_EQ(v.w, 30);
  EXPECT_EQ(parse_view_box("0 0 0 10", v), ViewBoxStatus::Empty);
  EXPECT_EQ(parse_view_box("0 0 10", v), ViewBoxStatus::Invalid);
  EXPECT_EQ(parse_view_box("0 0 10 10 10", v), ViewBoxStatus::Invalid);
}

// rsvg-convert 2.54.7 with the options below on a 100x50 / 100x33 / 10.5x33.3 document.
TEST(rsvg_output_size, size_options_match_rsvg_convert) {
  auto out = [](double w, double h, std::optional<double> W, std::optional<double> H, double zoom, bool keep) {
    OutputSizeRequest r;
    r.width = W;
    r.height = H;
    r.zoom_x = r.zoom_y = zoom;
    r.keep_aspect_ratio = keep;
    const PixelSize p = rsvg_output_size(w, h, r);
    return std::make_pair(p.width, p.height);
  };
  using P = std::pair<int, int>;
  EXPECT_EQ(out(100, 50, 40, {}, 1, false), P(40, 20));
  EXPECT_EQ(out(100, 50, {}, 40, 1, false), P(80, 40));
  EXPECT_EQ(out(100, 50, 40, 40, 1, false), P(40, 40));
  EXPECT_EQ(out(100, 50, 40, 40, 1, true), P(40, 20));
  EXPECT_EQ(out(100, 50, 40, {}, 1, true), P(40, 20));
  EXPECT_EQ(out(100, 33, 41, {}, 1, false), P(41, 14));
  EXPECT_EQ(out(100, 33, 41, 400, 1, true), P(41, 14));
  EXPECT_EQ(out(10.5, 33.3f, 256, 256, 1, true), P(81, 256));
  EXPECT_EQ(out(10.5, 33.3f, {}, {}, 2, false), P(21, 67));
  EXPECT_EQ(out(10.5, 33.3f, 20, {}, 3, false), P(20, 100));
  OutputSizeRequest xy;
  xy.zoom_x = 2;
  xy.zoom_y = 3;
  const PixelSize p = rsvg_output_size(10.5, static_cast<float>(33.3), xy);
  EXPECT_EQ(p.width, 21);
  EXPECT_EQ(p.height, 100);
  EXPECT_THROW(rsvg_output_size(0, 10), Error);
}
