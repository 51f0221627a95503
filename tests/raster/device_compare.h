// The device rasterizer's kernels on the host (rasterize_*_emulated) against the CPU kernels, frame
// by frame: forward, ∂L/∂points and ∂L/∂colours for a random ∂L/∂image.
#pragma once

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "aniclipart/raster/rasterize.h"
#include "rasterize_cpu.h"
#include "rasterize_device.h"

namespace aniclipart::test {

struct Case {
  raster::RasterLayout layout;
  at::Tensor points;  // [F, N, 2]
  at::Tensor colors;  // [L, 4]
};

// F frames: the scene's points, each frame jittered differently (seeded).
inline Case make_case(const svg::Scene& scene, int width, int height, int frames, at::ScalarType dtype, int pieces = 0) {
  raster::RenderOptions o = raster::fit_options(scene, width, height);
  o.background = {1, 1, 1, 0.25f};
  Case c;
  c.layout = raster::make_layout(scene, o);
  c.layout.fixed_pieces = pieces;
  const at::Tensor rest = raster::scene_points(scene, o.view, at::kDouble);
  std::vector<at::Tensor> fr;
  for (int f = 0; f < frames; ++f) {
    at::manual_seed(11 + f);
    fr.push_back(rest + 0.8 * at::randn(rest.sizes(), at::kDouble) + 0.5 * f);
  }
  c.points = at::stack(fr).to(dtype).contiguous();
  c.colors = raster::layer_colors(scene, c.layout, dtype).contiguous();
  return c;
}

/// tape_budget: the device backward's tape limit in bytes (small values force one run per frame).
template <typename T>
inline void compare_with_cpu(const Case& c, double forward_tol, double grad_tol,
                             size_t tape_budget = raster::device::kDefaultTapeBudget) {
  const int64_t F = c.points.size(0), N = c.points.size(1), L = c.colors.size(0);
  const int64_t plane = static_cast<int64_t>(c.layout.width) * c.layout.height * 4;
  const T* pts = c.points.data_ptr<T>();
  const T* col = c.colors.data_ptr<T>();
  const auto opts = c.points.options();

  at::Tensor ref = at::empty({F, c.layout.height, c.layout.width, 4}, opts);
  for (int64_t f = 0; f < F; ++f)
    raster::rasterize_forward_cpu<T>(c.layout, pts + f * N * 2, col, ref.data_ptr<T>() + f * plane);
  at::Tensor dev = at::full_like(ref, -7);  // every pixel must be written
  raster::rasterize_forward_emulated<T>(c.layout, pts, F, col, dev.data_ptr<T>());
  EXPECT_GT(ref.abs().max().item<double>(), 0.1) << "nothing rendered: the comparison would be vacuous";
  EXPECT_LE((dev - ref).abs().max().item<double>(), forward_tol);

  at::manual_seed(5);
  const at::Tensor g = at::rand(ref.sizes(), opts) - 0.5;
  at::Tensor gp_ref = at::zeros_like(c.points), gc_ref = at::zeros({F, L, 4}, opts);
  for (int64_t f = 0; f < F; ++f)
    raster::rasterize_backward_cpu<T>(c.layout, pts + f * N * 2, col, g.data_ptr<T>() + f * plane,
                                      gp_ref.data_ptr<T>() + f * N * 2, gc_ref.data_ptr<T>() + f * L * 4);
  at::Tensor gp = at::zeros_like(c.points), gc = at::zeros({F, L, 4}, opts);
  raster::rasterize_backward_emulated<T>(c.layout, pts, F, col, g.data_ptr<T>(), gp.data_ptr<T>(), gc.data_ptr<T>(),
                                         tape_budget);
  const double gp_scale = std::max(1.0, gp_ref.abs().max().item<double>());
  const double gc_scale = std::max(1.0, gc_ref.abs().max().item<double>());
  EXPECT_GT(gp_ref.abs().max().item<double>(), 1e-2) << "no point gradient: the comparison would be vacuous";
  EXPECT_GT(gc_ref.abs().max().item<double>(), 1e-2) << "no colour gradient: the comparison would be vacuous";
  EXPECT_LE((gp - gp_ref).abs().max().item<double>(), grad_tol * gp_scale);
  EXPECT_LE((gc - gc_ref).abs().max().item<double>(), grad_tol * gc_scale);
}

}  // namespace aniclipart::test
