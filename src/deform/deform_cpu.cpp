// deform_cpu: the ARAP and LBS systems of deform_systems.h factored with Eigen: sparse Cholesky
// throughout — step 1's least squares by the normal equations with iterative refinement on the
// residual of the stacked system (corrected semi-normal equations: QR's accuracy at a fraction of
// sparse QR's cost), step 2 and the harmonic weights directly.
#include "aniclipart/deform/deform_cpu.h"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "aniclipart/core/error.h"
#include "arap_edge_kernel.h"
#include "deform_systems.h"

namespace aniclipart::deform {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Refinement steps of step 1's least squares (each: two sparse products and one Cholesky solve).
constexpr int kRefinements = 2;

SparseMatrix sparse_matrix(int64_t rows, int64_t cols, const std::vector<MatrixEntry>& entries) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(entries.size());
  for (const MatrixEntry& e : entries)
    t.emplace_back(static_cast<int>(e.row), static_cast<int>(e.col), e.value);
  SparseMatrix m(rows, cols);
  m.setFromTriplets(t.begin(), t.end());  // duplicates add up
  m.makeCompressed();
  return m;
}

std::vector<double> flat(const std::vector<svg::Vec2>& v) {
  std::vector<double> out;
  out.reserve(2 * v.size());
  for (const auto& p : v) out.push_back(p.x), out.push_back(p.y);
  return out;
}

std::vector<int64_t> flat(const std::vector<std::array<int, 3>>& faces) {
  std::vector<int64_t> out;
  out.reserve(3 * faces.size());
  for (const auto& f : faces) out.insert(out.end(), {f[0], f[1], f[2]});
  return out;
}

}  // namespace

struct ArapCpu::Factors {
  ArapSystem system;
  SparseMatrix a1, a1t;                          // step 1's stacked system and its transpose
  Eigen::SimplicialLDLT<SparseMatrix> step1;     // A1ᵀA1
  Eigen::SimplicialLLT<SparseMatrix> step2;      // A2ᵀA2
  std::vector<int64_t> handles;
};

ArapCpu::ArapCpu(const std::vector<svg::Vec2>& vertices, const std::vector<std::array<int, 3>>& faces,
                 const std::vector<int64_t>& handles, double weight) {
  auto f = std::make_shared<Factors>();
  const std::vector<double> rest = flat(vertices);
  const std::vector<int64_t> tris = flat(faces);
  const int64_t nv = static_cast<int64_t>(vertices.size()), nk = static_cast<int64_t>(handles.size());
  f->system = arap_system(rest.data(), nv, tris.data(), static_cast<int64_t>(faces.size()), handles.data(), nk, weight);
  f->handles = handles;
  const int64_t ne = static_cast<int64_t>(f->system.topo.edges.size());
  f->a1 = sparse_matrix(2 * ne + 2 * nk, 2 * nv, f->system.step1);
  f->a1t = f->a1.transpose();
  f->step1.compute(f->a1t * f->a1);
  bool full_rank = f->step1.info() == Eigen::Success;
  const Eigen::VectorXd d = f->step1.vectorD();
  const double largest = d.size() ? d.cwiseAbs().maxCoeff() : 0.0;
  for (Eigen::Index i = 0; i < d.size() && full_rank; ++i) full_rank = d[i] > 1e-13 * largest;
  ANICLIPART_CHECK(full_rank, "the step-1 system is rank deficient: degenerate mesh geometry");
  f->step2.compute(sparse_matrix(nv, nv, f->system.step2));
  ANICLIPART_CHECK(f->step2.info() == Eigen::Success, "the step-2 system is not positive definite");
  factors_ = std::move(f);
}

