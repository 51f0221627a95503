// The animation core on a CUDA GPU — the differentiable rasterizer and ARAP — for a machine that has
// only PyTorch installed (built by bench_t2v.sh against its LibTorch, run by gpu_check.sh):
//   checks: CUDA tensors give the CPU's results — the rasterizer's image and gradients (float64 and
//     float32, the scene of tests/raster/scene_builders.h that mixes every feature), the textured-mesh
//     warp's (float64, folded triangles) and ARAP's deformed vertices and target gradients (the
//     official man_dance mesh, float64);
//   timings: rasterizer forward and forward+backward for F frames at S² on a character-sized scene, the
//     warp's (24 × 24 grid, 512² texture), and ARAP forward+backward for F frames, CUDA and CPU in the
//     same run, with the peak CUDA memory.
//
//   animation_core_cuda [--frames 24] [--size 256] [--iters 10] [--paths 120] [--check-only] [--smoke-cpu]
// Exit status: 0 when the checks pass, 1 when one does not, 2 for bad arguments or no CUDA.
#include <ATen/ATen.h>
#include <torch/csrc/autograd/autograd.h>
#include <torch/cuda.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#ifdef ANICLIPART_WITH_CUDA
#include <c10/cuda/CUDACachingAllocator.h>
#endif

#include "aniclipart/deform/arap.h"
#include "aniclipart/raster/rasterize.h"
#include "aniclipart/raster/warp_texture.h"
#include "deform/mesh_fixtures.h"
#include "raster/device_agreement.h"
#include "raster/scene_builders.h"
#include "raster/warp_fixtures.h"

using namespace aniclipart;

namespace {

struct Options {
  int frames = 24, size = 256, iters = 10, paths = 120;
  bool check_only = false;
  bool smoke_cpu = false;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> int {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "animation_core_cuda: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::atoi(argv[++i]);
    };
    if (a == "--frames") o.frames = value();
    else if (a == "--size") o.size = value();
    else if (a == "--iters") o.iters = value();
    else if (a == "--paths") o.paths = value();
    else if (a == "--check-only") o.check_only = true;
    else if (a == "--smoke-cpu") o.smoke_cpu = true;
    else {
      std::fprintf(stderr, "animation_core_cuda: unknown argument %s\n", a.c_str());
      std::exit(2);
    }
  }
  return o;
}

// The device under test: CUDA, or the CPU for --smoke-cpu (a run of this program's own logic on a
// machine without a GPU: every "CUDA" figure is then a second CPU run).
at::Device g_device(at::kCUDA);
bool on_gpu() { return g_device.is_cuda(); }
// Row label of a timing: the device under test or the CPU reference.
const char* label(bool device_under_test) { return device_under_test ? (on_gpu() ? "cuda" : "smoke") : "cpu "; }

void sync() {
  if (on_gpu()) torch::cuda::synchronize();
}

double max_abs(const at::Tensor& t) { return t.abs().max().item<double>(); }

template <typename F>
double time_ms(int iters, bool cuda, F&& f) {
  f();  // warm-up
  if (cuda) sync();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < iters; ++i) f();
  if (cuda) sync();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / iters;
}

// Prints one agreement line; true when it holds.
bool report(const char* what, const test::Agreement& a, const char* grad_a, const char* grad_b) {
  std::printf("check %s: image max |Δ| %.3g (tol %.0e), %s max |Δ|/scale %.3g, %s %.3g (tol %.0e): %s\n", what,
              a.image, a.image_tol, grad_a, a.grad_a, grad_b, a.grad_b, a.grad_tol, a.ok() ? "ok" : "FAIL");
  return a.ok();
}

