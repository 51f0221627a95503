#include "aniclipart/guidance/augment.h"

#include <ATen/ATen.h>

#include <cmath>

#include "aniclipart/core/error.h"

namespace aniclipart::guidance {

namespace {

at::TensorOptions draw_options(const at::Generator& gen, at::ScalarType dtype) {
  return at::TensorOptions().dtype(dtype).device(gen.device());
}

// torch.randint(low, high, (1,)).item(): an integer uniform in [low, high).
int64_t randint(int64_t low, int64_t high, const at::Generator& gen) {
  return at::randint(low, high, {1}, gen, draw_options(gen, at::kLong)).item<int64_t>();
}

// torch.empty(1).uniform_(a, b).item(): a float32 uniform in [a, b), widened to double.
double uniform_f32(double a, double b, const at::Generator& gen) {
  return at::empty({1}, draw_options(gen, at::kFloat)).uniform_(a, b, gen).item<double>();
}

}  // namespace

AugmentParams AugmentParams::identity(int64_t height, int64_t width) {
  AugmentParams p;
  p.height = height;
  p.width = width;
  p.startpoints = {{{0, 0}, {width - 1, 0}, {width - 1, height - 1}, {0, height - 1}}};
  p.endpoints = p.startpoints;
  p.crop_height = height;
  p.crop_width = width;
  return p;
}

AugmentParams sample_augment(int64_t height, int64_t width, at::Generator gen, const AugmentOptions& o) {
  ANICLIPART_CHECK(height > 0 && width > 0, "image size must be positive, got ", height, " x ", width);
  ANICLIPART_CHECK(o.distortion_scale >= 0 && o.distortion_scale <= 1, "distortion_scale must be in [0, 1], got ",
                   o.distortion_scale);
  ANICLIPART_CHECK(o.crop_scale[0] > 0 && o.crop_scale[0] <= o.crop_scale[1] && o.crop_scale[1] <= 1,
                   "crop_scale must satisfy 0 < min <= max <= 1, got (", o.crop_scale[0], ", ", o.crop_scale[1], ")");
  ANICLIPART_CHECK(o.crop_ratio[0] > 0 && o.crop_ratio[0] <= o.crop_ratio[1], "crop_ratio must satisfy 0 < min <= max, got (",
                   o.crop_ratio[0], ", ", o.crop_ratio[1], ")");
  AugmentParams p = AugmentParams::identity(height, width);
  p.fill = o.fill;

  // RandomPerspective.forward: `if torch.rand(1) < self.p`, then get_params(width, height, d).
  if (o.perspective && at::rand({1}, gen, draw_options(gen, at::kFloat)).item<double>() < o.perspective_p) {
    const int64_t dx = static_cast<int64_t>(o.distortion_scale * static_cast<double>(width / 2));
    const int64_t dy = static_cast<int64_t>(o.distortion_scale * static_cast<double>(height / 2));
    const int64_t tl_x = randint(0, dx + 1, gen), tl_y = randint(0, dy + 1, gen);
    const int64_t tr_x = randint(width - dx - 1, width, gen), tr_y = randint(0, dy + 1, gen);
    const int64_t br_x = randint(width - dx - 1, width, gen), br_y = randint(height - dy - 1, height, gen);
    const int64_t bl_x = randint(0, dx + 1, gen), bl_y = randint(height - dy - 1, height, gen);
    p.perspective = true;
    p.endpoints = {{{tl_x, tl_y}, {tr_x, tr_y}, {br_x, br_y}, {bl_x, bl_y}}};
  }

  // RandomResizedCrop.get_params(img, scale, ratio) on the (same-size) perspective output.
  if (o.crop) {
    p.crop = true;
    const double area = static_cast<double>(height * width);
    // torch.log(torch.tensor(ratio)) is float32.
    const double log_lo = static_cast<double>(std::log(static_cast<float>(o.crop_ratio[0])));
    const double log_hi = static_cast<double>(std::log(static_cast<float>(o.crop_ratio[1])));
    for (int attempt = 0; attempt < 10; ++attempt) {
      const double target_area = area * uniform_f32(o.crop_scale[0], o.crop_scale[1], gen);
      const double aspect = static_cast<double>(std::exp(static_cast<float>(uniform_f32(log_lo, log_hi, gen))));
      const auto w = static_cast<int64_t>(std::nearbyint(std::sqrt(target_area * aspect)));  // Python round: half to even
      const auto h = static_cast<int64_t>(std::nearbyint(std::sqrt(target_area / aspect)));
      if (0 < w && w <= width && 0 < h && h <= height) {
        p.crop_top = randint(0, height - h + 1, gen);
        p.crop_left = randint(0, width - w + 1, gen);
        p.crop_height = h;
        p.crop_width = w;
        return p;
      }
    }
    // Fallback: the central crop of the allowed aspect ratio.
    const double in_ratio = static_cast<double>(width) / static_cast<double>(height);
    int64_t w = width, h = height;
    if (in_ratio < o.crop_ratio[0]) {
      h = static_cast<int64_t>(std::nearbyint(static_cast<double>(w) / o.crop_ratio[0]));
    } else if (in_ratio > o.crop_ratio[1]) {
      w = static_cast<int64_t>(std::nearbyint(static_cast<double>(h) * o.crop_ratio[1]));
    }
    p.crop_top = (height - h) / 2;
    p.crop_left = (width - w) / 2;
    p.crop_height = h;
    p.crop_width = w;
  }
  return p;
}

std::array<double, 8> perspective_coefficients(const std::array<std::array<int64_t, 2>, 4>& startpoints,
                                               const std::array<std::array<int64_t, 2>, 4>& endpoints) {
  // Rows (per point i, output p1 = endpoint, input p2 = startpoint):
  //   [x1, y1, 1, 0, 0, 0, −x2·x1, −x2·y1] · c = x2
  //   [0, 0, 0, x1, y1, 1, −y2·x1, −y2·y1] · c = y2
  at::Tensor a = at::zeros({8, 8}, at::kDouble);
  at::Tensor b = at::zeros({8}, at::kDouble);
  auto A = a.accessor<double, 2>();
  auto B = b.accessor<double, 1>();
  for (int i = 0; i < 4; ++i) {
    const double x1 = static_cast<double>(endpoints[i][0]), y1 = static_cast<double>(endpoints[i][1]);
    const double x2 = static_cast<double>(startpoints[i][0]), y2 = static_cast<double>(startpoints[i][1]);
    const double r0[8] = {x1, y1, 1, 0, 0, 0, -x2 * x1, -x2 * y1};
    const double r1[8] = {0, 0, 0, x1, y1, 1, -y2 * x1, -y2 * y1};
    for (int k = 0; k < 8; ++k) {
      A[2 * i][k] = r0[k];
      A[2 * i + 1][k] = r1[k];
    }
    B[2 * i] = x2;
    B[2 * i + 1] = y2;
  }
  // torchvision: torch.linalg.lstsq(a, b, driver="gels"); the system is square, so this is its exact solution
  // (degenerate corner sets, impossible with inward displacements of less than half the size, are refused).
  const at::Tensor x = std::get<0>(at::linalg_lstsq(a, b.unsqueeze(1), c10::nullopt, c10::string_view("gels")));
  ANICLIPART_CHECK(at::isfinite(x).all().item<bool>(), "degenerate perspective corners");
  std::array<double, 8> c{};
  for (int k = 0; k < 8; ++k) c[k] = x[k][0].item<double>();
  return c;
}

namespace {

// torchvision.transforms.functional_tensor._perspective_grid: normalised sampling positions for every output
// pixel centre. @return [1, H, W, 2] in `opts`' dtype/device.
at::Tensor perspective_grid(const std::array<double, 8>& c, int64_t oh, int64_t ow, const at::TensorOptions& opts) {
  const at::Tensor theta1 = at::tensor({c[0], c[1], c[2], c[3], c[4], c[5]}, opts).view({1, 2, 3});
  const at::Tensor theta2 = at::tensor({c[6], c[7], 1.0, c[6], c[7], 1.0}, opts).view({1, 2, 3});
  const double d = 0.5;
  at::Tensor base = at::empty({1, oh, ow, 3}, opts);
  base.select(3, 0).copy_(at::linspace(d, static_cast<double>(ow) + d - 1.0, ow, opts));                // x
  base.select(3, 1).copy_(at::linspace(d, static_cast<double>(oh) + d - 1.0, oh, opts).unsqueeze(-1));  // y
  base.select(3, 2).fill_(1);
  const at::Tensor rescaled = theta1.transpose(1, 2) / at::tensor({0.5 * ow, 0.5 * oh}, opts);  // [1, 3, 2]
  const at::Tensor flat = base.view({1, oh * ow, 3});
  const at::Tensor g1 = flat.bmm(rescaled);                    // [1, H·W, 2]
  const at::Tensor g2 = flat.bmm(theta2.transpose(1, 2));      // [1, H·W, 2]
  return (g1 / g2 - 1.0).view({1, oh, ow, 2});
}

}  // namespace

at::Tensor apply_augment(const at::Tensor& frames, const AugmentParams& p) {
  ANICLIPART_CHECK(frames.dim() == 4, "frames must have shape [N, C, H, W], got ", frames.sizes());
  ANICLIPART_CHECK(at::isFloatingType(frames.scalar_type()), "frames must be floating point, got ",
                   frames.scalar_type());
  const int64_t n = frames.size(0), ch = frames.size(1), h = frames.size(2), w = frames.size(3);
  ANICLIPART_CHECK(h == p.height && w == p.width, "frames are ", h, " x ", w, " but the parameters were drawn for ",
                   p.height, " x ", p.width);
  at::Tensor x = frames;  // [N, C, H, W]
  if (p.perspective) {
    const auto coeffs = perspective_coefficients(p.startpoints, p.endpoints);
    const at::Tensor grid = perspective_grid(coeffs, h, w, frames.options()).expand({n, h, w, 2});  // [N, H, W, 2]
    // The fill mask travels as an extra channel of ones (one grid_sample for both).
    const at::Tensor with_mask = at::cat({x, at::ones({n, 1, h, w}, frames.options())}, 1);  // [N, C+1, H, W]
    const at::Tensor s = at::grid_sampler(with_mask, grid, /*bilinear*/ 0, /*zeros*/ 0, /*align_corners*/ false);
    const at::Tensor mask = s.narrow(1, ch, 1);            // [N, 1, H, W]
    x = s.narrow(1, 0, ch) * mask + (1.0 - mask) * p.fill;  // [N, C, H, W]
  }
  if (p.crop) {
    ANICLIPART_CHECK(p.crop_top >= 0 && p.crop_left >= 0 && p.crop_height > 0 && p.crop_width > 0 &&
                         p.crop_top + p.crop_height <= h && p.crop_left + p.crop_width <= w,
                     "crop box (top ", p.crop_top, ", left ", p.crop_left, ", ", p.crop_height, " x ", p.crop_width,
                     ") is outside the ", h, " x ", w, " image");
    if (!(p.crop_top == 0 && p.crop_left == 0 && p.crop_height == h && p.crop_width == w)) {
      const at::Tensor box = x.narrow(2, p.crop_top, p.crop_height).narrow(3, p.crop_left, p.crop_width);
      x = at::upsample_bilinear2d(box, {h, w}, /*align_corners*/ false);  // [N, C, H, W]
    }
  }
  return x;
}

}  // namespace aniclipart::guidance
