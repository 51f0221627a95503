#include "aniclipart/svg/read_svg.h"

#include <cstring>

#include <pugixml.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "svg/scene_builder.h"

namespace aniclipart::svg {

Scene read_svg_string(const std::string& text, const std::string& name_for_errors, const ReadOptions& options) {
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
  const std::string text = core::read_file(path);
  if (text.empty()) throw input_error(path, "the file is empty, not an SVG document");
  if (text.size() >= 2 && static_cast<unsigned char>(text[0]) == 0x1f && static_cast<unsigned char>(text[1]) == 0x8b)
    throw input_error(path, "gzip-compressed SVG (.svgz) is not supported: decompress it first");
  if (text.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0)
    throw input_error(path, "this is a PNG image, not an SVG document (rig and animate take PNG clipart; this "
                            "command needs vector paths)");
  return read_svg_string(text, path, options);
}

}  // namespace aniclipart::svg
