#include "aniclipart/svg/read_svg.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <string_view>
#include <utility>
#include <vector>

#include <pugixml.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/imageio/decode_image.h"
#include "svg/scene_builder.h"

namespace aniclipart::svg {

namespace {

// Internal DTD entities (<!DOCTYPE svg [ <!ENTITY name "value"> ]>), which pugixml does not expand:
// the declarations are read and every &name; after the DOCTYPE is replaced by its value (values
// may refer to earlier entities). The expansion is capped (entity bombs) at 16 MiB or 64 × the
// document, whichever is larger. Returns false when the document declares no entities.
bool expand_internal_entities(const std::string& text, const std::string& name_for_errors, std::string& out) {
  const size_t doctype = text.find("<!DOCTYPE");
  if (doctype == std::string::npos) return false;
  const size_t open = text.find('[', doctype), gt = text.find('>', doctype);
  if (open == std::string::npos || gt < open) return false;
  const size_t close = text.find("]>", open);
  if (close == std::string::npos) return false;
  std::vector<std::pair<std::string, std::string>> entities;
  const size_t limit = std::max<size_t>(size_t(16) << 20, 64 * text.size());
  auto expand = [&](std::string_view v) {
    std::string r;
    size_t i = 0;
    while (i < v.size()) {
      if (v[i] == '&') {
        const size_t semi = v.find(';', i);
        if (semi != std::string_view::npos) {
          const std::string_view name = v.substr(i + 1, semi - i - 1);
          const auto it = std::find_if(entities.begin(), entities.end(), [&](const auto& e) { return e.first == name; });
          if (it != entities.end()) {
            r += it->second;
            if (r.size() > limit)
              throw input_error(name_for_errors, "entity expansion exceeds the size limit (an entity bomb?)");
            i = semi + 1;
            continue;
          }
        }
      }
      r += v[i++];
    }
    return r;
  };
  for (size_t k = text.find("<!ENTITY", open); k != std::string::npos && k < close; k = text.find("<!ENTITY", k + 8)) {
    size_t i = k + 8;
    while (i < close && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i < close && text[i] == '%') continue;  // parameter entity: not supported
    const size_t name_end = text.find_first_of(" \t\r\n", i);
    if (name_end == std::string::npos || name_end > close) break;
    const std::string name = text.substr(i, name_end - i);
    const size_t q = text.find_first_of("\"'", name_end);
    if (q == std::string::npos || q > close) continue;
    const size_t q_end = text.find(text[q], q + 1);
    if (q_end == std::string::npos || q_end > close) continue;
    entities.emplace_back(name, expand(std::string_view(text).substr(q + 1, q_end - q - 1)));
  }
  if (entities.empty()) return false;
  out = text.substr(0, close + 2) + expand(std::string_view(text).substr(close + 2));
  return true;
}

}  // namespace

Scene read_svg_string(const std::string& source, const std::string& name_for_errors, const ReadOptions& options) {
  std::string expanded;
  const std::string& text = expand_internal_entities(source, name_for_errors, expanded) ? expanded : source;
  pugi::xml_document doc;
  // No parse_eol / parse_wnorm_attribute changes: defaults keep offsets usable for line numbers.
  const pugi::xml_parse_result r =
      doc.load_buffer(text.data(), text.size(), pugi::parse_default | pugi::parse_ws_pcdata_single, pugi::encoding_auto);
  if (!r) {
    const size_t off = static_cast<size_t>(r.offset);
    size_t line = 1;
    for (size_t i = 0; i < off && i < text.size(); ++i)
      if (text[i] == '\n') ++line;
    throw input_error(name_for_errors, str_cat("not a well-formed XML document: ", r.description(), " (line ",
                                               line, ", byte offset ", off, ")"));
  }
  const pugi::xml_node root = doc.document_element();
  if (!root) throw input_error(name_for_errors, "not an SVG document: no root element");
  std::string_view name(root.name());
  if (name.compare(0, 4, "svg:") == 0) name.remove_prefix(4);
  if (name != "svg")
    throw input_error(name_for_errors, str_cat("not an SVG document: the root element is <", root.name(),
                                               ">, not <svg>"));
  try {
    detail::SceneBuilder builder(doc, text, options);
    return builder.build();
  } catch (const detail::BadInput& e) {
    throw input_error(name_for_errors, e.what());
  } catch (const std::bad_alloc&) {
    throw input_error(name_for_errors, "out of memory while reading the document");
  }
}

Scene read_svg_file(const std::string& path, const ReadOptions& options) {
  std::string text = core::read_file(path);
  if (text.empty()) throw input_error(path, "the file is empty, not an SVG document");
  if (text.size() >= 2 && static_cast<unsigned char>(text[0]) == 0x1f && static_cast<unsigned char>(text[1]) == 0x8b)
    text = imageio::gunzip(text, path, size_t(256) << 20);  // .svgz
  if (text.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0)
    throw input_error(path, "this is a PNG image, not an SVG document (rig and animate take PNG clipart; this "
                            "command needs vector paths)");
  ReadOptions o = options;
  if (o.resource_dir.empty()) {
    const size_t slash = path.find_last_of('/');
    if (slash != std::string::npos) o.resource_dir = path.substr(0, slash + 1);
  }
  return read_svg_string(text, path, o);
}

}  // namespace aniclipart::svg
