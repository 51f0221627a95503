// raster::warp_texture: identity and translation reproduce the texture, watertight coverage under
// the top-left rule, gradients against central finite differences (double), input checks.
#include "aniclipart/raster/warp_texture.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/csrc/autograd/autograd.h>

#include <cmath>
#include <random>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/raster/render.h"
#include "warp_fixtures.h"

using namespace aniclipart;
using test::GridMesh;
using test::grid_mesh;
using test::smooth_texture;

namespace {

raster::WarpTextureOptions size_options(int w, int h) {
  raster::WarpTextureOptions o;
  o.width = w;
  o.height = h;
  return o;
}

TEST(warp_texture, IdentityReproducesTextureInsideTheMesh) {
  for (auto dtype : {at::kFloat, at::kDouble}) {
    const at::Tensor tex = smooth_texture(40, 30, 0, dtype);
    // The mesh covers the whole texture and more; vertices at non-integer positions.
    const GridMesh m = grid_mesh(7, 6, -2.3, -1.7, 42.9, 31.1, dtype);
    const at::Tensor out = raster::warp_texture(tex, m.vertices, m.faces, m.vertices.unsqueeze(0), size_options(40, 30));
    ASSERT_EQ(out.sizes(), (at::IntArrayRef{1, 30, 40, 4}));
    EXPECT_EQ(out.scalar_type(), dtype);
    const double err = (out[0] - tex).abs().max().item<double>();
    EXPECT_LT(err, dtype == at::kFloat ? 2e-6 : 1e-12) << "dtype " << dtype;
  }
}

TEST(warp_texture, TranslationShiftsTheImage) {
  const at::Tensor tex = smooth_texture(32, 32, 0);
  const GridMesh m = grid_mesh(5, 5, -1, -1, 33, 33);
  const at::Tensor moved = (m.vertices + at::tensor({3.0, -2.0}, at::kDouble)).unsqueeze(0);
  const at::Tensor out = raster::warp_texture(tex, m.vertices, m.faces, moved, size_options(32, 32))[0];
  // out(x, y) = tex(x − 3, y + 2) where both lie inside.
  const double err = (out.slice(0, 0, 30).slice(1, 3, 32) - tex.slice(0, 2, 32).slice(1, 0, 29)).abs().max().item<double>();
  EXPECT_LT(err, 1e-12);
  // What came from outside the texture is transparent.
  EXPECT_EQ(out.slice(1, 0, 2).abs().max().item<double>(), 0.0);
}

TEST(warp_texture, TextureScaleTwoGivesTheBoxAverage) {
  // A texture at 2× the canvas sampled at output pixel centres falls between four texels.
  const at::Tensor tex = smooth_texture(40, 24, 0);
  const GridMesh m = grid_mesh(4, 4, -1, -1, 21, 13);
  raster::WarpTextureOptions o = size_options(20, 12);
  o.texture_scale = 2;
  const at::Tensor out = raster::warp_texture(tex, m.vertices, m.faces, m.vertices.unsqueeze(0), o)[0];
  const at::Tensor box = tex.reshape({12, 2, 20, 2, 4}).mean({1, 3});
  EXPECT_LT((out - box).abs().max().item<double>(), 1e-12);
  // output_scale 2 with the same texture: the texture itself.
  o.output_scale = 2;
  o.width = 40;
  o.height = 24;
  const at::Tensor full = raster::warp_texture(tex, m.vertices, m.faces, m.vertices.unsqueeze(0), o)[0];
  EXPECT_LT((full - tex).abs().max().item<double>(), 1e-12);
}

TEST(warp_texture, CoverageIsWatertightOnSharedEdges) {
  // Vertices on pixel centres, then a jittered (still valid) deformation: every pixel centre inside
  // the convex outer boundary is covered exactly once (alpha 1 of an opaque texture, never 0).
  // The texture reaches 8 texels past the mesh on every side, so every sample is opaque.
  const at::Tensor tex = at::ones({80, 80, 4}, at::kDouble);
  raster::WarpTextureOptions o = size_options(66, 66);
  o.texture_offset_x = o.texture_offset_y = 8;
  GridMesh m = grid_mesh(9, 9, 0.5, 0.5, 64.5, 64.5);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-2.5, 2.5);
  at::Tensor def = m.vertices.clone();
  auto a = def.accessor<double, 2>();
  for (int64_t i = 0; i < def.size(0); ++i) {
    const int ix = static_cast<int>(i % 9), iy = static_cast<int>(i / 9);
    if (ix > 0 && ix < 8) a[i][0] += std::round(jitter(rng));  // stays on pixel centres: exact ties
    if (iy > 0 && iy < 8) a[i][1] += jitter(rng);
  }
  for (const at::Tensor& v : {m.vertices, def}) {
    const at::Tensor out = raster::warp_texture(tex, m.vertices, m.faces, v.unsqueeze(0), o)[0];
    const at::Tensor alpha = out.select(2, 3);
    // Pixels with centres in [0.5, 64.5]²: 0..64 inclusive, including the shared-edge ties.
    const at::Tensor inner = alpha.slice(0, 1, 64).slice(1, 1, 64);
    EXPECT_GT(inner.min().item<double>(), 1.0 - 1e-12);
    EXPECT_LT(alpha.max().item<double>(), 1.0 + 1e-12);
    // Outside the outer boundary: nothing.
    EXPECT_EQ(alpha.slice(0, 65, 66).max().item<double>(), 0.0);
    EXPECT_EQ(alpha.slice(1, 65, 66).max().item<double>(), 0.0);
  }
}

