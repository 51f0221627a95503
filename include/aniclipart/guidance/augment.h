// The frame augmentation of the official AniClipart SDS loss: torchvision 0.13's
// Compose([RandomPerspective(distortion_scale 0.5, p 1, fill 1), RandomResizedCrop(size, scale (0.4, 1),
// ratio (1, 1))]) applied with ONE set of random parameters to every frame of the video
// (reference-implementation.md §2). Sampling and resampling follow torchvision's tensor code paths:
// RandomPerspective.get_params / _get_perspective_coeffs / _perspective_grid + grid_sample (bilinear,
// align_corners=False, zero padding, white fill through a mask channel blend), then the crop and a
// bilinear resize back to the input size without antialiasing.
// Coordinates: pixels, x right, y down; corner points use torchvision's convention (integer pixel
// indices, top-left (0, 0), bottom-right (W − 1, H − 1)).
#pragma once

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <array>
#include <cstdint>

namespace aniclipart::guidance {

/// Augmentation settings; the defaults are the official ones.
struct AugmentOptions {
  bool perspective = true;            ///< apply RandomPerspective
  double distortion_scale = 0.5;      ///< corner displacement bound, fraction of the half size (torchvision)
  double perspective_p = 1.0;         ///< probability of the perspective (official: 1)
  double fill = 1.0;                  ///< fill value of uncovered pixels (1 = white)
  bool crop = true;                   ///< apply RandomResizedCrop
  std::array<double, 2> crop_scale{0.4, 1.0};  ///< crop area range, fraction of the image area
  std::array<double, 2> crop_ratio{1.0, 1.0};  ///< crop aspect-ratio range (w / h)
};

/// One draw of the augmentation parameters, shared by all frames.
struct AugmentParams {
  int64_t height = 0, width = 0;  ///< image size the parameters were drawn for
  /// Whether the perspective is applied; `startpoints` are the image corners, `endpoints` where they go:
  /// [top-left, top-right, bottom-right, bottom-left], each (x, y) in integer pixel indices.
  bool perspective = false;
  std::array<std::array<int64_t, 2>, 4> startpoints{};
  std::array<std::array<int64_t, 2>, 4> endpoints{};
  double fill = 1.0;
  /// Crop box (top, left, height, width) in pixels of the perspective output; the crop is resized back to
  /// height × width. crop = false or the full box means no crop.
  bool crop = false;
  int64_t crop_top = 0, crop_left = 0, crop_height = 0, crop_width = 0;

  /// Parameters that change nothing (no perspective, full-image crop) for an H × W image.
  static AugmentParams identity(int64_t height, int64_t width);
};

/// Draws the parameters as torchvision 0.13 does, in its order: RandomPerspective (one U(0,1) draw against
/// p, then for each corner x then y an integer uniform in [0, ⌊d·⌊w/2⌋⌋] inward from that corner),
/// then RandomResizedCrop (up to 10 tries of area·U(scale) and exp(U(log ratio)), side lengths rounded,
/// then integer top/left; the centre-crop fallback otherwise). All draws come from `gen` (CPU generator).
/// Error(Usage) for non-positive sizes or invalid options.
AugmentParams sample_augment(int64_t height, int64_t width, at::Generator gen, const AugmentOptions& o = {});

/// torchvision's _get_perspective_coeffs: the 8 coefficients (a, b, c, d, e, f, g, h) of the homography that
/// maps an OUTPUT pixel (x, y) to the input position ((a x + b y + c) / (g x + h y + 1),
/// (d x + e y + f) / (g x + h y + 1)); least squares (exact for 4 points) in double.
std::array<double, 8> perspective_coefficients(const std::array<std::array<int64_t, 2>, 4>& startpoints,
                                               const std::array<std::array<int64_t, 2>, 4>& endpoints);

/// Applies `p` to every frame. Differentiable w.r.t. `frames` (grid_sample and bilinear interpolation).
/// @param frames #N by 3 (any C) by H by W float (float32/float64, any device), values in [0, 1];
///               H, W must equal p.height, p.width
/// @return       #N by C by H by W, same dtype and device
at::Tensor apply_augment(const at::Tensor& frames, const AugmentParams& p);

}  // namespace aniclipart::guidance
