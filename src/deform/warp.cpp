// Barycentric warp of bound points, single mesh and layered.
#include "aniclipart/deform/warp.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"

namespace aniclipart::deform {

at::Tensor warp_points(const at::Tensor& vertices, const at::Tensor& faces, const at::Tensor& triangle,
                       const at::Tensor& bary) {
  ANICLIPART_CHECK(vertices.defined() && vertices.dim() == 3 && vertices.size(2) == 2 &&
                       at::isFloatingType(vertices.scalar_type()),
                   "vertices must be a floating tensor of shape [Fr, V, 2]");
  ANICLIPART_CHECK(faces.defined() && faces.dim() == 2 && faces.size(1) == 3, "faces must have shape [F, 3]");
  ANICLIPART_CHECK(triangle.defined() && triangle.dim() == 1, "triangle must have shape [P]");
  ANICLIPART_CHECK(bary.defined() && bary.dim() == 2 && bary.size(0) == triangle.size(0) && bary.size(1) == 3,
                   "bary must have shape [", triangle.size(0), ", 3]");
  const int64_t fr = vertices.size(0), np = triangle.size(0);
  if (np == 0) return at::zeros({fr, 0, 2}, vertices.options());
  at::Tensor tri = triangle.to(vertices.device(), at::kLong);
  at::Tensor fc = faces.to(vertices.device(), at::kLong);
  ANICLIPART_CHECK(tri.min().item<int64_t>() >= 0 && tri.max().item<int64_t>() < fc.size(0),
                   "triangle indices must be in [0, ", fc.size(0), ")");
  at::Tensor corners = fc.index_select(0, tri).reshape({-1});  // [3P]
  ANICLIPART_CHECK(corners.min().item<int64_t>() >= 0 && corners.max().item<int64_t>() < vertices.size(1),
                   "faces index vertices outside [0, ", vertices.size(1), ")");
  at::Tensor g = vertices.index_select(1, corners).reshape({fr, np, 3, 2});
  at::Tensor b = bary.to(vertices.options()).reshape({1, np, 3, 1});
  return (g * b).sum(2);
}

at::Tensor warp_layered(const std::vector<at::Tensor>& layer_vertices, const std::vector<at::Tensor>& layer_faces,
                        const PointBinding& binding) {
  ANICLIPART_CHECK(!layer_vertices.empty() && layer_vertices.size() == layer_faces.size(),
                   "need one vertex tensor and one face tensor per layer");
  ANICLIPART_CHECK(binding.layer.defined() && binding.layer.dim() == 1 && binding.triangle.defined() &&
                       binding.triangle.sizes() == binding.layer.sizes(),
                   "binding.layer and binding.triangle must have shape [P]");
  const int64_t nl = static_cast<int64_t>(layer_vertices.size()), np = binding.layer.size(0);
  const at::Tensor layer = binding.layer.to(at::kCPU, at::kLong);
  if (np > 0)
    ANICLIPART_CHECK(layer.min().item<int64_t>() >= 0 && layer.max().item<int64_t>() < nl,
                     "binding.layer must be in [0, ", nl, ")");
  std::vector<at::Tensor> parts, order;
  for (int64_t l = 0; l < nl; ++l) {
    at::Tensor idx = at::nonzero(layer == l).reshape({-1});
    if (idx.numel() == 0) continue;
    at::Tensor idx_dev = idx.to(binding.triangle.device());
    parts.push_back(warp_points(layer_vertices[l], layer_faces[l], binding.triangle.index_select(0, idx_dev),
                                binding.bary.index_select(0, idx.to(binding.bary.device()))));
    order.push_back(idx);
  }
  const at::Tensor& v0 = layer_vertices[0];
  if (parts.empty()) return at::zeros({v0.size(0), 0, 2}, v0.options());
  at::Tensor all = at::cat(parts, 1);                              // points grouped by layer
  at::Tensor inverse = at::empty({np}, at::kLong);
  inverse.index_put_({at::cat(order)}, at::arange(np, at::kLong));  // scene position → row of `all`
  return all.index_select(1, inverse.to(all.device()));
}

}  // namespace aniclipart::deform
