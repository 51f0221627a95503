// deform_cpu (Eigen, plain arrays) against the differentiable LibTorch solvers: the same systems,
// so the same deformed vertices to rounding, and the same errors on bad input.
#include "aniclipart/deform/deform_cpu.h"

#include <gtest/gtest.h>

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/arap.h"
#include "aniclipart/deform/lbs.h"
#include "mesh_fixtures.h"

namespace aniclipart::deform {
namespace {

std::vector<svg::Vec2> points(const at::Tensor& t) {  // [n, 2]
  const at::Tensor c = t.to(at::kDouble).contiguous();
  std::vector<svg::Vec2> out(static_cast<size_t>(c.size(0)));
  for (size_t i = 0; i < out.size(); ++i) out[i] = {c[i][0].item<double>(), c[i][1].item<double>()};
  return out;
}

std::vector<std::array<int, 3>> triangles(const at::Tensor& f) {
  std::vector<std::array<int, 3>> out;
  for (int64_t t = 0; t < f.size(0); ++t)
    out.push_back({static_cast<int>(f[t][0].item<int64_t>()), static_cast<int>(f[t][1].item<int64_t>()),
                   static_cast<int>(f[t][2].item<int64_t>())});
  return out;
}

std::vector<int64_t> indices(const at::Tensor& h) {
  const at::Tensor c = h.to(at::kLong).contiguous();
  return {c.data_ptr<int64_t>(), c.data_ptr<int64_t>() + c.numel()};
}

double max_difference(const std::vector<svg::Vec2>& a, const at::Tensor& b) {  // b [n, 2]
  EXPECT_EQ(static_cast<int64_t>(a.size()), b.size(0));
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i)
    m = std::max({m, std::abs(a[i].x - b[i][0].item<double>()), std::abs(a[i].y - b[i][1].item<double>())});
  return m;
}

// Handle targets: the rest positions moved by a smooth bend plus noise of ~10 px.
at::Tensor bent_targets(const test::TestMesh& m, uint64_t seed) {
  auto gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  const at::Tensor rest = m.vertices.index_select(0, m.handles);
  const at::Tensor bend = at::stack({(rest.select(1, 1) * 0.03).sin() * 12, (rest.select(1, 0) * 0.02).cos() * 8}, 1);
  return rest + bend + at::randn(rest.sizes(), gen, at::kDouble) * 3;
}

TEST(ArapCpu, MatchesArapSolveOnAGridAndTheManDanceMesh) {
  for (const test::TestMesh& m : {test::grid_mesh(8, 6, 10, {0, 8, 30, 62}), test::man_dance_mesh()}) {
    const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles, 3000);
    const ArapCpu cpu(points(m.vertices), triangles(m.faces), indices(m.handles), 3000);
    for (uint64_t seed : {1, 2, 3}) {
      const at::Tensor q = bent_targets(m, seed);
      const at::Tensor reference = arap_solve(d, q.unsqueeze(0))[0];
      EXPECT_LT(max_difference(cpu.solve(points(q)), reference), 1e-7) << "V=" << m.vertices.size(0);
    }
  }
}

TEST(ArapCpu, RejectsWhatArapPrecomputeRejects) {
  const test::TestMesh m = test::grid_mesh(3, 3, 10, {0, 15});
  const auto v = points(m.vertices);
  const auto f = triangles(m.faces);
  EXPECT_THROW(ArapCpu(v, f, {0}), Error);        // one handle
  EXPECT_THROW(ArapCpu(v, f, {0, 0}), Error);     // repeated
  EXPECT_THROW(ArapCpu(v, f, {0, 99}), Error);    // out of range
  EXPECT_THROW(ArapCpu(v, f, {0, 15}, 0.0), Error);
  auto broken = v;
  broken[3].x = std::nan("");
  EXPECT_THROW(ArapCpu(broken, f, {0, 15}), Error);
  const ArapCpu ok(v, f, {0, 15});
  EXPECT_THROW(ok.solve({{0, 0}}), Error);        // wrong number of targets
}

TEST(LbsCpu, MatchesLbsSolve) {
  for (const test::TestMesh& m : {test::grid_mesh(8, 6, 10, {0, 8, 30, 62}), test::man_dance_mesh()}) {
    const LBSData d = lbs_precompute(m.vertices, m.faces, m.handles);
    const LbsCpu cpu(points(m.vertices), triangles(m.faces), indices(m.handles));
    const at::Tensor q = bent_targets(m, 5);
    EXPECT_LT(max_difference(cpu.solve(points(q)), lbs_solve(d, q.unsqueeze(0))[0]), 1e-9);
  }
  const test::TestMesh g = test::grid_mesh(3, 3, 10, {0, 15});
  EXPECT_THROW(LbsCpu(points(g.vertices), triangles(g.faces), {0, 0}), Error);
}

}  // namespace
}  // namespace aniclipart::deform
