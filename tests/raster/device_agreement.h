// CPU against another device (CUDA) for the rasterizer and the textured-mesh warp: the largest
// differences of the image and of both gradients, and the tolerances they must meet. Shared by the
// GoogleTest CUDA tests and bench/cuda/animation_core_cuda (which runs where GoogleTest is not).
#pragma once

#include <ATen/ATen.h>
#include <torch/csrc/autograd/autograd.h>

#include <algorithm>
#include <vector>

#include "aniclipart/raster/rasterize.h"
#include "aniclipart/raster/warp_texture.h"
#include "scene_builders.h"
#include "warp_fixtures.h"

namespace aniclipart::test {

struct Agreement {
  double image = 0;           ///< max |Δ| of the image
  double grad_a = 0;          ///< max |Δ| / max(1, max |∂|) of the first gradient (points, vertices)
  double grad_b = 0;          ///< the same for the second (colours, texture)
  double image_tol = 0, grad_tol = 0;
  bool vacuous = false;       ///< nothing rendered or no gradient: the comparison would prove nothing
  bool ok() const { return !vacuous && image <= image_tol && grad_a <= grad_tol && grad_b <= grad_tol; }
};

inline double max_abs_of(const at::Tensor& t) { return t.abs().max().item<double>(); }

inline double scaled_diff(const at::Tensor& got, const at::Tensor& ref) {
  return max_abs_of(got.cpu() - ref) / std::max(1.0, max_abs_of(ref));
}

/// raster::rasterize on `device` against the CPU: mixed_scene() at 96 × 80, 4 jittered frames.
inline Agreement rasterize_agreement(const at::Device& device, at::ScalarType dtype) {
  const svg::Scene scene = mixed_scene();
  raster::RenderOptions o = raster::fit_options(scene, 96, 80);
  o.background = {1, 1, 1, 0.25f};
  const raster::RasterLayout layout = raster::make_layout(scene, o);
  const at::Tensor rest = raster::scene_points(scene, o.view, at::kDouble);
  std::vector<at::Tensor> fr;
  for (int f = 0; f < 4; ++f) {
    at::manual_seed(11 + f);
    fr.push_back(rest + 0.8 * at::randn(rest.sizes(), at::kDouble) + 0.5 * f);
  }
  const at::Tensor pts = at::stack(fr).to(dtype), col = raster::layer_colors(scene, layout, dtype);
  at::Tensor p_cpu = pts.clone().requires_grad_(true), c_cpu = col.clone().requires_grad_(true);
  at::Tensor p_dev = pts.to(device).requires_grad_(true), c_dev = col.to(device).requires_grad_(true);
  const at::Tensor out_cpu = raster::rasterize(layout, p_cpu, c_cpu);
  const at::Tensor out_dev = raster::rasterize(layout, p_dev, c_dev);
  at::manual_seed(9);
  const at::Tensor w = at::rand(out_cpu.sizes(), pts.options());
  torch::autograd::backward({(out_cpu * w).sum()});
  torch::autograd::backward({(out_dev * w.to(device)).sum()});
  Agreement a;
  const bool dbl = dtype == at::kDouble;
  a.image_tol = dbl ? 1e-10 : 1e-5;
  a.grad_tol = dbl ? 1e-9 : 1e-3;
  a.image = max_abs_of(out_dev.cpu() - out_cpu);
  a.grad_a = scaled_diff(p_dev.grad(), p_cpu.grad());
  a.grad_b = scaled_diff(c_dev.grad(), c_cpu.grad());
  a.vacuous = !(max_abs_of(out_cpu) > 0.1 && max_abs_of(p_cpu.grad()) > 1e-2) || out_dev.device() != device;
  return a;
}

/// raster::warp_texture on `device` against the CPU (float64): a 7 × 6 grid over a 24 × 20 texture,
/// 4 frames jittered until triangles fold over, 1.5 output px per canvas px.
inline Agreement warp_agreement(const at::Device& device) {
  const GridMesh m = grid_mesh(7, 6, -1.2, -0.9, 25.3, 21.1);
  const at::Tensor tex = smooth_texture(24, 20, 3);
  at::manual_seed(5);
  const at::Tensor frames = m.vertices.unsqueeze(0) + 2.0 * at::randn({4, m.vertices.size(0), 2}, at::kDouble);
  raster::WarpTextureOptions o;
  o.width = 40, o.height = 33, o.output_scale = 1.5;
  at::Tensor v_cpu = frames.clone().requires_grad_(true), t_cpu = tex.clone().requires_grad_(true);
  at::Tensor v_dev = frames.to(device).requires_grad_(true), t_dev = tex.to(device).requires_grad_(true);
  const at::Tensor out_cpu = raster::warp_texture(t_cpu, m.vertices, m.faces, v_cpu, o);
  const at::Tensor out_dev = raster::warp_texture(t_dev, m.vertices.to(device), m.faces.to(device), v_dev, o);
  const at::Tensor w = at::rand(out_cpu.sizes(), at::kDouble);
  torch::autograd::backward({(out_cpu * w).sum()});
  torch::autograd::backward({(out_dev * w.to(device)).sum()});
  Agreement a;
  a.image_tol = 1e-10;
  a.grad_tol = 1e-9;
  a.image = max_abs_of(out_dev.cpu() - out_cpu);
  a.grad_a = scaled_diff(v_dev.grad(), v_cpu.grad());
  a.grad_b = scaled_diff(t_dev.grad(), t_cpu.grad());
  a.vacuous = !(max_abs_of(out_cpu) > 0.1 && max_abs_of(v_cpu.grad()) > 1e-2) || out_dev.device() != device;
  return a;
}

}  // namespace aniclipart::test