// CPU vs CUDA ARAP on the official man_dance mesh: deformed vertices and ∂/∂targets (float64).
bool check_arap() {
  const test::TestMesh m = test::man_dance_mesh();
  const deform::ARAPData cpu = deform::arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
  const deform::ARAPData gpu = deform::arap_data_to(cpu, g_device);
  at::manual_seed(3);
  const at::Tensor q = m.vertices.index_select(0, m.handles).unsqueeze(0) + 5 * at::randn({24, m.handles.size(0), 2}, at::kDouble);
  at::Tensor q_cpu = q.clone().requires_grad_(true), q_gpu = q.to(g_device).requires_grad_(true);
  const at::Tensor v_cpu = deform::arap_solve(cpu, q_cpu), v_gpu = deform::arap_solve(gpu, q_gpu);
  const at::Tensor w = at::rand(v_cpu.sizes(), at::kDouble);
  torch::autograd::backward({(v_cpu * w).sum()});
  torch::autograd::backward({(v_gpu * w.to(g_device)).sum()});
  const double d_v = max_abs(v_gpu.cpu() - v_cpu) / std::max(1.0, max_abs(v_cpu));
  const double d_g = max_abs(q_gpu.grad().cpu() - q_cpu.grad()) / std::max(1.0, max_abs(q_cpu.grad()));
  const bool ok = d_v <= 1e-9 && d_g <= 1e-9 && max_abs(q_cpu.grad()) > 1e-3;
  std::printf("check arap float64 (V=%lld, 24 frames): vertices max |Δ|/scale %.3g, ∂targets %.3g (tol 1e-09): %s\n",
              static_cast<long long>(m.vertices.size(0)), d_v, d_g, ok ? "ok" : "FAIL");
  return ok;
}

void bench_warp(const Options& opt) {
  const test::GridMesh m = test::grid_mesh(24, 24, 0, 0, 512, 512, at::kFloat);
  const at::Tensor tex = test::smooth_texture(512, 512, 8, at::kFloat);
  raster::WarpTextureOptions o;
  o.width = o.height = opt.size;
  o.output_scale = opt.size / 512.0;
  at::manual_seed(6);
  const at::Tensor frames = m.vertices.unsqueeze(0) + 3.0f * at::randn({opt.frames, m.vertices.size(0), 2}, at::kFloat);
  for (const bool cuda : {true, false}) {
    const at::Device dev = cuda ? g_device : at::Device(at::kCPU);
    const at::Tensor t = tex.to(dev), rest = m.vertices.to(dev), faces = m.faces.to(dev), v = frames.to(dev);
    const at::Tensor w = at::rand({opt.frames, opt.size, opt.size, 4}, v.options());
    const int iters = cuda ? opt.iters : std::max(1, opt.iters / 5);
    const double fwd = time_ms(iters, cuda, [&] { raster::warp_texture(t, rest, faces, v, o); });
    const double both = time_ms(iters, cuda, [&] {
      at::Tensor vg = v.detach().requires_grad_(true);
      torch::autograd::backward({(raster::warp_texture(t, rest, faces, vg, o) * w).sum()});
    });
    std::printf("%s: warp_texture forward %.2f ms, forward+backward %.2f ms (%lld triangles, %d frames at %dx%d)\n",
                label(cuda), fwd, both, static_cast<long long>(m.faces.size(0)), opt.frames, opt.size,
                opt.size);
  }
}

// A character-sized scene: the mixed scene's features plus `extra` random blobs (a third stroked),
// fitted to size².
svg::Scene bench_scene(int extra) {
  svg::Scene s = test::mixed_scene();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < extra; ++i) {
    svg::Contour c = test::circle_contour(4 + 40 * u(rng), 4 + 32 * u(rng), 1.5 + 6 * u(rng));
    for (size_t k = 1; k + 1 < c.points.size(); ++k) c.points[k] = c.points[k] + svg::Vec2{u(rng) - 0.5, u(rng) - 0.5};
    svg::Path p = test::filled(c, test::solid(float(u(rng)), float(u(rng)), float(u(rng)), 0.9f));
    if (i % 3 == 0) {
      p.stroke = test::solid(0.1f, 0.1f, 0.1f);
      p.stroke_style.width = 0.4;
    }
    s.paths.push_back(p);
  }
  return s;
}