TEST(warp_texture, FoldOverTakesTheLowestTriangleAndFlippedTrianglesStillRender) {
  // Two copies of one triangle: the lower index wins. Then a mirrored (negative area) triangle.
  at::Tensor tex = at::zeros({2, 2, 4}, at::kDouble);
  tex[0][0] = at::tensor({1.0, 0.0, 0.0, 1.0}, at::kDouble);
  tex[0][1] = at::tensor({0.0, 1.0, 0.0, 1.0}, at::kDouble);
  tex[1][0] = at::tensor({0.0, 0.0, 1.0, 1.0}, at::kDouble);
  tex[1][1] = at::tensor({1.0, 1.0, 1.0, 1.0}, at::kDouble);
  const at::Tensor rest = at::tensor({0.0, 0.0, 2.0, 0.0, 0.0, 2.0, 2.0, 2.0}, at::kDouble).reshape({4, 2});
  const at::Tensor faces = at::tensor(std::vector<int64_t>{0, 1, 2, 3, 2, 1}, at::kLong).reshape({2, 3});
  raster::WarpTextureOptions o = size_options(8, 8);
  o.texture_scale = 0.25;  // 8 canvas px span the 2 texels
  // Frame 0: rest (upper-left triangle red-ish); frame 1: the second triangle moved onto the first.
  const at::Tensor f1 = at::tensor({0.0, 0.0, 8.0, 0.0, 0.0, 8.0, 0.0, 0.0}, at::kDouble).reshape({4, 2}) ;
  const at::Tensor frames = at::stack({rest * 4, f1});
  const at::Tensor out = raster::warp_texture(tex, rest * 4, faces, frames, o);
  EXPECT_LT((out[0] - out[1]).select(0, 1).select(0, 1).abs().max().item<double>(), 1e-12);  // pixel (1, 1): triangle 0
  // Mirror the mesh horizontally: every triangle flips orientation, the image mirrors.
  const at::Tensor mirrored = (rest * 4) * at::tensor({-1.0, 1.0}, at::kDouble) + at::tensor({8.0, 0.0}, at::kDouble);
  const at::Tensor m = raster::warp_texture(tex, rest * 4, faces, mirrored.unsqueeze(0), o)[0];
  EXPECT_LT((m - out[0].flip({1})).abs().max().item<double>(), 1e-12);
}

