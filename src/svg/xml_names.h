// Names and references of SVG elements in the pugixml tree, shared by the importer's walkers.
// Internal.
#pragma once

#include <pugixml.hpp>

#include <cstring>
#include <string>
#include <string_view>

#include "svg/number_lexer.h"

namespace aniclipart::svg::detail {

/// The element's name without an "svg:" prefix; "" for elements of other namespaces (inkscape:,
/// sodipodi:, rdf:, …), which are never rendered.
inline std::string svg_element_name(const pugi::xml_node& n) {
  const char* name = n.name();
  if (std::strncmp(name, "svg:", 4) == 0) return name + 4;
  if (std::strchr(name, ':')) return "";
  return name;
}

/// The value of `href`, else of `xlink:href`; "" when neither is present.
inline const char* href_of(const pugi::xml_node& n) {
  if (const auto a = n.attribute("href")) return a.value();
  if (const auto a = n.attribute("xlink:href")) return a.value();
  return "";
}

/// "url(#id)" (optionally quoted) → "id"; "" when the value is not a local reference.
inline std::string url_reference_id(std::string_view v) {
  std::string_view t = trim(v);
  if (t.size() < 6 || !iequals(t.substr(0, 4), "url(")) return "";
  const size_t close = t.find(')');
  if (close == std::string_view::npos) return "";
  std::string_view ref = trim(t.substr(4, close - 4));
  if (ref.size() >= 2 && (ref.front() == '"' || ref.front() == '\'') && ref.back() == ref.front())
    ref = trim(ref.substr(1, ref.size() - 2));
  if (ref.size() < 2 || ref[0] != '#') return "";
  return std::string(ref.substr(1));
}

}  // namespace aniclipart::svg::detail
