#include "svg/css_stylesheet.h"

#include <algorithm>
#include <cstring>

#include "svg/number_lexer.h"

namespace aniclipart::svg::detail {

namespace {

bool is_ident_char(char ch) {
  return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' ||
         ch == '_' || static_cast<unsigned char>(ch) >= 0x80 || ch == '\\';
}

std::string_view local_name(const char* name) {
  std::string_view n(name);
  if (n.compare(0, 4, "svg:") == 0) n.remove_prefix(4);
  return n;
}

bool has_class(const pugi::xml_node& n, const std::string& cls) {
  const char* v = n.attribute("class").value();
  std::string_view s(v);
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_ws(s[i])) ++i;
    size_t j = i;
    while (j < s.size() && !is_ws(s[j])) ++j;
    if (j > i && s.substr(i, j - i) == cls) return true;
    i = j;
  }
  return false;
}

}  // namespace

std::string strip_css_comments(std::string_view css) {
  std::string out;
  out.reserve(css.size());
  for (size_t i = 0; i < css.size(); ++i) {
    if (css[i] == '/' && i + 1 < css.size() && css[i + 1] == '*') {
      const size_t e = css.find("*/", i + 2);
      if (e == std::string_view::npos) break;
      i = e + 1;
      out.push_back(' ');
      continue;
    }
    out.push_back(css[i]);
  }
  return out;
}

std::vector<Declaration> parse_declarations(std::string_view block) {
  std::vector<Declaration> out;
  const std::string text = block.find("/*") != std::string_view::npos ? strip_css_comments(block) : std::string(block);
  size_t i = 0;
  while (i < text.size()) {
    // One declaration up to ';' outside parentheses and quotes.
    size_t j = i;
    int depth = 0;
    char quote = 0;
    for (; j < text.size(); ++j) {
      const char ch = text[j];
      if (quote) {
        if (ch == quote) quote = 0;
      } else if (ch == '"' || ch == '\'') {
        quote = ch;
      } else if (ch == '(') {
        ++depth;
      } else if (ch == ')') {
        if (depth > 0) --depth;
      } else if (ch == ';' && depth == 0) {
        break;
      }
    }
    const std::string_view d = std::string_view(text).substr(i, j - i);
    i = j + 1;
    const size_t colon = d.find(':');
    if (colon == std::string_view::npos) continue;
    Declaration decl;
    decl.name = ascii_lower(trim(d.substr(0, colon)));
    std::string_view value = trim(d.substr(colon + 1));
    const size_t bang = value.rfind('!');
    if (bang != std::string_view::npos && iequals(trim(value.substr(bang + 1)), "important")) {
      decl.important = true;
      value = trim(value.substr(0, bang));
    }
    if (decl.name.empty() || value.empty()) continue;
    decl.value = std::string(value);
    out.push_back(std::move(decl));
  }
  return out;
}

bool Stylesheet::parse_selector(std::string_view text, Selector& out, Warnings& warnings) const {
  Selector s;
  size_t i = 0;
  const std::string_view t = trim(text);
  if (t.empty()) return false;
  char pending = 0;  // combinator before the next compound
  int a = 0, b = 0, c = 0;
  while (i < t.size()) {
    if (is_ws(t[i]) || t[i] == '>') {
      char comb = ' ';
      while (i < t.size() && (is_ws(t[i]) || t[i] == '>')) {
        if (t[i] == '>') comb = '>';
        ++i;
      }
      if (s.compounds.empty()) return false;
      pending = comb;
      continue;
    }
    if (t[i] == '+' || t[i] == '~') {
      warnings.add("CSS sibling combinator ('+', '~'): rules ignored");
      return false;
    }
    Compound comp;
    bool any = false;
    while (i < t.size() && !is_ws(t[i]) && t[i] != '>' && t[i] != '+' && t[i] != '~') {
      const char ch = t[i];
      if (ch == '*') {
        ++i;
        any = true;
      } else if (ch == '#' || ch == '.') {
        size_t j = i + 1;
        while (j < t.size() && is_ident_char(t[j])) ++j;
        if (j == i + 1) return false;
        std::string name(t.substr(i + 1, j - i - 1));
        if (ch == '#') {
          comp.id = name;
          ++a;
        } else {
          comp.classes.push_back(name);
          ++b;
        }
        i = j;
        any = true;
      } else if (ch == '[') {
        const size_t e = t.find(']', i);
        if (e == std::string_view::npos) return false;
        std::string_view inner = trim(t.substr(i + 1, e - i - 1));
        const size_t eq = inner.find('=');
        if (eq == std::string_view::npos) {
          comp.attributes.emplace_back(std::string(inner), "");
          comp.attribute_has_value.push_back(false);
        } else {
          if (eq > 0 && std::strchr("~|^$*", inner[eq - 1])) {
            warnings.add("CSS attribute selector operator other than '=': rules ignored");
            return false;
          }
          std::string_view v = trim(inner.substr(eq + 1));
          if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front())
            v = v.substr(1, v.size() - 2);
          comp.attributes.emplace_back(std::string(trim(inner.substr(0, eq))), std::string(v));
          comp.attribute_has_value.push_back(true);
        }
        ++b;
        i = e + 1;
        any = true;
      } else if (ch == ':') {
        warnings.add("CSS pseudo-class or pseudo-element selector: rules ignored");
        return false;
      } else if (is_ident_char(ch)) {
        size_t j = i;
        while (j < t.size() && is_ident_char(t[j])) ++j;
        comp.type = std::string(t.substr(i, j - i));
        if (comp.type.find('|') != std::string::npos) return false;
        ++c;
        i = j;
        any = true;
      } else {
        warnings.add("CSS selector syntax not understood: rules ignored");
        return false;
      }
    }
    if (!any) return false;
    if (!s.compounds.empty()) s.combinators.push_back(pending ? pending : ' ');
    pending = 0;
    s.compounds.push_back(std::move(comp));
  }
  if (s.compounds.empty()) return false;
  s.specificity = a * 10000 + b * 100 + c;
  out = std::move(s);
  return true;
}

