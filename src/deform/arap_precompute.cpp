// arap_precompute: the system of deform_systems.h as tensors, the step-1 map (dense QR of the
// stacked system, once) and the step-2 Cholesky factor. See docs/deformation.md.
#include <ATen/ATen.h>

#include <algorithm>
#include <limits>
#include <type_traits>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/arap.h"
#include "deform_systems.h"

namespace aniclipart::deform {

ARAPData arap_precompute(const at::Tensor& vertices, const at::Tensor& faces, const at::Tensor& handles,
                         double weight) {
  ANICLIPART_CHECK(vertices.defined() && vertices.dim() == 2 && vertices.size(1) == 2 && vertices.size(0) >= 3,
                   "vertices must have shape [>=3, 2], got ", vertices.defined() ? vertices.sizes() : at::IntArrayRef{});
  ANICLIPART_CHECK(at::isFloatingType(vertices.scalar_type()), "vertices must be a floating tensor");
  ANICLIPART_CHECK(faces.defined() && faces.dim() == 2 && faces.size(1) == 3 && faces.size(0) >= 1,
                   "faces must have shape [>0, 3]");
  ANICLIPART_CHECK(!at::isFloatingType(faces.scalar_type()), "faces must be an integer tensor");
  ANICLIPART_CHECK(handles.defined() && handles.dim() == 1 && handles.size(0) >= 2,
                   "handles must have shape [>=2]");
  ANICLIPART_CHECK(!at::isFloatingType(handles.scalar_type()), "handles must be an integer tensor");

  ARAPData d;
  d.weight = weight;
  d.rest = vertices.detach().to(at::kCPU, at::kDouble).contiguous().clone();
  d.faces = faces.detach().to(at::kCPU, at::kLong).contiguous().clone();
  d.handles = handles.detach().to(at::kCPU, at::kLong).contiguous().clone();
  const int64_t nv = d.rest.size(0), nk = d.handles.size(0);
  const ArapSystem sys = arap_system(d.rest.data_ptr<double>(), nv, d.faces.data_ptr<int64_t>(), d.faces.size(0),
                                     d.handles.data_ptr<int64_t>(), nk, weight);
  const int64_t ne = static_cast<int64_t>(sys.topo.edges.size());
  auto copy = [](const auto& v, at::IntArrayRef sizes, at::ScalarType t) {
    return at::tensor(at::ArrayRef<typename std::decay_t<decltype(v)>::value_type>(v), t).reshape(sizes).clone();
  };
  d.edges = copy(sys.edges, {ne, 2}, at::kLong);
  d.neighbours = copy(sys.neighbours, {ne, 4}, at::kLong);
  d.edge_fit = copy(sys.edge_fit, {ne, 2, 8}, at::kDouble);
  d.edge_rest = copy(sys.edge_rest, {ne, 2}, at::kDouble);
  // Dense step-1 system A1 [(2E + 2K), 2V] and its right-hand side [0; w I].
  at::Tensor a1 = at::zeros({2 * ne + 2 * nk, 2 * nv}, at::kDouble);
  auto* pa = a1.data_ptr<double>();
  for (const MatrixEntry& e : sys.step1) pa[e.row * 2 * nv + e.col] += e.value;
  at::Tensor rhs1 = at::zeros({2 * ne + 2 * nk, 2 * nk}, at::kDouble);
  auto* pb = rhs1.data_ptr<double>();
  for (int64_t r = 0; r < 2 * nk; ++r) pb[(2 * ne + r) * (2 * nk) + r] = weight;
  // step1 = A1⁺ [0; w I]: least squares by Householder QR, A1 = QR, step1 = R⁻¹ (Qᵀ [0; w I]) (no normal
  // equations). Not lstsq's "gelsy": LibTorch 1.13 leaves its pivot array uninitialised, so the result
  // (and the rank) depended on what the allocator handed out (pytorch/pytorch#187411).
  auto [qr, tau] = at::geqrf(a1);
  const at::Tensor r = qr.narrow(0, 0, 2 * nv).triu();
  // Full column rank ⇔ no diagonal entry of R negligible beside the largest (gelsy's default rcond).
  const at::Tensor diag = r.diagonal().abs();
  const double rcond = std::numeric_limits<double>::epsilon() * static_cast<double>(std::max(a1.size(0), a1.size(1)));
  const int64_t negligible = (diag <= diag.max() * rcond).sum().item<int64_t>();
  ANICLIPART_CHECK(negligible == 0, "the step-1 system is rank deficient (rank ", 2 * nv - negligible, " of ", 2 * nv,
                   "): degenerate mesh geometry");
  const at::Tensor qt_rhs = at::ormqr(qr, tau, rhs1, /*left=*/true, /*transpose=*/true).narrow(0, 0, 2 * nv);
  d.step1 = at::linalg_solve_triangular(r, qt_rhs, /*upper=*/true).contiguous();

  // Step 2: A2ᵀA2 = graph Laplacian of the edges + w² at the handle diagonal; shared by x and y.
  at::Tensor n2 = at::zeros({nv, nv}, at::kDouble);
  auto* pl = n2.data_ptr<double>();
  for (const MatrixEntry& e : sys.step2) pl[e.row * nv + e.col] += e.value;
  auto [chol, info] = at::linalg_cholesky_ex(n2);
  ANICLIPART_CHECK(info.item<int64_t>() == 0, "the step-2 system is not positive definite");
  d.step2_chol = chol.contiguous();
  return d;
}

ARAPData arap_data_to(const ARAPData& data, c10::Device device) {
  ARAPData d = data;
  for (at::Tensor* t : {&d.rest, &d.faces, &d.handles, &d.edges, &d.neighbours, &d.edge_fit, &d.edge_rest,
                        &d.step1, &d.step2_chol})
    *t = t->to(device);
  return d;
}

}  // namespace aniclipart::deform
