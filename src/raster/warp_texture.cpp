// raster::warp_texture: the torch adapter (checks, allocation, autograd) over the CPU kernels of
// warp_texture_cpu.cpp and, in CUDA builds, the device kernels for CUDA tensors.
#include "aniclipart/raster/warp_texture.h"

#include <ATen/ATen.h>
#include <torch/csrc/autograd/custom_function.h>

#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/rasterize.h"  // has_cuda_kernels
#include "aniclipart/raster/render.h"     // use_aten_threads
#include "warp_texture_cpu.h"
#include "warp_texture_device.h"

#ifdef ANICLIPART_WITH_CUDA
#include <c10/cuda/CUDAGuard.h>

#include "torch_cuda.h"
#endif

namespace aniclipart::raster {

namespace {

void check_inputs(const at::Tensor& texture, const at::Tensor& rest, const at::Tensor& faces, const at::Tensor& vertices,
                  const WarpTextureOptions& o) {
  check_warp_options(o);
  ANICLIPART_CHECK(texture.defined() && texture.dim() == 3 && texture.size(2) == 4 && texture.size(0) > 0 &&
                       texture.size(1) > 0 && texture.size(0) <= (1 << 15) && texture.size(1) <= (1 << 15),
                   "texture must have shape [H_t, W_t, 4] with 1..32768 per side, got ",
                   texture.defined() ? texture.sizes() : at::IntArrayRef{});
  ANICLIPART_CHECK(rest.defined() && rest.dim() == 2 && rest.size(1) == 2 && rest.size(0) > 0 &&
                       rest.is_floating_point(),
                   "rest_vertices must be a floating #V by 2 tensor, got ", rest.defined() ? rest.sizes() : at::IntArrayRef{});
  ANICLIPART_CHECK(faces.defined() && faces.dim() == 2 && faces.size(1) == 3 && faces.scalar_type() == at::kLong,
                   "faces must be a #T by 3 int64 tensor, got ", faces.defined() ? faces.sizes() : at::IntArrayRef{});
  ANICLIPART_CHECK(vertices.defined() && vertices.dim() == 3 && vertices.size(1) == rest.size(0) && vertices.size(2) == 2,
                   "vertices must have shape [F, ", rest.size(0), ", 2], got ",
                   vertices.defined() ? vertices.sizes() : at::IntArrayRef{});
  ANICLIPART_CHECK((vertices.scalar_type() == at::kFloat || vertices.scalar_type() == at::kDouble) &&
                       texture.scalar_type() == vertices.scalar_type(),
                   "texture and vertices must both be float32 or both float64");
  const at::Device d = vertices.device();
  ANICLIPART_CHECK(texture.device() == d && rest.device() == d && faces.device() == d,
                   "texture, rest_vertices, faces and vertices must be on one device");
  ANICLIPART_CHECK(d.is_cpu() || (d.is_cuda() && has_cuda_kernels()), "all tensors must be on the CPU",
                   has_cuda_kernels() ? " or one CUDA device" : " (this build has CPU kernels only)", ", got ", d);
  if (faces.size(0) > 0) {
    const int64_t lo = faces.min().item<int64_t>(), hi = faces.max().item<int64_t>();
    ANICLIPART_CHECK(lo >= 0 && hi < rest.size(0), "face indices must lie in [0, ", rest.size(0), "), got ", lo, "..", hi);
  }
}

WarpGrid make_grid(const at::Tensor& texture, const at::Tensor& faces, const at::Tensor& vertices,
                   const WarpTextureOptions& o) {
  WarpGrid g;
  g.width = o.width;
  g.height = o.height;
  g.output_scale = o.output_scale;
  g.tex_height = static_cast<int>(texture.size(0));
  g.tex_width = static_cast<int>(texture.size(1));
  g.vertex_count = vertices.size(1);
  g.face_count = faces.size(0);
  g.frames = vertices.size(0);
  return g;
}

class WarpTextureFunction : public torch::autograd::Function<WarpTextureFunction> {
 public:
  static at::Tensor forward(torch::autograd::AutogradContext* ctx, at::Tensor texture, at::Tensor vertices,
                            at::Tensor rest_uv, at::Tensor faces, const WarpTextureOptions* o) {
    texture = texture.contiguous();
    vertices = vertices.contiguous();
    const WarpGrid g = make_grid(texture, faces, vertices, *o);
    at::Tensor out = at::empty({g.frames, g.height, g.width, 4}, vertices.options());
    at::Tensor ids = at::empty({g.frames, g.height, g.width}, vertices.options().dtype(at::kInt));
    AT_DISPATCH_FLOATING_TYPES(vertices.scalar_type(), "warp_texture_forward", [&] {
#ifdef ANICLIPART_WITH_CUDA
      if (vertices.is_cuda()) {
        const c10::cuda::CUDAGuard guard(vertices.device());
        warp_texture_forward_cuda<scalar_t>(g, texture.data_ptr<scalar_t>(), rest_uv.data_ptr<scalar_t>(),
                                            faces.data_ptr<int64_t>(), vertices.data_ptr<scalar_t>(),
                                            out.data_ptr<scalar_t>(), ids.data_ptr<int32_t>(),
                                            device::current_cuda_stream(vertices));
        return;
      }
#endif
      warp_texture_forward_cpu<scalar_t>(g, texture.data_ptr<scalar_t>(), rest_uv.data_ptr<scalar_t>(),
                                         faces.data_ptr<int64_t>(), vertices.data_ptr<scalar_t>(),
                                         out.data_ptr<scalar_t>(), ids.data_ptr<int32_t>());
    });
    ctx->save_for_backward({texture, vertices, rest_uv, faces, ids});
    ctx->saved_data["width"] = static_cast<int64_t>(o->width);
    ctx->saved_data["height"] = static_cast<int64_t>(o->height);
    ctx->saved_data["output_scale"] = o->output_scale;
    return out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const at::Tensor &texture = saved[0], &vertices = saved[1], &rest_uv = saved[2], &faces = saved[3], &ids = saved[4];
    WarpTextureOptions o;
    o.width = static_cast<int>(ctx->saved_data["width"].toInt());
    o.height = static_cast<int>(ctx->saved_data["height"].toInt());
    o.output_scale = ctx->saved_data["output_scale"].toDouble();
    const WarpGrid g = make_grid(texture, faces, vertices, o);
    const at::Tensor go = grads[0].contiguous();
    const bool want_v = ctx->needs_input_grad(1), want_t = ctx->needs_input_grad(0);
    at::Tensor gv = want_v ? at::zeros_like(vertices) : at::Tensor();
    at::Tensor gt = want_t ? at::zeros_like(texture) : at::Tensor();
    if (want_v || want_t) {
      AT_DISPATCH_FLOATING_TYPES(vertices.scalar_type(), "warp_texture_backward", [&] {
#ifdef ANICLIPART_WITH_CUDA
        if (vertices.is_cuda()) {
          const c10::cuda::CUDAGuard guard(vertices.device());
          warp_texture_backward_cuda<scalar_t>(g, texture.data_ptr<scalar_t>(), rest_uv.data_ptr<scalar_t>(),
                                               faces.data_ptr<int64_t>(), vertices.data_ptr<scalar_t>(),
                                               ids.data_ptr<int32_t>(), go.data_ptr<scalar_t>(),
                                               want_v ? gv.data_ptr<scalar_t>() : nullptr,
                                               want_t ? gt.data_ptr<scalar_t>() : nullptr,
                                               device::current_cuda_stream(vertices));
          return;
        }
#endif
        warp_texture_backward_cpu<scalar_t>(g, texture.data_ptr<scalar_t>(), rest_uv.data_ptr<scalar_t>(),
                                            faces.data_ptr<int64_t>(), vertices.data_ptr<scalar_t>(),
                                            ids.data_ptr<int32_t>(), go.data_ptr<scalar_t>(),
                                            want_v ? gv.data_ptr<scalar_t>() : nullptr,
                                            want_t ? gt.data_ptr<scalar_t>() : nullptr);
      });
    }
    return {gt, gv, at::Tensor(), at::Tensor(), at::Tensor()};
  }
};

}  // namespace

at::Tensor warp_texture(const at::Tensor& texture, const at::Tensor& rest_vertices, const at::Tensor& faces,
                        const at::Tensor& vertices, const WarpTextureOptions& options) {
  check_inputs(texture, rest_vertices, faces, vertices, options);
  use_aten_threads();
  // Texture points of the rest vertices (constants: no gradient flows to rest_vertices).
  const at::Tensor rest_uv = (rest_vertices.detach().to(at::kDouble) * options.texture_scale +
                              at::tensor({options.texture_offset_x, options.texture_offset_y},
                                         rest_vertices.options().dtype(at::kDouble)))
                                 .to(vertices.scalar_type())
                                 .contiguous();
  return WarpTextureFunction::apply(texture, vertices, rest_uv, faces.contiguous(), &options);
}

at::Tensor texture_from_straight_rgba8(const at::Tensor& rgba8, at::ScalarType dtype) {
  ANICLIPART_CHECK(rgba8.defined() && rgba8.dim() == 3 && rgba8.size(2) == 4 && rgba8.scalar_type() == at::kByte,
                   "expected an [H, W, 4] uint8 tensor");
  ANICLIPART_CHECK(dtype == at::kFloat || dtype == at::kDouble, "dtype must be float32 or float64");
  const at::Tensor v = rgba8.to(at::kDouble) / 255.0;
  const at::Tensor a = v.narrow(2, 3, 1);
  return at::cat({v.narrow(2, 0, 3) * a, a}, 2).to(dtype).contiguous();
}

}  // namespace aniclipart::raster
