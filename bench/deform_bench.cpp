// ARAP and LBS timings (docs/BENCHMARKS.md, "Deformation (ARAP)"). Meshes: the peers' man_dance
// ARAP mesh (V=286, 13 handles) and a jittered 25×20 grid (V=500, 13 handles). The official
// implementation's figures (peers/RESULTS.md) are forward+backward of Q frames of batched ARAP.
// Run with --benchmark_min_time=… and compare medians; threads: LibTorch's intra-op pool (set
// OMP_NUM_THREADS / the Threads argument).
#include <benchmark/benchmark.h>

#include <ATen/ATen.h>
#include <ATen/Parallel.h>

#include <cmath>

#include "aniclipart/deform/arap.h"
#include "aniclipart/deform/deform_cpu.h"
#include "aniclipart/deform/lbs.h"
#include "deform/mesh_fixtures.h"

namespace {

using aniclipart::deform::ARAPData;

aniclipart::test::TestMesh dense_mesh() {
  // 25 by 20 vertices; handles spread over the grid.
  std::vector<int64_t> handles;
  for (int k = 0; k < 13; ++k) handles.push_back((k * 37 + 11) % 500);
  return aniclipart::test::grid_mesh(24, 19, 9.0, handles);
}

const aniclipart::test::TestMesh& mesh(int which) {
  static const aniclipart::test::TestMesh man = aniclipart::test::man_dance_mesh();
  static const aniclipart::test::TestMesh dense = dense_mesh();
  return which == 0 ? man : dense;
}

at::Tensor targets_for(const aniclipart::test::TestMesh& m, int64_t frames) {
  at::Tensor rest = m.vertices.index_select(0, m.handles);
  at::Tensor q = at::arange(frames, at::kDouble).reshape({-1, 1, 1});
  at::Tensor c = at::arange(m.handles.size(0), at::kDouble).reshape({1, -1, 1});
  at::Tensor phase = 2 * M_PI * q / frames + at::cat({0.7 * c, 1.3 * c}, 2);
  return rest.unsqueeze(0) + at::cat({6 * at::sin(phase.slice(2, 0, 1)), 4 * at::cos(phase.slice(2, 1, 2))}, 2);
}

// Args: mesh (0 man_dance, 1 dense), frames, threads.
void BM_ArapForwardBackward(benchmark::State& state) {
  at::set_num_threads(static_cast<int>(state.range(2)));
  const auto& m = mesh(static_cast<int>(state.range(0)));
  const ARAPData d = aniclipart::deform::arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
  const at::Tensor q0 = targets_for(m, state.range(1));
  const at::Tensor w = at::rand({state.range(1), m.vertices.size(0), 2}, at::kDouble);
  for (auto _ : state) {
    at::Tensor q = q0.clone().set_requires_grad(true);
    at::Tensor v = aniclipart::deform::arap_solve(d, q);
    (v * w).sum().backward();
    benchmark::DoNotOptimize(q.grad().data_ptr());
  }
  state.counters["V"] = static_cast<double>(m.vertices.size(0));
}

void BM_ArapForward(benchmark::State& state) {
  at::set_num_threads(static_cast<int>(state.range(2)));
  const auto& m = mesh(static_cast<int>(state.range(0)));
  const ARAPData d = aniclipart::deform::arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
  const at::Tensor q = targets_for(m, state.range(1));
  for (auto _ : state) {
    at::Tensor v = aniclipart::deform::arap_solve(d, q);
    benchmark::DoNotOptimize(v.data_ptr());
  }
  state.counters["V"] = static_cast<double>(m.vertices.size(0));
}

void BM_ArapPrecompute(benchmark::State& state) {
  at::set_num_threads(static_cast<int>(state.range(1)));
  const auto& m = mesh(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    ARAPData d = aniclipart::deform::arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
    benchmark::DoNotOptimize(d.step1.data_ptr());
  }
}

void BM_LbsForward(benchmark::State& state) {
  at::set_num_threads(1);
  const auto& m = mesh(static_cast<int>(state.range(0)));
  const auto d = aniclipart::deform::lbs_precompute(m.vertices, m.faces, m.handles);
  const at::Tensor q = targets_for(m, state.range(1));
  for (auto _ : state) {
    at::Tensor v = aniclipart::deform::lbs_solve(d, q);
    benchmark::DoNotOptimize(v.data_ptr());
  }
}

// The playback solver (deform_cpu.h, Eigen, what export uses): the same meshes.
struct PlainMesh {
  std::vector<aniclipart::svg::Vec2> vertices;
  std::vector<std::array<int, 3>> faces;
  std::vector<int64_t> handles;
};

PlainMesh plain(const aniclipart::test::TestMesh& m) {
  PlainMesh p;
  const at::Tensor v = m.vertices.contiguous(), f = m.faces.contiguous(), h = m.handles.contiguous();
  for (int64_t i = 0; i < v.size(0); ++i) p.vertices.push_back({v[i][0].item<double>(), v[i][1].item<double>()});
  for (int64_t t = 0; t < f.size(0); ++t)
    p.faces.push_back({static_cast<int>(f[t][0].item<int64_t>()), static_cast<int>(f[t][1].item<int64_t>()),
                       static_cast<int>(f[t][2].item<int64_t>())});
  p.handles.assign(h.data_ptr<int64_t>(), h.data_ptr<int64_t>() + h.numel());
  return p;
}

std::vector<std::vector<aniclipart::svg::Vec2>> plain_targets(const at::Tensor& q) {  // [Fr, K, 2]
  std::vector<std::vector<aniclipart::svg::Vec2>> out(static_cast<size_t>(q.size(0)));
  for (int64_t f = 0; f < q.size(0); ++f)
    for (int64_t k = 0; k < q.size(1); ++k) out[f].push_back({q[f][k][0].item<double>(), q[f][k][1].item<double>()});
  return out;
}

void BM_ArapCpuPrecompute(benchmark::State& state) {
  const PlainMesh p = plain(mesh(static_cast<int>(state.range(0))));
  for (auto _ : state) {
    aniclipart::deform::ArapCpu a(p.vertices, p.faces, p.handles, 3000.0);
    benchmark::DoNotOptimize(&a);
  }
  state.counters["V"] = static_cast<double>(p.vertices.size());
}

void BM_ArapCpuForward(benchmark::State& state) {
  const auto& m = mesh(static_cast<int>(state.range(0)));
  const PlainMesh p = plain(m);
  const aniclipart::deform::ArapCpu a(p.vertices, p.faces, p.handles, 3000.0);
  const auto q = plain_targets(targets_for(m, state.range(1)));
  for (auto _ : state)
    for (const auto& t : q) {
      auto v = a.solve(t);
      benchmark::DoNotOptimize(v.data());
    }
}

}  // namespace

BENCHMARK(BM_ArapCpuPrecompute)->ArgNames({"mesh"})->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArapCpuForward)->ArgNames({"mesh", "frames"})->Args({0, 24})->Args({1, 24})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArapForwardBackward)
    ->ArgNames({"mesh", "frames", "threads"})
    ->Args({0, 24, 1})->Args({0, 6, 1})->Args({1, 24, 1})->Args({1, 6, 1})
    ->Args({0, 24, 2})->Args({1, 24, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArapForward)
    ->ArgNames({"mesh", "frames", "threads"})
    ->Args({0, 24, 1})->Args({0, 6, 1})->Args({1, 24, 1})->Args({1, 6, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArapPrecompute)->ArgNames({"mesh", "threads"})->Args({0, 1})->Args({1, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LbsForward)->ArgNames({"mesh", "frames"})->Args({0, 24})->Args({1, 24})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