void Stylesheet::index(size_t r) {
  const Compound& last = rules_[r].selector.compounds.back();
  if (!last.id.empty()) by_id_[last.id].push_back(r);
  else if (!last.classes.empty()) by_class_[last.classes[0]].push_back(r);
  else if (!last.type.empty()) by_type_[last.type].push_back(r);
  else universal_.push_back(r);
}

void Stylesheet::add(std::string_view css_in, Warnings& warnings) {
  const std::string css = strip_css_comments(css_in);
  size_t i = 0;
  const size_t n = css.size();
  auto skip_block = [&](size_t from) {  // from points at '{'; returns index after matching '}'
    int depth = 0;
    size_t k = from;
    for (; k < n; ++k) {
      if (css[k] == '{') ++depth;
      else if (css[k] == '}' && --depth == 0) return k + 1;
    }
    return n;
  };
  while (i < n) {
    while (i < n && (is_ws(css[i]) || css[i] == ';')) ++i;
    if (i >= n) break;
    // CDATA / HTML comment markers that some exporters leave in the text.
    if (css.compare(i, 4, "<!--") == 0) { i += 4; continue; }
    if (css.compare(i, 3, "-->") == 0) { i += 3; continue; }
    if (css[i] == '@') {
      size_t j = i + 1;
      while (j < n && is_ident_char(css[j])) ++j;
      const std::string at = ascii_lower(std::string_view(css).substr(i + 1, j - i - 1));
      size_t brace = css.find_first_of("{;", j);
      if (brace == std::string::npos) break;
      if (at == "media" || at == "supports" || at == "import" || at == "layer" || at == "container")
        warnings.add("CSS @" + at + " rule: contents ignored");
      i = css[brace] == ';' ? brace + 1 : skip_block(brace);
      continue;
    }
    const size_t open = css.find('{', i);
    if (open == std::string::npos) break;
    const size_t close = css.find('}', open);
    const std::string_view selectors = std::string_view(css).substr(i, open - i);
    const std::string_view body =
        std::string_view(css).substr(open + 1, (close == std::string::npos ? n : close) - open - 1);
    i = close == std::string::npos ? n : close + 1;
    std::vector<Declaration> decls = parse_declarations(body);
    if (decls.empty()) continue;
    size_t s = 0;
    while (s <= selectors.size()) {
      size_t e = selectors.find(',', s);
      if (e == std::string_view::npos) e = selectors.size();
      Selector sel;
      if (parse_selector(selectors.substr(s, e - s), sel, warnings)) {
        Rule r;
        r.selector = std::move(sel);
        r.declarations = decls;
        r.order = rules_.size();
        rules_.push_back(std::move(r));
        index(rules_.size() - 1);
      }
      s = e + 1;
    }
  }
}

bool Stylesheet::matches_compound(const Compound& c, const pugi::xml_node& n) {
  if (n.type() != pugi::node_element) return false;
  if (!c.type.empty() && local_name(n.name()) != c.type) return false;
  if (!c.id.empty() && c.id != n.attribute("id").value()) return false;
  for (const std::string& cls : c.classes)
    if (!has_class(n, cls)) return false;
  for (size_t k = 0; k < c.attributes.size(); ++k) {
    const pugi::xml_attribute at = n.attribute(c.attributes[k].first.c_str());
    if (!at) return false;
    if (c.attribute_has_value[k] && c.attributes[k].second != at.value()) return false;
  }
  return true;
}

bool Stylesheet::matches(const Selector& s, const pugi::xml_node& n) {
  // Right to left; descendant combinators backtrack over ancestors (depth-limited by the tree).
  int k = static_cast<int>(s.compounds.size()) - 1;
  if (!matches_compound(s.compounds[k], n)) return false;
  pugi::xml_node cur = n;
  for (--k; k >= 0; --k) {
    const char comb = s.combinators[k];
    if (comb == '>') {
      cur = cur.parent();
      if (!matches_compound(s.compounds[k], cur)) return false;
    } else {
      cur = cur.parent();
      while (cur && !matches_compound(s.compounds[k], cur)) cur = cur.parent();
      if (!cur) return false;
    }
  }
  return true;
}

void Stylesheet::match(const pugi::xml_node& element, std::vector<MatchedDeclaration>& out) const {
  if (rules_.empty()) return;
  std::vector<size_t> candidates;
  auto take = [&](const std::unordered_map<std::string, std::vector<size_t>>& m, const std::string& key) {
    auto it = m.find(key);
    if (it != m.end()) candidates.insert(candidates.end(), it->second.begin(), it->second.end());
  };
  const char* id = element.attribute("id").value();
  if (*id) take(by_id_, id);
  if (!by_class_.empty()) {
    std::string_view s(element.attribute("class").value());
    size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && is_ws(s[i])) ++i;
      size_t j = i;
      while (j < s.size() && !is_ws(s[j])) ++j;
      if (j > i) take(by_class_, std::string(s.substr(i, j - i)));
      i = j;
    }
  }
  take(by_type_, std::string(local_name(element.name())));
  candidates.insert(candidates.end(), universal_.begin(), universal_.end());
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  for (size_t r : candidates) {
    const Rule& rule = rules_[r];
    if (!matches(rule.selector, element)) continue;
    for (const Declaration& d : rule.declarations) out.push_back({&d, rule.selector.specificity, rule.order});
  }
}

}  // namespace aniclipart::svg::detail
