// raster::warp_texture's device kernels (warp_device_kernels.h) against the CPU kernels. Without a
// GPU they run on the host (HostBackend), the CUDA build's code path; with a CUDA build and a GPU,
// warp_texture on CUDA tensors is compared with the CPU too (skipped otherwise).
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include "aniclipart/raster/rasterize.h"
#include "aniclipart/raster/warp_texture.h"
#include "device_agreement.h"
#include "warp_fixtures.h"
#include "warp_texture_cpu.h"
#include "warp_texture_device.h"

using namespace aniclipart;

namespace {

struct WarpCase {
  raster::WarpGrid grid;
  at::Tensor texture, rest_uv, faces, vertices;  // vertices [F, V, 2] canvas px
};

// A 7 × 6 grid over a 24 × 20 texture, F frames jittered hard enough to fold triangles over each
// other (the lowest index must win), drawn at 1.5 output px per canvas px with part of the mesh off
// the output.
WarpCase make_warp_case(int frames, at::ScalarType dtype) {
  const test::GridMesh m = test::grid_mesh(7, 6, -1.2, -0.9, 25.3, 21.1);
  WarpCase c;
  c.texture = test::smooth_texture(24, 20, 3, dtype).contiguous();
  c.rest_uv = m.vertices.to(dtype).contiguous();
  c.faces = m.faces.contiguous();
  std::vector<at::Tensor> fr;
  for (int f = 0; f < frames; ++f) {
    at::manual_seed(21 + f);
    fr.push_back(m.vertices + 2.5 * at::randn(m.vertices.sizes(), at::kDouble) + 1.5 * f);
  }
  c.vertices = at::stack(fr).to(dtype).contiguous();
  raster::WarpGrid& g = c.grid;
  g.width = 40, g.height = 33, g.output_scale = 1.5;
  g.tex_width = 24, g.tex_height = 20;
  g.vertex_count = m.vertices.size(0), g.face_count = m.faces.size(0), g.frames = frames;
  return c;
}

template <typename T>
void compare_warp_with_cpu(const WarpCase& c, double tol) {
  const raster::WarpGrid& g = c.grid;
  const auto opts = c.vertices.options();
  const T* tex = c.texture.data_ptr<T>();
  const T* uv = c.rest_uv.data_ptr<T>();
  const int64_t* faces = c.faces.data_ptr<int64_t>();
  const T* verts = c.vertices.data_ptr<T>();
  at::Tensor out_cpu = at::empty({g.frames, g.height, g.width, 4}, opts), out_dev = at::full_like(out_cpu, -3);
  at::Tensor ids_cpu = at::empty({g.frames, g.height, g.width}, at::kInt), ids_dev = at::full_like(ids_cpu, -7);
  raster::warp_texture_forward_cpu<T>(g, tex, uv, faces, verts, out_cpu.data_ptr<T>(), ids_cpu.data_ptr<int32_t>());
  raster::warp_texture_forward_emulated<T>(g, tex, uv, faces, verts, out_dev.data_ptr<T>(), ids_dev.data_ptr<int32_t>());
  EXPECT_TRUE(at::equal(ids_cpu, ids_dev));
  EXPECT_GT((ids_cpu >= 0).sum().item<int64_t>(), 1000) << "too few covered pixels: the comparison would be vacuous";
  EXPECT_LE((out_dev - out_cpu).abs().max().item<double>(), tol);

  at::manual_seed(4);
  const at::Tensor go = at::rand(out_cpu.sizes(), opts) - 0.5;
  at::Tensor gv_cpu = at::empty_like(c.vertices), gt_cpu = at::empty_like(c.texture);
  at::Tensor gv_dev = at::full_like(c.vertices, 9), gt_dev = at::full_like(c.texture, 9);  // overwritten
  raster::warp_texture_backward_cpu<T>(g, tex, uv, faces, verts, ids_cpu.data_ptr<int32_t>(), go.data_ptr<T>(),
                                       gv_cpu.data_ptr<T>(), gt_cpu.data_ptr<T>());
  raster::warp_texture_backward_emulated<T>(g, tex, uv, faces, verts, ids_dev.data_ptr<int32_t>(), go.data_ptr<T>(),
                                            gv_dev.data_ptr<T>(), gt_dev.data_ptr<T>());
  const double sv = std::max(1.0, gv_cpu.abs().max().item<double>()), st = std::max(1.0, gt_cpu.abs().max().item<double>());
  EXPECT_GT(gv_cpu.abs().max().item<double>(), 1e-2) << "no vertex gradient: the comparison would be vacuous";
  EXPECT_LE((gv_dev - gv_cpu).abs().max().item<double>(), tol * 100 * sv);
  EXPECT_LE((gt_dev - gt_cpu).abs().max().item<double>(), tol * 100 * st);
}

}  // namespace

TEST(warp_texture_device, host_backend_equals_cpu_kernels_in_double) {
  compare_warp_with_cpu<double>(make_warp_case(3, at::kDouble), 1e-12);
}

TEST(warp_texture_device, host_backend_equals_cpu_kernels_in_float) {
  compare_warp_with_cpu<float>(make_warp_case(2, at::kFloat), 1e-5);
}

TEST(warp_texture_device, cuda_tensors_match_the_cpu) {
  if (!raster::has_cuda_kernels()) GTEST_SKIP() << "this build has no CUDA kernels";
  if (!at::hasCUDA()) GTEST_SKIP() << "no CUDA device";
  const test::Agreement a = test::warp_agreement(at::Device(at::kCUDA));
  EXPECT_FALSE(a.vacuous);
  EXPECT_LE(a.image, a.image_tol);
  EXPECT_LE(a.grad_a, a.grad_tol) << "vertices";
  EXPECT_LE(a.grad_b, a.grad_tol) << "texture";
}