std::vector<svg::Vec2> ArapCpu::solve(const std::vector<svg::Vec2>& targets) const {
  const Factors& f = *factors_;
  const ArapSystem& s = f.system;
  const int64_t nv = s.num_vertices, nk = s.num_handles, ne = static_cast<int64_t>(s.topo.edges.size());
  ANICLIPART_CHECK(static_cast<int64_t>(targets.size()) == nk, "targets must have ", nk, " points, got ",
                   targets.size());
  // Step 1: v' = argmin |A1 v' − [0; w q]|² (interleaved x, y).
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * ne + 2 * nk);
  for (int64_t c = 0; c < nk; ++c) b[2 * ne + 2 * c] = s.weight * targets[c].x, b[2 * ne + 2 * c + 1] = s.weight * targets[c].y;
  Eigen::VectorXd v1 = f.step1.solve(f.a1t * b);
  for (int r = 0; r < kRefinements; ++r) v1 += f.step1.solve(f.a1t * (b - f.a1 * v1));
  // Step 2: the per-edge rotations of step 1 (the kernel arap_solve runs on the CPU), then A2ᵀA2 v'' = A2ᵀ t.
  detail::EdgeKernelArgs a;
  a.frames = 1, a.edges = ne, a.vertices = nv;
  a.neighbours = s.neighbours.data(), a.ends = s.edges.data(), a.fit = s.edge_fit.data(), a.rest = s.edge_rest.data();
  std::vector<double> rhs(2 * nv, 0.0), dir(2 * ne), norm(ne);
  detail::edge_forward_frame(a, 0, v1.data(), rhs.data(), dir.data(), norm.data());
  const double w2 = s.weight * s.weight;
  for (int64_t c = 0; c < nk; ++c) rhs[2 * f.handles[c]] += targets[c].x * w2, rhs[2 * f.handles[c] + 1] += targets[c].y * w2;
  Eigen::MatrixXd rhs_xy(nv, 2);
  for (int64_t v = 0; v < nv; ++v) rhs_xy(v, 0) = rhs[2 * v], rhs_xy(v, 1) = rhs[2 * v + 1];
  const Eigen::MatrixXd v2 = f.step2.solve(rhs_xy);
  std::vector<svg::Vec2> out(nv);
  for (int64_t v = 0; v < nv; ++v) out[v] = {v2(v, 0), v2(v, 1)};
  return out;
}

LbsCpu::LbsCpu(const std::vector<svg::Vec2>& vertices, const std::vector<std::array<int, 3>>& faces,
               const std::vector<int64_t>& handles)
    : rest_(vertices), handles_(handles) {
  const std::vector<double> rest = flat(vertices);
  const std::vector<int64_t> tris = flat(faces);
  const int64_t nv = static_cast<int64_t>(vertices.size()), nk = static_cast<int64_t>(handles.size());
  const HarmonicSystem s =
      harmonic_system(rest.data(), nv, tris.data(), static_cast<int64_t>(faces.size()), handles.data(), nk);
  // Dirichlet at the handles: L_ff W_f = −L_fh I.
  std::vector<int64_t> free_index(nv, -1);
  int64_t nf = 0;
  for (int64_t v = 0; v < nv; ++v)
    if (s.handle_of_vertex[v] < 0) free_index[v] = nf++;
  weights_.assign(nv * nk, 0.0);
  for (int64_t c = 0; c < nk; ++c) weights_[handles[c] * nk + c] = 1.0;
  if (nf == 0) return;
  std::vector<MatrixEntry> lff;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nf, nk);
  for (const MatrixEntry& e : s.laplacian) {
    const int64_t r = free_index[e.row];
    if (r < 0) continue;
    if (free_index[e.col] >= 0) lff.push_back({r, free_index[e.col], e.value});
    else rhs(r, s.handle_of_vertex[e.col]) -= e.value;
  }
  Eigen::SimplicialLDLT<SparseMatrix> solver(sparse_matrix(nf, nf, lff));
  ANICLIPART_CHECK(solver.info() == Eigen::Success, "the harmonic-weight system is singular");
  const Eigen::MatrixXd wf = solver.solve(rhs);
  for (int64_t v = 0; v < nv; ++v)
    if (free_index[v] >= 0)
      for (int64_t c = 0; c < nk; ++c) weights_[v * nk + c] = wf(free_index[v], c);
}

std::vector<svg::Vec2> LbsCpu::solve(const std::vector<svg::Vec2>& targets) const {
  const int64_t nv = static_cast<int64_t>(rest_.size()), nk = static_cast<int64_t>(handles_.size());
  ANICLIPART_CHECK(static_cast<int64_t>(targets.size()) == nk, "targets must have ", nk, " points, got ",
                   targets.size());
  std::vector<svg::Vec2> shift(nk), out(rest_);
  for (int64_t c = 0; c < nk; ++c) shift[c] = {targets[c].x - rest_[handles_[c]].x, targets[c].y - rest_[handles_[c]].y};
  for (int64_t v = 0; v < nv; ++v)
    for (int64_t c = 0; c < nk; ++c) {
      const double w = weights_[v * nk + c];
      out[v].x += w * shift[c].x, out[v].y += w * shift[c].y;
    }
  return out;
}

}  // namespace aniclipart::deform
