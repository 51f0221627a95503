// The SVG `transform` attribute micro-syntax.
#pragma once

#include <string_view>

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

/// Parses a transform list (matrix, translate, scale, rotate(a [cx cy]), skewX, skewY, separated
/// by whitespace and/or commas) into one affine map; the leftmost transform is applied last, as in
/// SVG. Angles are in degrees. Returns false, leaving `out` untouched, on a syntax error or a
/// number out of range (the caller then ignores the attribute, as librsvg does). An empty or
/// all-whitespace list is the identity.
bool parse_transform(std::string_view text, Affine& out);

}  // namespace aniclipart::svg
