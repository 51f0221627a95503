// The device rasterizer (device_kernels.h through device_pipeline.h) against the CPU kernels.
// Without a GPU its kernels run on the host (HostBackend): the same code as the CUDA build, down to
// the packing and the per-pixel tapes. With a CUDA build and a GPU, raster::rasterize on CUDA tensors
// is compared with the CPU too (skipped otherwise).
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/rasterize.h"
#include "device_agreement.h"
#include "device_compare.h"
#include "rasterize_device.h"
#include "scene_builders.h"

using namespace aniclipart;
using test::Case;
using test::circle_contour;
using test::compare_with_cpu;
using test::filled;
using test::make_case;
using test::mixed_scene;
using test::scene_of;
using test::solid;

TEST(rasterize_device, host_backend_equals_cpu_kernels_in_double) {
  // Same arithmetic in the same order (the host backend runs the edges and pixels one by one), so
  // the forward agrees to rounding of the colour sums only.
  compare_with_cpu<double>(make_case(mixed_scene(), 48, 40, 3, at::kDouble), 1e-12, 1e-10);
}

TEST(rasterize_device, host_backend_equals_cpu_kernels_in_float_with_fixed_pieces) {
  compare_with_cpu<float>(make_case(mixed_scene(), 64, 53, 2, at::kFloat, 6), 1e-6, 1e-4);
}

TEST(rasterize_device, host_backend_equals_cpu_kernels_with_clip_paths_and_masks) {
  compare_with_cpu<double>(make_case(test::masked_scene(), 40, 36, 3, at::kDouble), 1e-12, 1e-10);
  compare_with_cpu<float>(make_case(test::masked_scene(), 53, 47, 2, at::kFloat, 6), 1e-6, 1e-4);
}

TEST(rasterize_device, backward_split_into_runs_by_the_tape_budget_gives_the_same_gradients) {
  // A 1-byte budget sends every frame through its own run (fresh backend, its own tape).
  compare_with_cpu<double>(make_case(mixed_scene(), 48, 40, 3, at::kDouble), 1e-12, 1e-10, 1);
}

TEST(rasterize_device, host_backend_handles_empty_frames_and_off_canvas_layers) {
  svg::Scene s = mixed_scene();
  Case c = make_case(s, 32, 27, 2, at::kDouble);
  c.points[1].add_(1000.0);  // frame 1: everything off the canvas, only the background shows
  const int64_t F = 2;
  at::Tensor out = at::empty({F, 27, 32, 4}, at::kDouble);
  raster::rasterize_forward_emulated<double>(c.layout, c.points.data_ptr<double>(), F, c.colors.data_ptr<double>(),
                                             out.data_ptr<double>());
  const at::Tensor bg = at::tensor({0.25, 0.25, 0.25, 0.25}, at::kDouble);
  EXPECT_LE((out[1] - bg).abs().max().item<double>(), 1e-15);
  at::Tensor ref = at::empty({27, 32, 4}, at::kDouble);
  raster::rasterize_forward_cpu<double>(c.layout, c.points.data_ptr<double>(), c.colors.data_ptr<double>(),
                                        ref.data_ptr<double>());
  EXPECT_LE((out[0] - ref).abs().max().item<double>(), 1e-12);
}

TEST(rasterize_device, rejects_groups_nested_deeper_than_the_device_stack) {
  svg::Scene s = scene_of(16, 16, {filled(circle_contour(8, 8, 5), solid(1, 0, 0))});
  for (int i = 0; i < 20; ++i) s.opacity_groups.push_back({"g", 0.9f, i - 1});
  s.paths[0].opacity_group = 19;
  Case c = make_case(s, 16, 16, 1, at::kDouble);
  at::Tensor out = at::empty({1, 16, 16, 4}, at::kDouble);
  EXPECT_THROW(raster::rasterize_forward_emulated<double>(c.layout, c.points.data_ptr<double>(), 1,
                                                          c.colors.data_ptr<double>(), out.data_ptr<double>()),
               Error);
}

TEST(rasterize_device, cuda_tensors_match_the_cpu) {
  if (!raster::has_cuda_kernels()) GTEST_SKIP() << "this build has no CUDA kernels";
  if (!at::hasCUDA()) GTEST_SKIP() << "no CUDA device";
  for (at::ScalarType dtype : {at::kDouble, at::kFloat}) {
    const test::Agreement a = test::rasterize_agreement(at::Device(at::kCUDA), dtype);
    EXPECT_FALSE(a.vacuous);
    EXPECT_LE(a.image, a.image_tol) << dtype;
    EXPECT_LE(a.grad_a, a.grad_tol) << dtype << " (points)";
    EXPECT_LE(a.grad_b, a.grad_tol) << dtype << " (colours)";
  }
}
