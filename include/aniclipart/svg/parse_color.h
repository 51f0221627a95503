// CSS colour syntax as used by SVG presentation attributes and properties.
#pragma once

#include <optional>
#include <string_view>

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

/// Parses one colour: the 147 CSS named colours and `transparent` (case-insensitive), #rgb, #rgba,
/// #rrggbb, #rrggbbaa, rgb()/rgba() with integers or percentages (commas or CSS4 spaces, an
/// optional alpha as a number or a percentage), hsl()/hsla(). Channels are computed in double and
/// rounded to float: an 8-bit channel v gives float(v / 255.0), a percentage p gives
/// float(p / 100.0). Values are clamped to [0, 1]. Returns nullopt for anything else (including
/// `none` and `currentColor`, which the caller handles).
std::optional<Rgba> parse_color(std::string_view text);

/// Looks up a CSS named colour (lower-case ASCII); nullopt when it is not one of the 147 names or
/// `transparent`.
std::optional<Rgba> named_color(std::string_view lower_name);

}  // namespace aniclipart::svg
