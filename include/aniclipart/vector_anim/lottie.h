// Lottie JSON (bodymovin schema, Lottie specification 1.0) and dotLottie (.lottie) outputs.
#pragma once

#include <string>

#include "aniclipart/vector_anim/animated_svg.h"
#include "aniclipart/vector_anim/vector_animation.h"

namespace aniclipart::vector_anim {

struct LottieOptions {
  /// Hold: one hold keyframe (h:1) per frame, exactly our frames. Linear: linear keyframes, the
  /// last frame interpolating back into the first at op (as the animated SVG's Linear mode).
  Interpolation interpolation = Interpolation::Hold;
  int decimals = 2;       ///< coordinates rounded to this many decimals; < 0: every digit
  int width = 0;          ///< composition size in pixels; 0: the canvas size rounded to the nearest
  int height = 0;         ///< integer (≥ 1). Other sizes scale the content (layer transform).
  std::string name = "aniclipart";  ///< the composition's `nm`
};

/// The animation as Lottie JSON text: fr = fps, ip = 0, op = F (exclusive end: F frames), w, h.
/// One shape layer per scene path (layers[0] on top, so paths in reverse paint order), each with
/// one group: one `sh` per contour with keyframed vertices and relative in/out tangents, then the
/// stroke (`st`/`gs`: width, caps, joins, miter limit, dashes) above the fill (`fl`/`gf`, fill
/// rule r: 1 nonzero, 2 even-odd), then the group transform. Gradient start/end points are
/// keyframed per frame (linear: exact for any affine gradient transform; radial: exact for
/// similarities, otherwise a circle of the same area). Opacity groups are precompositions
/// (assets) shown by a precomposition layer with the group's opacity, so that they composite as
/// one, as in SVG; element opacity is the layer opacity (a precomposition of the stroke layer and
/// the fill layer when the element has both). Background (if set): a solid layer at the bottom.
/// Not representable, so approximated: spreadMethod reflect/repeat (Lottie pads), focal radius.
/// Throws Error(Usage) when validate_animation fails.
std::string lottie_json(const VectorAnimation& animation, const LottieOptions& options = {});

/// lottie_json written atomically to `path`. Throws Error(BadInput) naming `path` if unwritable.
void write_lottie(const std::string& path, const VectorAnimation& animation, const LottieOptions& options = {});

/// Writes a dotLottie archive (a zip: manifest.json + animations/<id>.json holding lottie_json)
/// atomically to `path`; `id` is the animation id in the manifest (letters, digits, '_', '-').
/// Throws Error(BadInput) naming `path` if unwritable, Error(Usage) for a bad id.
void write_dotlottie(const std::string& path, const VectorAnimation& animation, const LottieOptions& options = {},
                     const std::string& id = "animation");

}  // namespace aniclipart::vector_anim