// L = Σ w · warp(vertices) against central differences, double; the texture's transparent border
// lies inside the mesh so no pixel near the mesh boundary carries colour.
TEST(warp_texture, VertexGradientMatchesCentralDifferences) {
  const at::Tensor tex = smooth_texture(24, 20, 3);
  const GridMesh m = grid_mesh(5, 4, -1.2, -0.9, 25.3, 21.1);
  raster::WarpTextureOptions o = size_options(30, 26);
  o.output_scale = 1.25;
  o.texture_scale = 1.1;
  o.texture_offset_x = 0.4;
  o.texture_offset_y = -0.3;
  at::manual_seed(11);
  const at::Tensor base = (m.vertices + 0.8 * at::randn(m.vertices.sizes(), at::kDouble)).unsqueeze(0).repeat({2, 1, 1});
  base[1] += 0.5 * at::randn(m.vertices.sizes(), at::kDouble);
  const at::Tensor w = at::rand({2, 26, 30, 4}, at::kDouble);
  at::Tensor v = base.clone().requires_grad_(true);
  const at::Tensor loss = (raster::warp_texture(tex, m.vertices, m.faces, v, o) * w).sum();
  const at::Tensor grad = torch::autograd::grad({loss}, {v})[0];
  auto f = [&](const at::Tensor& x) { return (raster::warp_texture(tex, m.vertices, m.faces, x, o) * w).sum().item<double>(); };
  const double h = 1e-6;
  double max_err = 0, max_grad = 0;
  at::Tensor x = base.clone();
  auto xa = x.accessor<double, 3>();
  auto ga = grad.accessor<double, 3>();
  for (int64_t fr = 0; fr < 2; ++fr)
    for (int64_t i = 0; i < x.size(1); ++i)
      for (int c = 0; c < 2; ++c) {
        const double keep = xa[fr][i][c];
        xa[fr][i][c] = keep + h;
        const double up = f(x);
        xa[fr][i][c] = keep - h;
        const double dn = f(x);
        xa[fr][i][c] = keep;
        const double fd = (up - dn) / (2 * h);
        max_err = std::max(max_err, std::abs(fd - ga[fr][i][c]));
        max_grad = std::max(max_grad, std::abs(ga[fr][i][c]));
      }
  EXPECT_GT(max_grad, 1.0);
  EXPECT_LT(max_err, 1e-5 * max_grad) << "max |grad| " << max_grad;
}

TEST(warp_texture, TextureGradientIsTheAdjointOfTheSampling) {
  // The warp is linear in the texture: <w, warp(T)> = <warp*(w), T> exactly.
  const at::Tensor tex = smooth_texture(16, 12, 2);
  const GridMesh m = grid_mesh(4, 4, -1, -1, 17, 13);
  at::manual_seed(2);
  const at::Tensor v = (m.vertices + 0.6 * at::randn(m.vertices.sizes(), at::kDouble)).unsqueeze(0).repeat({3, 1, 1});
  const at::Tensor w = at::rand({3, 12, 16, 4}, at::kDouble);
  at::Tensor t = tex.clone().requires_grad_(true);
  const at::Tensor loss = (raster::warp_texture(t, m.vertices, m.faces, v, size_options(16, 12)) * w).sum();
  const at::Tensor g = torch::autograd::grad({loss}, {t})[0];
  EXPECT_NEAR((g * tex).sum().item<double>(), loss.item<double>(), 1e-10);
  // And with a random other texture (linearity).
  const at::Tensor other = at::rand(tex.sizes(), at::kDouble);
  const double lo = (raster::warp_texture(other, m.vertices, m.faces, v, size_options(16, 12)) * w).sum().item<double>();
  EXPECT_NEAR((g * other).sum().item<double>(), lo, 1e-10);
}

