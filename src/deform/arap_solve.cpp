// arap_solve: the per-frame two-step ARAP (forward) and its adjoint (backward) in one autograd
// Function, batched over frames. Step 1 is a GEMM with the precomputed map; the per-edge rotation
// fit runs as a raw-loop kernel on the CPU (arap_edge_kernel.h) or as tensor ops on other devices;
// step 2 and its adjoint are Cholesky solves with the stored factor.
#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <torch/csrc/autograd/custom_function.h>

#include <tuple>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/arap.h"
#include "arap_edge_kernel.h"
#include "arap_solve_internal.h"

namespace aniclipart::deform {
namespace {

constexpr double kMinFitNorm = 1e-12;

// Solves (A2ᵀA2) X = B for B [V, Fr, 2] (x, y and all frames are the 2·Fr columns of one solve).
at::Tensor step2_solve(const at::Tensor& chol, const at::Tensor& b) {
  const int64_t nv = b.size(0), fr = b.size(1);
  return at::cholesky_solve(b.reshape({nv, 2 * fr}), chol, /*upper=*/false).reshape({nv, fr, 2});
}

// v' [Fr, V, 2] = step1 [2V, 2K] · q [Fr, K, 2], interleaved.
at::Tensor step1_apply(const at::Tensor& step1, const at::Tensor& q) {
  const int64_t fr = q.size(0);
  return at::matmul(q.reshape({fr, -1}), step1.t()).reshape({fr, step1.size(0) / 2, 2});
}

struct EdgeConsts {
  at::Tensor neighbours, edges, fit, rest;  // [E,4], [E,2], [E,2,8], [E,2]
};

detail::EdgeKernelArgs kernel_args(const EdgeConsts& k, int64_t frames, int64_t vertices) {
  detail::EdgeKernelArgs a;
  a.frames = frames, a.edges = k.edges.size(0), a.vertices = vertices;
  a.neighbours = k.neighbours.data_ptr<int64_t>();
  a.ends = k.edges.data_ptr<int64_t>();
  a.fit = k.fit.data_ptr<double>();
  a.rest = k.rest.data_ptr<double>();
  a.min_norm = kMinFitNorm;
  return a;
}

// Edge terms A2ᵀt [V, Fr, 2], unit fit directions [Fr, E, 2] and norms [Fr, E].
std::tuple<at::Tensor, at::Tensor, at::Tensor> edges_forward(const EdgeConsts& k, const at::Tensor& v1,
                                                             bool use_kernel) {
  const int64_t fr = v1.size(0), nv = v1.size(1), ne = k.edges.size(0);
  if (use_kernel) {
    at::Tensor rhs = at::zeros({nv, fr, 2}, v1.options());
    at::Tensor dir = at::empty({fr, ne, 2}, v1.options());
    at::Tensor norm = at::empty({fr, ne}, v1.options());
    const detail::EdgeKernelArgs a = kernel_args(k, fr, nv);
    const double* pv = v1.data_ptr<double>();
    double *pr = rhs.data_ptr<double>(), *pd = dir.data_ptr<double>(), *pn = norm.data_ptr<double>();
    // Frames write disjoint entries of rhs, dir and norm.
    at::parallel_for(0, fr, 4, [&](int64_t b, int64_t e) {
      for (int64_t f = b; f < e; ++f) detail::edge_forward_frame(a, f, pv, pr, pd, pn);
    });
    return {rhs, dir, norm};
  }
  at::Tensor nb = v1.index_select(1, k.neighbours.reshape({-1})).reshape({fr, ne, 1, 8});
  at::Tensor cs = (nb * k.fit.unsqueeze(0)).sum(-1);                      // [Fr, E, 2]
  at::Tensor norm = cs.norm(2, -1).clamp_min(kMinFitNorm);                 // [Fr, E]
  at::Tensor dir = cs / norm.unsqueeze(-1);
  at::Tensor c = dir.select(-1, 0), s = dir.select(-1, 1);
  at::Tensor ex = k.rest.select(1, 0), ey = k.rest.select(1, 1);
  at::Tensor t = at::stack({c * ex + s * ey, c * ey - s * ex}, -1).permute({1, 0, 2});  // [E, Fr, 2]
  at::Tensor rhs = at::zeros({nv, fr, 2}, v1.options());
  rhs.index_add_(0, k.edges.select(1, 1), t);
  rhs.index_add_(0, k.edges.select(1, 0), -t);
  return {rhs, dir, norm};
}

// dL/dv1 [Fr, V, 2] from lam [V, Fr, 2] = (A2ᵀA2)⁻¹ dL/dv''.
at::Tensor edges_backward(const EdgeConsts& k, const at::Tensor& lam, const at::Tensor& dir, const at::Tensor& norm,
                          bool use_kernel) {
  const int64_t nv = lam.size(0), fr = lam.size(1), ne = k.edges.size(0);
  at::Tensor gv1 = at::zeros({fr, nv, 2}, lam.options());
  if (use_kernel) {
    const detail::EdgeKernelArgs a = kernel_args(k, fr, nv);
    const double *pl = lam.data_ptr<double>(), *pd = dir.data_ptr<double>(), *pn = norm.data_ptr<double>();
    double* pg = gv1.data_ptr<double>();
    at::parallel_for(0, fr, 4, [&](int64_t b, int64_t e) {
      for (int64_t f = b; f < e; ++f) detail::edge_backward_frame(a, f, pl, pd, pn, pg);
    });
    return gv1;
  }
  at::Tensor dt = (lam.index_select(0, k.edges.select(1, 1)) - lam.index_select(0, k.edges.select(1, 0)))
                      .permute({1, 0, 2});                                 // [Fr, E, 2]
  at::Tensor ex = k.rest.select(1, 0), ey = k.rest.select(1, 1);
  at::Tensor dtx = dt.select(-1, 0), dty = dt.select(-1, 1);
  at::Tensor gdir = at::stack({dtx * ex + dty * ey, dtx * ey - dty * ex}, -1);
  at::Tensor ga = (gdir - dir * (dir * gdir).sum(-1, true)) / norm.unsqueeze(-1);
  at::Tensor gnb = (ga.unsqueeze(-1) * k.fit.unsqueeze(0)).sum(-2);       // [Fr, E, 8]
  gv1.index_add_(1, k.neighbours.reshape({-1}), gnb.reshape({fr, ne * 4, 2}));
  return gv1;
}

class ARAPFunction : public torch::autograd::Function<ARAPFunction> {
 public:
  // q: [Fr, K, 2] float64; the other tensors are ARAPData's constants (saved for backward).
  static at::Tensor forward(torch::autograd::AutogradContext* ctx, const at::Tensor& q, const at::Tensor& step1,
                            const at::Tensor& chol, const at::Tensor& neighbours, const at::Tensor& edge_fit,
                            const at::Tensor& edges, const at::Tensor& edge_rest, const at::Tensor& handles,
                            double weight, bool use_kernel) {
    const EdgeConsts k{neighbours, edges, edge_fit, edge_rest};
    at::Tensor v1 = step1_apply(step1, q).contiguous();                       // [Fr, V, 2]
    auto [rhs, dir, norm] = edges_forward(k, v1, use_kernel);                 // rhs [V, Fr, 2]
    rhs.index_add_(0, handles, q.permute({1, 0, 2}) * (weight * weight));
    at::Tensor v2 = step2_solve(chol, rhs).permute({1, 0, 2}).contiguous();  // [Fr, V, 2]
    ctx->save_for_backward({step1, chol, neighbours, edge_fit, edges, edge_rest, handles, dir, norm});
    ctx->saved_data["weight"] = weight;
    ctx->saved_data["kernel"] = use_kernel;
    return v2;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto s = ctx->get_saved_variables();
    const at::Tensor &step1 = s[0], &chol = s[1], &handles = s[6], &dir = s[7], &norm = s[8];
    const EdgeConsts k{s[2], s[4], s[3], s[5]};
    const double weight = ctx->saved_data["weight"].toDouble();
    const bool use_kernel = ctx->saved_data["kernel"].toBool();
    const int64_t fr = grads[0].size(0), nv = grads[0].size(1);
    // Adjoint of step 2 (A2ᵀA2 is symmetric: the same factor).
    at::Tensor lam = step2_solve(chol, grads[0].permute({1, 0, 2}).contiguous()).contiguous();  // [V, Fr, 2]
    at::Tensor dq = lam.index_select(0, handles).permute({1, 0, 2}) * (weight * weight);
    at::Tensor gv1 = edges_backward(k, lam, dir, norm, use_kernel);
    dq = dq + at::matmul(gv1.reshape({fr, 2 * nv}), step1).reshape(dq.sizes());
    return {dq, at::Tensor(), at::Tensor(), at::Tensor(), at::Tensor(), at::Tensor(), at::Tensor(), at::Tensor(),
            at::Tensor(), at::Tensor()};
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

namespace detail {

at::Tensor arap_solve_impl(const ARAPData& data, const at::Tensor& targets, bool use_kernel) {
  check_targets(data, targets);
  ANICLIPART_CHECK(!use_kernel || targets.is_cpu(), "the raw-loop kernel runs on the CPU only");
  at::Tensor q = targets.to(at::kDouble).contiguous();
  return ARAPFunction::apply(q, data.step1, data.step2_chol, data.neighbours.contiguous(),
                             data.edge_fit.contiguous(), data.edges.contiguous(), data.edge_rest.contiguous(),
                             data.handles, data.weight, use_kernel);
}

}  // namespace detail

at::Tensor arap_solve(const ARAPData& data, const at::Tensor& targets) {
  return detail::arap_solve_impl(data, targets, targets.is_cpu());
}

at::Tensor arap_similarity_step(const ARAPData& data, const at::Tensor& targets) {
  check_targets(data, targets);
  return step1_apply(data.step1, targets.to(at::kDouble).contiguous());
}

}  // namespace aniclipart::deform
