#include "svg/css_stylesheet.h"

#include <gtest/gtest.h>

#include <pugixml.hpp>

using namespace aniclipart::svg::detail;

namespace {
pugi::xml_document parse(const char* xml) {
  pugi::xml_document d;
  EXPECT_TRUE(d.load_string(xml));
  return d;
}
std::vector<std::string> matched_values(const Stylesheet& s, const pugi::xml_node& n) {
  std::vector<MatchedDeclaration> m;
  s.match(n, m);
  std::vector<std::string> out;
  for (const auto& d : m) out.push_back(d.decl->name + "=" + d.decl->value);
  return out;
}
}  // namespace

TEST(parse_declarations, names_values_and_important) {
  const auto d = parse_declarations(" fill : Red ; stroke:url(#a;b) !important;;bogus; /*x*/opacity:.5");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].name, "fill");
  EXPECT_EQ(d[0].value, "Red");
  EXPECT_EQ(d[1].value, "url(#a;b)");
  EXPECT_TRUE(d[1].important);
  EXPECT_EQ(d[2].name, "opacity");
}

TEST(Stylesheet, type_class_id_universal_and_lists) {
  Warnings w;
  Stylesheet s;
  s.add("rect{a:1} .x{b:2} #i{c:3} *{d:4} circle, .y {e:5} rect.x.z{f:6}", w);
  auto doc = parse("<svg><rect id='i' class='x  z'/><circle/></svg>");
  const auto rect = doc.child("svg").child("rect");
  const auto v = matched_values(s, rect);
  EXPECT_EQ(v, (std::vector<std::string>{"a=1", "b=2", "c=3", "d=4", "f=6"}));
  const auto c = matched_values(s, doc.child("svg").child("circle"));
  EXPECT_EQ(c, (std::vector<std::string>{"d=4", "e=5"}));
}

TEST(Stylesheet, specificity_values) {
  Warnings w;
  Stylesheet s;
  s.add("#a .b rect{x:1} rect{x:2}", w);
  auto doc = parse("<svg id='a'><g class='b'><rect/></g></svg>");
  std::vector<MatchedDeclaration> m;
  s.match(doc.child("svg").child("g").child("rect"), m);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].specificity, 10101);
  EXPECT_EQ(m[1].specificity, 1);
}

TEST(Stylesheet, descendant_child_and_attribute_selectors) {
  Warnings w;
  Stylesheet s;
  s.add("g > rect{p:child} svg rect{q:desc} [data-k]{r:has} [data-k=\"v\"]{t:eq} g>g>rect{u:deep}", w);
  auto doc = parse("<svg><g><rect data-k='v'/><g><rect/></g></g></svg>");
  const auto g = doc.child("svg").child("g");
  EXPECT_EQ(matched_values(s, g.child("rect")),
            (std::vector<std::string>{"p=child", "q=desc", "r=has", "t=eq"}));
  EXPECT_EQ(matched_values(s, g.child("g").child("rect")),
            (std::vector<std::string>{"p=child", "q=desc", "u=deep"}));
}

TEST(Stylesheet, unsupported_selectors_never_match_and_are_reported) {
  Warnings w;
  Stylesheet s;
  s.add("rect:hover{a:1} rect + rect{b:2} rect{c:3}", w);
  auto doc = parse("<svg><rect/><rect/></svg>");
  EXPECT_EQ(matched_values(s, doc.child("svg").child("rect")), (std::vector<std::string>{"c=3"}));
  EXPECT_EQ(w.lines().size(), 2u);
}

TEST(Stylesheet, at_rules_are_skipped_with_nested_blocks) {
  Warnings w;
  Stylesheet s;
  s.add("@import url(x.css); @media screen { rect{a:1} } @font-face{font-family:x} rect{b:2}", w);
  auto doc = parse("<svg><rect/></svg>");
  EXPECT_EQ(matched_values(s, doc.child("svg").child("rect")), (std::vector<std::string>{"b=2"}));
  ASSERT_EQ(w.lines().size(), 2u);
  EXPECT_NE(w.lines()[0].find("@import"), std::string::npos);
  EXPECT_NE(w.lines()[1].find("@media"), std::string::npos);
}

TEST(Stylesheet, comments_and_html_comment_markers) {
  Warnings w;
  Stylesheet s;
  s.add("<!-- /* rect{a:1} */ rect{b:2} -->", w);
  auto doc = parse("<svg><rect/></svg>");
  EXPECT_EQ(matched_values(s, doc.child("svg").child("rect")), (std::vector<std::string>{"b=2"}));
}