TEST(warp_texture, BatchOfFramesEqualsFramesOneByOne) {
  // Frames are independent: a batch of 3 (bands of different frames run on different threads)
  // gives the single-frame images and gradients exactly.
  const at::Tensor tex = smooth_texture(40, 36, 2);
  const GridMesh m = grid_mesh(6, 6, -1, -1, 41, 37);
  at::manual_seed(8);
  const at::Tensor v = m.vertices.unsqueeze(0) + 1.5 * at::randn({3, m.vertices.size(0), 2}, at::kDouble);
  const at::Tensor w = at::rand({3, 36, 40, 4}, at::kDouble);
  at::Tensor vb = v.clone().requires_grad_(true);
  const at::Tensor batch = raster::warp_texture(tex, m.vertices, m.faces, vb, size_options(40, 36));
  const at::Tensor gb = torch::autograd::grad({(batch * w).sum()}, {vb})[0];
  for (int64_t f = 0; f < 3; ++f) {
    at::Tensor vf = v.narrow(0, f, 1).clone().requires_grad_(true);
    const at::Tensor one = raster::warp_texture(tex, m.vertices, m.faces, vf, size_options(40, 36));
    const at::Tensor gf = torch::autograd::grad({(one * w.narrow(0, f, 1)).sum()}, {vf})[0];
    EXPECT_TRUE(at::equal(one[0], batch[f])) << f;
    EXPECT_TRUE(at::equal(gf[0], gb[f])) << f;
  }
}

TEST(warp_texture, FloatAndDoubleAgree) {
  const GridMesh m = grid_mesh(6, 6, -1, -1, 33, 33);
  at::manual_seed(4);
  const at::Tensor v = (m.vertices + at::randn(m.vertices.sizes(), at::kDouble)).unsqueeze(0);
  const at::Tensor a = raster::warp_texture(smooth_texture(32, 32, 2), m.vertices, m.faces, v, size_options(32, 32));
  const at::Tensor b = raster::warp_texture(smooth_texture(32, 32, 2, at::kFloat), m.vertices, m.faces, v.to(at::kFloat),
                                            size_options(32, 32));
  // Pixel centres exactly on an edge may go to different triangles in float; the image is continuous there.
  EXPECT_LT((a - b.to(at::kDouble)).abs().max().item<double>(), 1e-4);
}

TEST(warp_texture, BadInputsAreUsageErrors) {
  const GridMesh m = grid_mesh(3, 3, 0, 0, 8, 8);
  const at::Tensor tex = at::zeros({8, 8, 4}, at::kDouble);
  const at::Tensor v = m.vertices.unsqueeze(0);
  auto expect_usage = [](auto&& fn) {
    try {
      fn();
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Usage) << e.what();
    }
  };
  expect_usage([&] { raster::warp_texture(tex, m.vertices, m.faces, v, size_options(0, 8)); });
  expect_usage([&] { raster::warp_texture(tex.to(at::kFloat), m.vertices, m.faces, v, size_options(8, 8)); });
  expect_usage([&] { raster::warp_texture(tex.slice(2, 0, 3), m.vertices, m.faces, v, size_options(8, 8)); });
  expect_usage([&] { raster::warp_texture(tex, m.vertices, m.faces.to(at::kInt), v, size_options(8, 8)); });
  expect_usage([&] { raster::warp_texture(tex, m.vertices, m.faces + 100, v, size_options(8, 8)); });
  expect_usage([&] { raster::warp_texture(tex, m.vertices, m.faces, m.vertices, size_options(8, 8)); });
  expect_usage([&] { raster::warp_texture(tex, m.vertices.slice(0, 0, 4), m.faces, v, size_options(8, 8)); });
}

TEST(texture_from_straight_rgba8, PremultipliesAndInvertsToStraight) {
  at::Tensor px = at::tensor({255, 0, 128, 255, 200, 100, 50, 128, 10, 20, 30, 0}, at::kByte).reshape({1, 3, 4});
  const at::Tensor t = raster::texture_from_straight_rgba8(px, at::kDouble);
  EXPECT_NEAR(t[0][1][0].item<double>(), 200.0 / 255 * 128.0 / 255, 1e-12);
  EXPECT_EQ(t[0][2].abs().sum().item<double>(), 0.0);
  EXPECT_TRUE(at::equal(raster::to_straight_rgba8(t.to(at::kFloat)).slice(1, 0, 2), px.slice(1, 0, 2)));
}

}  // namespace