void bench(const Options& opt) {
  const svg::Scene scene = bench_scene(opt.paths);
  const raster::RenderOptions o = raster::fit_options(scene, opt.size, opt.size);
  const raster::RasterLayout layout = raster::make_layout(scene, o);
  const at::Tensor rest = raster::scene_points(scene, o.view, at::kFloat);
  std::vector<at::Tensor> fr;
  for (int f = 0; f < opt.frames; ++f) {
    const double a = 0.15 * std::sin(f * 0.26);
    const at::Tensor c = rest.mean(0, true);
    at::Tensor q = rest - c;
    fr.push_back(at::stack({q.select(1, 0) * std::cos(a) - q.select(1, 1) * std::sin(a),
                            q.select(1, 0) * std::sin(a) + q.select(1, 1) * std::cos(a)}, 1) + c);
  }
  const at::Tensor pts = at::stack(fr).contiguous();
  const at::Tensor col = raster::layer_colors(scene, layout, at::kFloat);
  std::printf("bench: %zu paths, %zu layers, %lld points, %d frames at %dx%d, float32\n", scene.paths.size(),
              layout.layers.size(), static_cast<long long>(layout.point_count), opt.frames, opt.size, opt.size);
  for (const bool cuda : {true, false}) {
    const at::Device dev = cuda ? g_device : at::Device(at::kCPU);
    const at::Tensor p = pts.to(dev), c = col.to(dev);
    const at::Tensor w = at::rand({opt.frames, opt.size, opt.size, 4}, p.options());
#ifdef ANICLIPART_WITH_CUDA
    if (cuda && on_gpu()) c10::cuda::CUDACachingAllocator::resetPeakStats(0);
#endif
    const int iters = cuda ? opt.iters : std::max(1, opt.iters / 5);
    const double fwd = time_ms(iters, cuda, [&] { raster::rasterize(layout, p, c); });
    const double both = time_ms(iters, cuda, [&] {
      at::Tensor pg = p.detach().requires_grad_(true), cg = c.detach().requires_grad_(true);
      torch::autograd::backward({(raster::rasterize(layout, pg, cg) * w).sum()});
    });
    std::printf("%s: forward %.2f ms, forward+backward %.2f ms (%d frames)", label(cuda), fwd, both,
                opt.frames);
#ifdef ANICLIPART_WITH_CUDA
    if (cuda && on_gpu()) {
      const auto stats = c10::cuda::CUDACachingAllocator::getDeviceStats(0);
      std::printf(", peak CUDA memory %.1f MiB", static_cast<double>(stats.allocated_bytes[0].peak) / (1 << 20));
    }
#endif
    std::printf("\n");
  }
}

void bench_arap(const Options& opt) {
  const test::TestMesh m = test::man_dance_mesh();
  const deform::ARAPData cpu = deform::arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
  const at::Tensor q = m.vertices.index_select(0, m.handles).unsqueeze(0) +
                       3 * at::randn({opt.frames, m.handles.size(0), 2}, at::kDouble);
  for (const bool cuda : {true, false}) {
    const deform::ARAPData d = cuda ? deform::arap_data_to(cpu, g_device) : cpu;
    const at::Tensor qd = q.to(d.rest.device());
    const at::Tensor w = at::rand({opt.frames, m.vertices.size(0), 2}, qd.options());
    const double ms = time_ms(opt.iters, cuda, [&] {
      at::Tensor t = qd.detach().requires_grad_(true);
      torch::autograd::backward({(deform::arap_solve(d, t) * w).sum()});
    });
    std::printf("%s: arap forward+backward %.3f ms (V=%lld, %d frames, float64)\n", label(cuda), ms,
                static_cast<long long>(m.vertices.size(0)), opt.frames);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  if (opt.smoke_cpu) {
    g_device = at::Device(at::kCPU);
  } else if (!raster::has_cuda_kernels()) {
    std::fprintf(stderr, "animation_core_cuda: this build has no CUDA kernels (LibTorch without CUDA, or no nvcc)\n");
    return 2;
  }
  if (on_gpu() && !torch::cuda::is_available()) {
    std::fprintf(stderr, "animation_core_cuda: no CUDA device\n");
    return 2;
  }
  bool ok = true;
  ok = report("rasterize float64", test::rasterize_agreement(g_device, at::kDouble), "∂points", "∂colours") && ok;
  ok = report("rasterize float32", test::rasterize_agreement(g_device, at::kFloat), "∂points", "∂colours") && ok;
  ok = report("warp_texture float64", test::warp_agreement(g_device), "∂vertices", "∂texture") && ok;
  ok = check_arap() && ok;
  if (!opt.check_only) {
    bench(opt);
    bench_warp(opt);
    bench_arap(opt);
  }
  return ok ? 0 : 1;
}
