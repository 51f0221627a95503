// Document structure: groups, transforms, use/symbol, switch, display/visibility, opacity groups,
// warnings, and bad input.
#include "aniclipart/svg/read_svg.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/geometry.h"
#include "test_paths.h"
#include "test_util.h"

using namespace aniclipart;
using namespace aniclipart::svg;
using svg::test::doc;
using svg::test::error_of;
using svg::test::read;

namespace {
Vec2 first_point(const Scene& s, size_t i = 0) { return s.paths.at(i).contours.at(0).points.at(0); }

// The BadInput message for `text`, or a failure.
std::string bad(const std::string& text, const ReadOptions& o = {}) {
  try {
    read_svg_string(text, "bad.svg", o);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bad.svg: ", 0), 0u) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error for: " << text.substr(0, 200);
  return "";
}
}  // namespace

TEST(read_svg_string, every_shape_element_and_paint_order) {
  const Scene s = read(doc("<path id='p' d='M0 0h1v1z'/><rect width='1' height='1'/><circle r='1'/>"
                           "<ellipse rx='1' ry='2'/><line x2='3'/><polyline points='0 0 1 1'/>"
                           "<polygon points='0 0 1 1 0 1'/>"));
  ASSERT_EQ(s.paths.size(), 7u);
  const char* names[] = {"path", "rect", "circle", "ellipse", "line", "polyline", "polygon"};
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(s.paths[i].element, names[i]);
  EXPECT_EQ(s.paths[0].id, "p");
  EXPECT_EQ(s.paths[1].id, "");
  EXPECT_TRUE(s.warnings.empty());
}

TEST(read_svg_string, nested_group_transforms_compose) {
  const Scene s = read(doc("<g transform='translate(10 20)'><g transform='scale(2)'>"
                           "<rect x='1' y='1' width='1' height='1' transform='rotate(90)'/></g></g>"));
  // rotate(90) maps (1,1) to (-1,1); scale(2) to (-2,2); translate to (8,22).
  EXPECT_VEC_NEAR(first_point(s), 8, 22, 1e-12);
}

TEST(read_svg_string, view_box_with_units_scales_points) {
  const Scene s = read(doc("<rect x='1' y='2' width='3' height='4'/>", "width='2in' height='1in' viewBox='0 0 20 10'"));
  EXPECT_EQ(s.width, 192);
  EXPECT_VEC_EQ(first_point(s), 9.6, 19.2);
}

TEST(read_svg_string, group_ancestry_ids) {
  const Scene s = read(doc("<g id='body'><g><a id='link'><rect id='r' width='1' height='1'/></a></g></g>"));
  EXPECT_EQ(s.paths.at(0).groups, (std::vector<std::string>{"body", "", "link"}));
}

TEST(read_svg_string, use_with_x_y_and_both_href_forms) {
  const Scene s = read(doc("<defs><rect id='r' width='2' height='2'/></defs>"
                           "<use id='u1' href='#r' x='10' y='5'/><use xlink:href='#r' transform='translate(1 1)' x='1'/>"));
  ASSERT_EQ(s.paths.size(), 2u);
  EXPECT_VEC_EQ(first_point(s, 0), 10, 5);
  EXPECT_VEC_EQ(first_point(s, 1), 2, 1);
  EXPECT_EQ(s.paths[0].groups, (std::vector<std::string>{"u1"}));
  EXPECT_EQ(s.paths[0].id, "r");
}

TEST(read_svg_string, use_inherits_style_from_the_use_not_the_definition_site) {
  const Scene s = read(doc("<g fill='red'><rect id='r' width='1' height='1'/></g>"
                           "<use href='#r' fill='blue'/><use href='#r'/>"));
  ASSERT_EQ(s.paths.size(), 3u);
  EXPECT_EQ(s.paths[0].fill.color, (Rgba{1, 0, 0, 1}));
  EXPECT_EQ(s.paths[1].fill.color, (Rgba{0, 0, 1, 1}));
  EXPECT_EQ(s.paths[2].fill.color, (Rgba{0, 0, 0, 1}));
}

TEST(read_svg_string, symbol_with_view_box_and_use_size) {
  const Scene s = read(doc("<symbol id='s' viewBox='0 0 10 10'><rect width='10' height='10'/></symbol>"
                           "<use href='#s' x='5' y='5' width='20' height='40'/>"));
  ASSERT_EQ(s.paths.size(), 1u);
  const Box b = contours_bbox(s.paths[0].contours);
  // 10x10 viewBox in 20x40, xMidYMid meet: scale 2, centred vertically (+10).
  EXPECT_DOUBLE_EQ(b.x0, 5);
  EXPECT_DOUBLE_EQ(b.y0, 15);
  EXPECT_DOUBLE_EQ(b.x1, 25);
  EXPECT_DOUBLE_EQ(b.y1, 35);
  EXPECT_EQ(s.paths[0].groups, (std::vector<std::string>{"", "s"}));
}

TEST(read_svg_string, symbol_is_not_rendered_directly_nor_defs) {
  const Scene s = read(doc("<symbol id='s'><rect width='1' height='1'/></symbol><defs><rect width='1' height='1'/></defs>"));
  EXPECT_TRUE(s.paths.empty());
}

TEST(read_svg_string, nested_svg_viewport) {
  const Scene s = read(doc("<svg x='10' y='10' width='20' height='20' viewBox='0 0 2 2'><rect width='1' height='1'/></svg>"));
  const Box b = contours_bbox(s.paths.at(0).contours);
  EXPECT_DOUBLE_EQ(b.x0, 10);
  EXPECT_DOUBLE_EQ(b.x1, 20);
}

TEST(read_svg_string, switch_renders_the_first_passing_child) {
  const Scene s = read(doc("<switch><g requiredExtensions='http://ns.adobe.com/AdobeIllustrator/10.0/'>"
                           "<rect id='no' width='1' height='1'/></g><rect id='fr' systemLanguage='fr' width='1' height='1'/>"
                           "<rect id='yes' systemLanguage='de, en-US' width='1' height='1'/><rect id='no2' width='1' height='1'/>"
                           "</switch>"));
  ASSERT_EQ(s.paths.size(), 1u);
  EXPECT_EQ(s.paths[0].id, "yes");
}

TEST(read_svg_string, display_none_skips_subtrees_also_through_use) {
  const Scene s = read(doc("<g display='none'><rect id='a' width='1' height='1'/></g>"
                           "<rect id='b' style='display:none' width='1' height='1'/>"
                           "<g id='c' style='display:none'><rect id='d' width='1' height='1'/></g>"
                           "<use href='#d'/><use href='#b'/>"));
  ASSERT_EQ(s.paths.size(), 1u);  // only the use of #d (display is not inherited through use)
  EXPECT_EQ(s.paths[0].id, "d");
}

TEST(read_svg_string, visibility_hidden_keeps_geometry_paints_nothing_child_can_override) {
  const Scene s = read(doc("<g visibility='hidden'><rect id='h' width='1' height='1' stroke='red'/>"
                           "<rect id='v' visibility='visible' width='1' height='1'/></g>"
                           "<rect id='c' visibility='collapse' width='1' height='1'/>"));
  ASSERT_EQ(s.paths.size(), 3u);
  EXPECT_EQ(s.paths[0].fill.kind, Paint::Kind::None);
  EXPECT_EQ(s.paths[0].stroke.kind, Paint::Kind::None);
  EXPECT_EQ(s.paths[1].fill.kind, Paint::Kind::Solid);
  EXPECT_EQ(s.paths[2].fill.kind, Paint::Kind::None);
}

TEST(read_svg_string, opacity_groups_nest_and_element_opacity_is_the_paths) {
  const Scene s = read(doc("<g id='a' opacity='0.5'><rect id='r1' width='1' height='1' opacity='0.25'/>"
                           "<g id='b' opacity='0.8'><rect id='r2' width='1' height='1'/></g>"
                           "<g id='plain'><rect id='r3' width='1' height='1'/></g></g>"
                           "<g id='unused' opacity='0.1'/><rect id='r4' width='1' height='1'/>"));
  ASSERT_EQ(s.opacity_groups.size(), 2u);  // groups without paths are not created
  EXPECT_EQ(s.opacity_groups[0].id, "a");
  EXPECT_EQ(s.opacity_groups[0].opacity, 0.5f);
  EXPECT_EQ(s.opacity_groups[0].parent, -1);
  EXPECT_EQ(s.opacity_groups[1].id, "b");
  EXPECT_EQ(s.opacity_groups[1].parent, 0);
  EXPECT_EQ(s.paths[0].opacity, 0.25f);
  EXPECT_EQ(s.paths[0].opacity_group, 0);
  EXPECT_EQ(s.paths[1].opacity_group, 1);
  EXPECT_EQ(s.paths[2].opacity_group, 0);
  EXPECT_EQ(s.paths[3].opacity_group, -1);
}

TEST(read_svg_string, use_opacity_makes_an_opacity_group) {
  const Scene s = read(doc("<rect id='r' width='1' height='1'/><use id='u' href='#r' opacity='0.5'/>"));
  ASSERT_EQ(s.paths.size(), 2u);
  ASSERT_EQ(s.opacity_groups.size(), 1u);
  EXPECT_EQ(s.opacity_groups[0].id, "u");
  EXPECT_EQ(s.paths[1].opacity_group, 0);
}

TEST(read_svg_string, invisible_paths_are_kept) {
  const Scene s = read(doc("<rect width='1' height='1' fill='none'/><rect width='1' height='1' fill-opacity='0'/>"));
  EXPECT_EQ(s.paths.size(), 2u);
}

TEST(read_svg_string, one_warning_per_unsupported_kind_with_counts) {
  const Scene s = read(doc("<text>a</text><text>b</text><image href='missing.png'/><foreignObject/>"
                           "<rect width='1' height='1' filter='url(#f)'/><rect width='1' height='1' clip-path='url(#c)'/>"
                           "<rect width='1' height='1' mask='url(#m)'/><pattern id='p'/><rect width='1' height='1' fill='url(#p)'/>"
                           "<path d='M0 0L1 1' marker-end='url(#m)'/><blink/><animate/>"));
  const std::vector<std::string> expected = {
      "<image> whose file is missing not drawn (1 occurrence)",
      "<foreignObject> elements not rendered (1 occurrence)",
      "filter references a missing or non-<filter> element (ignored) (1 occurrence)",
      "clip-path references a missing or non-<clipPath> element (ignored) (1 occurrence)",
      "mask references a missing or non-<mask> element (ignored) (1 occurrence)",
      "marker references a missing or non-<marker> element (ignored) (1 occurrence)",
      "unknown element <blink> ignored (1 occurrence)",
      "SMIL animation elements (<animate>) ignored: the static document is used (1 occurrence)"};
  EXPECT_EQ(s.warnings, expected);
  EXPECT_EQ(s.paths.size(), 7u);  // the shapes (and the two texts' outlines) are still drawn, without the effects
}

TEST(read_svg_string, malformed_path_data_is_drawn_up_to_the_error_with_a_warning) {
  const Scene s = read(doc("<path d='M0 0 L10 0 L10 10 L x'/>"));
  ASSERT_EQ(s.paths.size(), 1u);
  EXPECT_EQ(s.paths[0].contours[0].segment_count(), 2u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("malformed path data"), std::string::npos);
}

TEST(read_svg_string, foreign_namespace_elements_and_svg_prefix) {
  const Scene s = read("<svg:svg xmlns:svg='http://www.w3.org/2000/svg' xmlns:inkscape='x' width='10' height='10'>"
                       "<inkscape:thing/><svg:g><svg:rect width='1' height='1'/></svg:g></svg:svg>");
  EXPECT_EQ(s.paths.size(), 1u);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(read_svg_string, bad_input_not_xml_not_svg_empty) {
  EXPECT_NE(bad("").find("not a well-formed XML document"), std::string::npos);
  EXPECT_NE(bad("hello").find("not a well-formed XML document"), std::string::npos);
  EXPECT_NE(bad("<svg><g></svg>").find("line 1"), std::string::npos);
  EXPECT_NE(bad("<html/>").find("root element is <html>"), std::string::npos);
  EXPECT_NE(bad("<svg xmlns='http://www.w3.org/2000/svg' width='0' height='10'/>").find("no size"), std::string::npos);
  EXPECT_NE(bad("<svg xmlns='http://www.w3.org/2000/svg'/>").find("no size"), std::string::npos);
}

TEST(read_svg_string, bad_input_absurd_numbers) {
  EXPECT_NE(bad(doc("<path d='M0 0 L1e400 1'/>")).find("number out of range or not finite in path data"), std::string::npos);
  EXPECT_NE(bad(doc("<path d='M0 0 L1e300 1'/>")).find("coordinates out of range"), std::string::npos);
  EXPECT_NE(bad(doc("<g transform='scale(1e300)'><path d='M1 1 L2 2'/></g>")).find("out of range"), std::string::npos);
  EXPECT_NE(bad(doc("<rect width='1e999' height='1'/>")).find("number out of range or not finite in attribute width"),
            std::string::npos);
  EXPECT_NE(bad(doc("", "width='1e300' height='10'")).find("exceeds the limit"), std::string::npos);
  EXPECT_NE(bad(doc("", "width='1e999' height='10'")).find("out of range"), std::string::npos);
  EXPECT_NE(bad(doc("<path d='M0 0 l1e308 0 l1e308 0'/>")).find("out of range"), std::string::npos);
  EXPECT_NE(bad(doc("<polygon points='0 0 1e999 1'/>")).find("out of range"), std::string::npos);
}

TEST(read_svg_string, nan_and_inf_in_attributes_are_bad_input) {
  EXPECT_NE(bad(doc("<rect width='NaN' height='1'/>")).find("not finite in attribute width"), std::string::npos);
  EXPECT_NE(bad(doc("<rect width='2' height='inf'/>")).find("not finite"), std::string::npos);
  EXPECT_NE(bad(doc("<path d='M0 0 L NaN 1'/>")).find("not finite in path data"), std::string::npos);
  EXPECT_NE(bad(doc("<polyline points='0 0 1 Infinity'/>")).find("not finite"), std::string::npos);
  EXPECT_NE(bad(doc("", "width='NaN' height='10'")).find("not finite"), std::string::npos);
  // In a transform the list is invalid and ignored (as librsvg does), with a warning.
  const Scene s = read(doc("<g transform='scale(nan)'><rect width='1' height='1'/></g>"));
  EXPECT_EQ(s.paths.size(), 1u);
  EXPECT_EQ(s.warnings.size(), 1u);
}

TEST(read_svg_string, deep_nesting_is_refused_without_recursion) {
  std::string body;
  for (int i = 0; i < 100000; ++i) body += "<g>";
  body += "<rect width='1' height='1'/>";
  for (int i = 0; i < 100000; ++i) body += "</g>";
  EXPECT_NE(bad(doc(body)).find("nested deeper than 512 levels"), std::string::npos);
  std::string ok;
  for (int i = 0; i < 400; ++i) ok += "<g>";
  ok += "<rect width='1' height='1'/>";
  for (int i = 0; i < 400; ++i) ok += "</g>";
  EXPECT_EQ(read(doc(ok)).paths.size(), 1u);
}

TEST(read_svg_string, use_cycles_render_nothing_of_the_cycle_and_warn) {
  // As librsvg and resvg: the cyclic <use> is skipped, the rest of the document is drawn.
  for (const char* body : {"<g id='a'><use href='#a'/></g>", "<use id='a' href='#b'/><use id='b' href='#a'/>",
                           "<use id='a' href='#a'/>", "<g id='g'><rect width='1' height='1'/><use href='#u'/></g>"
                           "<use id='u' href='#g'/>"}) {
    const Scene s = read(doc(std::string(body) + "<rect id='kept' width='2' height='2'/>"));
    ASSERT_FALSE(s.paths.empty()) << body;
    EXPECT_EQ(s.paths.back().id, "kept") << body;
    ASSERT_FALSE(s.warnings.empty()) << body;
    EXPECT_NE(s.warnings[0].find("reference cycle"), std::string::npos) << body;
  }
  // The last case: the group's own rect is drawn once, neither use expands.
  const Scene s = read(doc("<g id='g'><rect id='r' width='1' height='1'/><use href='#u'/></g><use id='u' href='#g'/>"));
  EXPECT_EQ(s.paths.size(), 1u);
}

TEST(read_svg_string, internal_dtd_entities_are_expanded) {
  const Scene s = read_svg_string(
      "<!DOCTYPE svg [ <!ENTITY c \"#008000\"> <!ENTITY R \"<rect id='r' width='4' height='4' fill='&c;'/>\"> ]>"
      "<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'><g>&R;</g></svg>", "entities.svg");
  ASSERT_EQ(s.paths.size(), 1u);
  EXPECT_EQ(s.paths[0].id, "r");
  EXPECT_FLOAT_EQ(s.paths[0].fill.color.g, 128.0f / 255.0f);
  // An entity bomb is refused, naming the file.
  std::string bomb = "<!DOCTYPE svg [ <!ENTITY a0 \"xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx\">";
  for (int i = 1; i < 12; ++i) {
    std::string eight;
    for (int k = 0; k < 8; ++k) eight += "&a" + std::to_string(i - 1) + ";";
    bomb += "<!ENTITY a" + std::to_string(i) + " \"" + eight + "\">";
  }
  bomb += "]><svg xmlns='http://www.w3.org/2000/svg' width='1' height='1'><title>&a11;</title></svg>";
  try {
    read_svg_string(bomb, "bomb.svg");
    FAIL() << "an entity bomb was expanded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bomb.svg"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("entity expansion"), std::string::npos);
  }
}

TEST(read_svg_string, use_bombs_hit_the_element_limit) {
  std::string body = "<rect id='l0' width='1' height='1'/>";
  for (int i = 1; i <= 12; ++i) {
    body += "<g id='l" + std::to_string(i) + "'>";
    for (int k = 0; k < 10; ++k) body += "<use href='#l" + std::to_string(i - 1) + "'/>";
    body += "</g>";
  }
  EXPECT_NE(bad(doc("<defs>" + body + "</defs><use href='#l12'/>")).find("more than 250000 elements"),
            std::string::npos);
}

TEST(read_svg_string, point_limit) {
  ReadOptions o;
  o.max_points = 100;
  std::string d = "M0 0";
  for (int i = 0; i < 50; ++i) d += " L1 1";
  EXPECT_NE(bad(doc("<path d='" + d + "'/>"), o).find("more than 100"), std::string::npos);
}

TEST(read_svg_string, million_commands_read_completely) {
  std::string d = "M0 0";
  d.reserve(8000000);
  for (int i = 0; i < 1000000; ++i) d += (i % 2) ? " L1 1" : " L0 2";
  const Scene s = read(doc("<path d='" + d + "'/>"));
  ASSERT_EQ(s.paths.size(), 1u);
  EXPECT_EQ(s.paths[0].contours[0].segment_count(), 1000000u);
}

TEST(read_svg_file, missing_file_and_directory_name_the_file) {
  const std::string missing = aniclipart::test::temp_dir() + "/aniclipart_no_such_file.svg";
  const std::string msg = error_of([&] { read_svg_file(missing); });
  EXPECT_EQ(msg.rfind(missing, 0), 0u) << msg;
  try {
    read_svg_file(missing);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
  }
}

TEST(read_svg_file, a_png_is_named_as_such) {
  const std::string png = aniclipart::test::temp_dir() + "/aniclipart_read_svg_a_png.svg";
  std::ofstream(png, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
  const std::string msg = error_of([&] { read_svg_file(png); });
  EXPECT_EQ(msg.rfind(png, 0), 0u) << msg;
  EXPECT_NE(msg.find("PNG image, not an SVG"), std::string::npos) << msg;
}

TEST(read_svg_file, reads_the_test_data) {
  const Scene s = read_svg_file(aniclipart::test::data_path("svg/shapes.svg"));
  EXPECT_EQ(s.width, 64);
  EXPECT_EQ(s.paths.size(), 4u);
}

TEST(read_svg_string, nested_viewports_clip_their_content_when_it_overflows) {
  using Role = OpacityGroup::Role;
  // A 20×20 nested viewport; the circle reaches outside it: the circle goes into a host group whose
  // alpha mask is the viewport rectangle (in canvas pixels).
  const std::string over = "<svg x='10' y='10' width='20' height='20'><circle cx='15' cy='15' r='10'/></svg>";
  Scene s = read(doc(over));
  EXPECT_TRUE(s.warnings.empty());
  ASSERT_EQ(s.paths.size(), 2u);
  ASSERT_EQ(s.opacity_groups.size(), 2u);
  const int host = s.paths[0].opacity_group;
  ASSERT_GE(host, 0);
  EXPECT_EQ(s.opacity_groups[host].role, Role::Content);
  EXPECT_EQ(s.opacity_groups[host].opacity, 1.0f);
  const int mask = s.paths[1].opacity_group;
  EXPECT_EQ(s.opacity_groups[mask].role, Role::MaskAlpha);
  EXPECT_EQ(s.opacity_groups[mask].parent, host);
  EXPECT_EQ(s.paths[1].element, "clip-rect");
  EXPECT_EQ(s.paths[1].contours[0].points[0], (Vec2{10, 10}));
  EXPECT_EQ(s.paths[1].contours[0].points[6], (Vec2{30, 30}));
  // overflow visible, or content inside the viewport: no clip, no group.
  for (const char* body :
       {"<svg x='10' y='10' width='20' height='20' overflow='visible'><circle cx='15' cy='15' r='10'/></svg>",
        "<svg x='10' y='10' width='20' height='20' viewBox='0 0 10 10'><circle cx='5' cy='5' r='4'/></svg>"}) {
    s = read(doc(body));
    EXPECT_EQ(s.paths.size(), 1u) << body;
    EXPECT_TRUE(s.opacity_groups.empty()) << body;
  }
  s = read(doc("<defs><symbol id='s' viewBox='0 0 10 10'><rect x='-2' width='10' height='10'/></symbol></defs>"
               "<use href='#s' width='20' height='20'/>"));
  ASSERT_EQ(s.paths.size(), 2u);
  EXPECT_EQ(s.paths[1].element, "clip-rect");
}

TEST(read_svg_string, clip_paths_become_alpha_masks_of_opaque_black_shapes) {
  using Role = OpacityGroup::Role;
  const Scene s = read(doc(
      "<clipPath id='c' clipPathUnits='objectBoundingBox' transform='translate(0.5 0)'>"
      "<rect width='0.5' height='1' fill='red' stroke='blue' clip-rule='evenodd'/><text>x</text></clipPath>"
      "<g transform='translate(10 0)' clip-path='url(#c)'><rect id='a' width='40' height='20' fill='green'/></g>"));
  ASSERT_EQ(s.paths.size(), 2u);
  const Path& clip = s.paths[1];
  EXPECT_EQ(clip.fill.kind, Paint::Kind::Solid);
  EXPECT_EQ(clip.fill.color, (Rgba{0, 0, 0, 1}));
  EXPECT_FALSE(clip.stroke.visible());
  EXPECT_EQ(clip.fill_rule, FillRule::EvenOdd);
  // bbox units (box 0,0,40,20 in the g's user space), then the clipPath's transform (user units),
  // then the g's transform: (0,0) → (0,0) → (0.5,0) → (10.5,0); (0.5,0) → (20,0) → (30.5,0).
  EXPECT_EQ(clip.contours[0].points[0], (Vec2{10.5, 0}));
  EXPECT_EQ(clip.contours[0].points[3], (Vec2{30.5, 0}));
  const OpacityGroup& mask = s.opacity_groups[clip.opacity_group];
  EXPECT_EQ(mask.role, Role::MaskAlpha);
  EXPECT_EQ(mask.parent, s.paths[0].opacity_group);
  // A clip that draws nothing hides the element; a missing one is ignored with a warning.
  EXPECT_TRUE(read(doc("<clipPath id='e'/><rect width='4' height='4' clip-path='url(#e)'/>")).paths.empty());
  const Scene m = read(doc("<rect width='4' height='4' clip-path='url(#nope)'/>"));
  EXPECT_EQ(m.paths.size(), 1u);
  EXPECT_EQ(m.warnings.size(), 1u);
  // A clipPath that references itself: the recursive reference is dropped, the clip applies.
  const Scene r = read(doc("<clipPath id='c' clip-path='url(#c)'><rect width='2' height='2'/></clipPath>"
                           "<rect width='4' height='4' clip-path='url(#c)'/>"));
  EXPECT_EQ(r.paths.size(), 2u);
}

TEST(read_svg_string, masks_are_luminance_or_alpha_groups_clipped_to_their_region) {
  using Role = OpacityGroup::Role;
  const Scene s = read(doc("<mask id='m'><rect width='10' height='10' fill='white'/></mask>"
                           "<mask id='a' mask-type='alpha'><rect width='10' height='10'/></mask>"
                           "<rect width='10' height='10' mask='url(#m)'/><rect width='10' height='10' mask='url(#a)'/>"));
  // rect, mask content, mask region rect; twice.
  ASSERT_EQ(s.paths.size(), 6u);
  EXPECT_EQ(s.opacity_groups[s.opacity_groups[s.paths[1].opacity_group].parent].role, Role::MaskLuminance);
  EXPECT_EQ(s.paths[2].element, "clip-rect");
  EXPECT_EQ(s.paths[2].contours[0].points[0], (Vec2{-1, -1}));  // -10% of the 10 × 10 box
  EXPECT_EQ(s.opacity_groups[s.opacity_groups[s.paths[4].opacity_group].parent].role, Role::MaskAlpha);
}

TEST(read_svg_string, css_transform_and_transform_origin) {
  // The transform property from a style sheet or style attribute wins over the attribute; an
  // origin turns it about that point (keywords, lengths, percentages of the viewport).
  const std::string sheet = "<style>#a { transform: translate(5px, 0) }</style>";
  Scene s = read(doc(sheet + "<rect id='a' width='1' height='1' transform='translate(1 0)'/>"));
  EXPECT_EQ(s.paths[0].contours[0].points[0], (Vec2{5, 0}));
  s = read(doc("<rect width='1' height='1' style='transform: scale(2)'/>"));
  EXPECT_EQ(s.paths[0].contours[0].points[3], (Vec2{2, 0}));
  for (const auto& [origin, expected] : std::vector<std::pair<std::string, Vec2>>{
           {"10 20", {19, 38}}, {"center", {100 - 1 + 100, 100 - 2 + 100}}, {"right bottom", {200 - 1 + 200, 200 - 2 + 200}},
           {"bottom", {100 - 1 + 100, 200 - 2 + 200}}, {"50%", {100 - 1 + 100, 100 - 2 + 100}}}) {
    // The rect's corner (1, 2) under scale(-1) about the origin o: 2·o − p.
    s = read(doc("<rect x='1' y='2' width='1' height='1' transform='scale(-1)' transform-origin='" + origin + "'/>",
                 "width='200' height='200'"));
    EXPECT_EQ(s.paths[0].contours[0].points[0], expected) << origin;
  }
}

TEST(read_svg_string, patterns_become_tiles_masked_by_the_element) {
  using Role = OpacityGroup::Role;
  // A 10 × 10 tile holding a 5 × 5 square, on a 20 × 10 rect with fill-opacity 0.5 and a stroke:
  // two tiles, then the rect as the alpha mask, then the rect's stroke alone.
  const Scene s = read(doc("<pattern id='p' patternUnits='userSpaceOnUse' width='10' height='10'>"
                           "<rect width='5' height='5' fill='green'/></pattern>"
                           "<rect id='r' width='20' height='10' fill='url(#p)' fill-opacity='0.5' stroke='red'/>"));
  ASSERT_EQ(s.paths.size(), 4u);
  const int host = s.paths[0].opacity_group;
  ASSERT_GE(host, 0);
  EXPECT_EQ(s.opacity_groups[host].opacity, 0.5f);
  EXPECT_EQ(s.paths[1].opacity_group, host);
  EXPECT_EQ(s.paths[1].contours[0].points[0], (Vec2{10, 0}));  // the second tile
  EXPECT_EQ(s.opacity_groups[s.paths[2].opacity_group].role, Role::MaskAlpha);
  EXPECT_EQ(s.paths[2].id, "r");
  EXPECT_EQ(s.paths[2].fill.color, (Rgba{0, 0, 0, 1}));
  EXPECT_EQ(s.paths[3].id, "r");
  EXPECT_EQ(s.paths[3].opacity_group, -1);
  EXPECT_FALSE(s.paths[3].fill.visible());
  EXPECT_TRUE(s.paths[3].stroke.visible());
  EXPECT_TRUE(s.warnings.empty());
  // objectBoundingBox units on a flat element: the fallback paint.
  const Scene f = read(doc("<pattern id='p' width='0.5' height='0.5'><rect width='5' height='5'/></pattern>"
                           "<line x2='10' stroke='url(#p) blue'/>"));
  ASSERT_EQ(f.paths.size(), 2u);  // the (empty) fill part, then the stroke
  EXPECT_EQ(f.paths[1].stroke.color, (Rgba{0, 0, 1, 1}));
}

TEST(read_svg_string, markers_become_paths_at_each_vertex) {
  // A 2 × 2 square marker with refX/refY at its centre, on a polyline with three vertices:
  // start (no turn: 0°), mid (the bisector of 0° and 90°: 45°), end (90°), scaled by the stroke
  // width 2 (markerUnits strokeWidth); its fill is the line's stroke (context-stroke).
  const Scene s = read(doc(
      "<marker id='m' markerWidth='2' markerHeight='2' refX='1' refY='1' orient='auto' overflow='visible'>"
      "<rect width='2' height='2' fill='context-stroke'/></marker>"
      "<polyline points='10 10 30 10 30 30' fill='none' stroke='blue' stroke-width='2' marker-start='url(#m)' "
      "marker-mid='url(#m)' marker-end='url(#m)'/>"));
  ASSERT_EQ(s.paths.size(), 4u);
  EXPECT_EQ(s.paths[1].fill.color, (Rgba{0, 0, 1, 1}));
  const auto corner = [&](size_t i) { return s.paths[i].contours[0].points[0]; };  // the rect's (0, 0)
  EXPECT_NEAR(corner(1).x, 8, 1e-9);  // start: (10,10) − 2·(1,1)
  EXPECT_NEAR(corner(1).y, 8, 1e-9);
  EXPECT_NEAR(corner(2).x, 30, 1e-9);  // mid at 45°: (30,10) + R(45°)·(−2,−2) = (30, 10 − 2√2)
  EXPECT_NEAR(corner(2).y, 10 - 2 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(corner(3).x, 32, 1e-9);  // end at 90°: (30,30) + R(90°)·(−2,−2) = (32, 28)
  EXPECT_NEAR(corner(3).y, 28, 1e-9);
  // paint-order: markers first, then the stroke.
  const Scene o = read(doc(
      "<marker id='m' markerWidth='2' markerHeight='2'><rect width='2' height='2'/></marker>"
      "<path d='M0 0 L10 0' stroke='red' marker-end='url(#m)' paint-order='markers stroke'/>"));
  ASSERT_EQ(o.paths.size(), 3u);
  EXPECT_EQ(o.paths[0].element, "rect");
  EXPECT_TRUE(o.paths[1].stroke.visible());
  EXPECT_FALSE(o.paths[1].fill.visible());
  EXPECT_TRUE(o.paths[2].fill.visible());
}

TEST(read_svg_string, text_becomes_glyph_outlines_per_span) {
  // "Hi" then a tspan "!" in another colour: two paths (one per span) of closed glyph contours
  // in the text's user space, starting at x = 10 on the baseline y = 40; text-anchor middle
  // centres the chunk on x = 50.
  const Scene s = read(doc("<text id='t' x='10' y='40' font-family='DejaVu Sans' font-size='20' fill='green'>"
                           "Hi<tspan id='s' fill='red'>!</tspan></text>"));
  ASSERT_EQ(s.paths.size(), 2u);
  EXPECT_EQ(s.paths[0].id, "t");
  EXPECT_EQ(s.paths[0].element, "text");
  EXPECT_EQ(s.paths[1].id, "s");
  EXPECT_EQ(s.paths[1].fill.color, (Rgba{1, 0, 0, 1}));
  const Box hi = contours_bbox(s.paths[0].contours), bang = contours_bbox(s.paths[1].contours);
  EXPECT_GE(hi.x0, 10);
  EXPECT_LT(hi.x0, 13);
  EXPECT_NEAR(hi.y1, 40, 0.5);  // capitals sit on the baseline
  EXPECT_NEAR(hi.y0, 40 - 0.73 * 20, 1.0);  // DejaVu Sans cap height 0.73 em
  EXPECT_GT(bang.x0, hi.x1);
  for (const Contour& c : s.paths[0].contours) EXPECT_TRUE(c.closed);
  const Scene m = read(doc("<text x='50' y='40' font-family='DejaVu Sans' font-size='20' text-anchor='middle'>Hi!</text>"));
  ASSERT_EQ(m.paths.size(), 1u);
  const Box b = contours_bbox(m.paths[0].contours);
  EXPECT_NEAR((b.x0 + b.x1) / 2, 50, 1.5);
  // Whitespace: leading, trailing and repeated spaces collapse; an empty text draws nothing.
  const Scene w = read(doc("<text x='0' y='20' font-family='DejaVu Sans'>  a \n  b  </text><text> </text>"));
  ASSERT_EQ(w.paths.size(), 1u);
  const Box ab = contours_bbox(w.paths[0].contours);
  EXPECT_LT(ab.x0, 1.5);  // no leading space
  // Per-character x: each letter starts a chunk at its own x.
  const Scene x = read(doc("<text x='0 30' y='20' font-family='DejaVu Sans' font-size='10'>ab</text>"));
  EXPECT_GT(contours_bbox(x.paths[0].contours).x1, 30);
  // Not supported: warned.
  EXPECT_FALSE(read(doc("<text><textPath>a</textPath></text>")).warnings.empty());
}
