// A small CSS engine for SVG: declaration blocks (style attributes) and <style> sheets with type,
// universal, #id, .class and [attribute] selectors, compound selectors, descendant and child
// combinators, selector lists, specificity and source order, !important. Internal.
#pragma once

#include <pugixml.hpp>

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "svg/warnings.h"

namespace aniclipart::svg::detail {

/// One "name: value [!important]" pair; the name lower-cased, the value trimmed.
struct Declaration {
  std::string name;
  std::string value;
  bool important = false;
};

/// Parses a declaration block ("fill:red; stroke : blue !important"). Malformed declarations are
/// skipped (CSS error recovery).
std::vector<Declaration> parse_declarations(std::string_view block);

/// Strips /* comments */.
std::string strip_css_comments(std::string_view css);

/// A rule's declaration that matched an element, with its cascade rank.
struct MatchedDeclaration {
  const Declaration* decl;
  int specificity;  ///< a*10000 + b*100 + c
  size_t order;     ///< source order of the rule
};

class Stylesheet {
 public:
  /// Adds the rules of one <style> element's text. Unsupported selectors (pseudo-classes, sibling
  /// combinators, ...) never match and are reported once per kind; @media/@supports blocks are
  /// skipped with a warning, other at-rules silently.
  void add(std::string_view css, Warnings& warnings);

  /// Appends the declarations of every rule matching `element`, in rule order.
  void match(const pugi::xml_node& element, std::vector<MatchedDeclaration>& out) const;

  bool empty() const { return rules_.empty(); }

 private:
  struct Compound {
    std::string type;  // "" = any
    std::string id;
    std::vector<std::string> classes;
    std::vector<std::pair<std::string, std::string>> attributes;  // name, value
    std::vector<bool> attribute_has_value;
  };
  struct Selector {
    std::vector<Compound> compounds;   // left to right
    std::vector<char> combinators;     // between compounds: ' ' or '>'
    int specificity = 0;
  };
  struct Rule {
    Selector selector;
    std::vector<Declaration> declarations;
    size_t order = 0;
  };
  bool parse_selector(std::string_view text, Selector& out, Warnings& warnings) const;
  static bool matches_compound(const Compound& c, const pugi::xml_node& n);
  static bool matches(const Selector& s, const pugi::xml_node& n);
  void index(size_t rule);

  std::vector<Rule> rules_;
  std::unordered_map<std::string, std::vector<size_t>> by_id_, by_class_, by_type_;
  std::vector<size_t> universal_;
};

}  // namespace aniclipart::svg::detail
