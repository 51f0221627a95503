// Document size and viewport rules, matched to rsvg-convert 2.54 (librsvg 2.54.7): the natural
// size of a document, the viewBox → viewport mapping, and the output pixel size for rsvg-convert's
// --width / --height / --zoom / --keep-aspect-ratio options.
#pragma once

#include <optional>
#include <string_view>

#include "aniclipart/svg/length.h"
#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

/// A viewBox rectangle in user units (w, h > 0 once parsed).
struct ViewBox {
  double x = 0, y = 0, w = 0, h = 0;
};

/// What parse_view_box() found.
enum class ViewBoxStatus { Ok, Invalid, Empty };

/// Parses "min-x min-y width height" (comma and/or whitespace separated). Empty when width or
/// height is zero or negative (SVG: rendering disabled / error); Invalid for any other syntax error.
/// Numbers are rounded through float, as librsvg does.
ViewBoxStatus parse_view_box(std::string_view text, ViewBox& out);

/// preserveAspectRatio: alignment (None = stretch) and meet/slice.
struct PreserveAspectRatio {
  enum class Align { None, XMinYMin, XMidYMin, XMaxYMin, XMinYMid, XMidYMid, XMaxYMid, XMinYMax, XMidYMax, XMaxYMax };
  Align align = Align::XMidYMid;
  bool slice = false;
};

/// Parses "[defer] <align> [meet|slice]"; false (and `out` untouched) on a syntax error.
bool parse_preserve_aspect_ratio(std::string_view text, PreserveAspectRatio& out);

/// The map from viewBox user units to the viewport rectangle (x, y, w, h) in the parent's units.
Affine view_box_transform(const ViewBox& vb, const PreserveAspectRatio& par, double x, double y, double w,
                          double h);

/// The root element's size attributes, as parsed (nullopt: absent, invalid, or negative).
struct RootSizeAttributes {
  std::optional<Length> width, height;
  std::optional<ViewBox> view_box;
  double font_size = 12;  ///< px, for em/ex units
};

/// librsvg 2.54's intrinsic size in pixels (rsvg_handle_get_intrinsic_size_in_pixels): both width
/// and height absolute (not %) → those at 96 dpi; one of them absolute and a viewBox → the other
/// from the viewBox aspect ratio; neither absolute and a viewBox → the viewBox size; otherwise
/// nullopt (rsvg-convert then uses the size of the drawing's ink extents). Zero is returned as
/// zero (the caller reports "no size"). Lengths are rounded through float as librsvg parses them.
std::optional<Vec2> intrinsic_size_px(const RootSizeAttributes& attrs);

/// rsvg-convert's sizing options; unset width/height are nullopt, zoom 1 means no zoom.
struct OutputSizeRequest {
  std::optional<double> width, height;  ///< --width / --height, pixels
  double zoom_x = 1, zoom_y = 1;        ///< --zoom or --x-zoom / --y-zoom
  bool keep_aspect_ratio = false;       ///< --keep-aspect-ratio
};

/// The PNG size rsvg-convert 2.54 writes for a document of natural size (w, h) pixels: no size
/// options → ceil(w) × ceil(h); both --width and --height → that size, or the largest
/// aspect-preserving fit inside it with --keep-aspect-ratio; only one of them → the other scaled
/// by the same factor; with a zoom as well → the zoomed size capped at the given width/height.
/// Each dimension is rounded up. Throws Error(Usage) when w or h is not positive.
struct PixelSize {
  int width = 0, height = 0;
};
PixelSize rsvg_output_size(double w, double h, const OutputSizeRequest& request = {});

/// The same computation before rounding up: the exact output size in pixels (the scale of the
/// document's canvas onto the output is output / natural size per axis).
Vec2 rsvg_output_size_exact(double w, double h, const OutputSizeRequest& request = {});

}  // namespace aniclipart::svg
