// arap_solve: the per-frame two-step ARAP (forward) and its adjoint (backward) in one autograd
// Function. Everything is batched over frames and runs on the data's device.
#include <ATen/ATen.h>
#include <torch/csrc/autograd/custom_function.h>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/arap.h"

namespace aniclipart::deform {
namespace {

constexpr double kMinFitNorm = 1e-12;

// Solves (A2ᵀA2) X = B for B [Fr, V, 2] with the stored Cholesky factor; x and y and all frames
// share the matrix, so they are the 2·Fr columns of one solve.
at::Tensor step2_solve(const at::Tensor& chol, const at::Tensor& b) {
  const int64_t fr = b.size(0), nv = b.size(1);
  at::Tensor cols = b.permute({1, 0, 2}).reshape({nv, 2 * fr});
  return at::cholesky_solve(cols, chol, /*upper=*/false).reshape({nv, fr, 2}).permute({1, 0, 2});
}

// v' [Fr, V, 2] = step1 [2V, 2K] · q [Fr, K, 2], interleaved.
at::Tensor step1_apply(const at::Tensor& step1, const at::Tensor& q) {
  const int64_t fr = q.size(0);
  return at::matmul(q.reshape({fr, -1}), step1.t()).reshape({fr, step1.size(0) / 2, 2});
}

// Per-edge (c, s) of the similarity fit of v' [Fr, V, 2]: [Fr, E, 2].
at::Tensor edge_similarity(const at::Tensor& neighbours, const at::Tensor& edge_fit, const at::Tensor& v1) {
  const int64_t fr = v1.size(0), ne = neighbours.size(0);
  at::Tensor nb = v1.index_select(1, neighbours.reshape({-1})).reshape({fr, ne, 1, 8});
  return (nb * edge_fit.unsqueeze(0)).sum(-1);
}

class ARAPFunction : public torch::autograd::Function<ARAPFunction> {
 public:
  // q: [Fr, K, 2] float64; the other tensors are ARAPData's (constants, saved for backward).
  static at::Tensor forward(torch::autograd::AutogradContext* ctx, const at::Tensor& q, const at::Tensor& step1,
                            const at::Tensor& chol, const at::Tensor& neighbours, const at::Tensor& edge_fit,
                            const at::Tensor& edges, const at::Tensor& edge_rest, const at::Tensor& handles,
                            double weight) {
    const int64_t fr = q.size(0), nv = chol.size(0);
    at::Tensor v1 = step1_apply(step1, q);
    at::Tensor cs = edge_similarity(neighbours, edge_fit, v1);                                 // [Fr, E, 2]
    at::Tensor norm = cs.norm(2, -1, /*keepdim=*/true).clamp_min(kMinFitNorm);  // [Fr, E, 1]
    at::Tensor dir = cs / norm;                                              // (ĉ, ŝ)
    at::Tensor c = dir.select(-1, 0), s = dir.select(-1, 1);
    at::Tensor ex = edge_rest.select(1, 0), ey = edge_rest.select(1, 1);
    // Target edge vectors R e with R = [[ĉ, ŝ], [−ŝ, ĉ]].
    at::Tensor t = at::stack({c * ex + s * ey, c * ey - s * ex}, -1);       // [Fr, E, 2]
    at::Tensor rhs = at::zeros({fr, nv, 2}, q.options());
    rhs.index_add_(1, edges.select(1, 1), t);
    rhs.index_add_(1, edges.select(1, 0), -t);
    rhs.index_add_(1, handles, q * (weight * weight));
    at::Tensor v2 = step2_solve(chol, rhs).contiguous();
    ctx->save_for_backward({step1, chol, neighbours, edge_fit, edges, edge_rest, handles, dir, norm});
    ctx->saved_data["weight"] = weight;
    return v2;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const at::Tensor &step1 = saved[0], &chol = saved[1], &neighbours = saved[2], &edge_fit = saved[3];
    const at::Tensor &edges = saved[4], &edge_rest = saved[5], &handles = saved[6], &dir = saved[7], &norm = saved[8];
    const double weight = ctx->saved_data["weight"].toDouble();
    at::Tensor g2 = grads[0];
    const int64_t fr = g2.size(0), nv = g2.size(1), ne = edges.size(0);
    // Adjoint of step 2 (A2ᵀA2 is symmetric: the same factor).
    at::Tensor lam = step2_solve(chol, g2);                                   // [Fr, V, 2]
    at::Tensor dq = lam.index_select(1, handles) * (weight * weight);
    at::Tensor dt = lam.index_select(1, edges.select(1, 1)) - lam.index_select(1, edges.select(1, 0));
    at::Tensor ex = edge_rest.select(1, 0), ey = edge_rest.select(1, 1);
    at::Tensor dtx = dt.select(-1, 0), dty = dt.select(-1, 1);
    at::Tensor gdir = at::stack({dtx * ex + dty * ey, dtx * ey - dty * ex}, -1);  // d/d(ĉ, ŝ)
    // Normalisation: d(a/|a|) = (I − â âᵀ) da / |a|.
    at::Tensor ga = (gdir - dir * (dir * gdir).sum(-1, true)) / norm;         // [Fr, E, 2]
    at::Tensor gnb = (ga.unsqueeze(-1) * edge_fit.unsqueeze(0)).sum(-2);      // [Fr, E, 8]
    at::Tensor gv1 = at::zeros({fr, nv, 2}, g2.options());
    gv1.index_add_(1, neighbours.reshape({-1}), gnb.reshape({fr, ne * 4, 2}));
    dq = dq + at::matmul(gv1.reshape({fr, 2 * nv}), step1).reshape(dq.sizes());
    return {dq, at::Tensor(), at::Tensor(), at::Tensor(), at::Tensor(), at::Tensor(), at::Tensor(), at::Tensor(),
            at::Tensor()};
  }
};

void check_targets(const ARAPData& d, const at::Tensor& targets) {
  ANICLIPART_CHECK(d.step1.defined(), "data is empty: call arap_precompute first");
  ANICLIPART_CHECK(targets.defined() && targets.dim() == 3 && targets.size(1) == d.num_handles() &&
                       targets.size(2) == 2 && targets.size(0) >= 1,
                   "targets must have shape [>0, ", d.num_handles(), ", 2], got ",
                   targets.defined() ? targets.sizes() : at::IntArrayRef{});
  ANICLIPART_CHECK(at::isFloatingType(targets.scalar_type()), "targets must be a floating tensor");
  ANICLIPART_CHECK(targets.device() == d.step1.device(), "targets are on ", targets.device(),
                   " but the ARAP data is on ", d.step1.device());
}

}  // namespace

at::Tensor arap_solve(const ARAPData& data, const at::Tensor& targets) {
  check_targets(data, targets);
  at::Tensor q = targets.to(at::kDouble).contiguous();
  return ARAPFunction::apply(q, data.step1, data.step2_chol, data.neighbours, data.edge_fit, data.edges,
                             data.edge_rest, data.handles, data.weight);
}

at::Tensor arap_similarity_step(const ARAPData& data, const at::Tensor& targets) {
  check_targets(data, targets);
  return step1_apply(data.step1, targets.to(at::kDouble).contiguous());
}

}  // namespace aniclipart::deform
