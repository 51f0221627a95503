// Meshes and textures for the textured-mesh warp tests.
#pragma once

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace aniclipart::test {

struct GridMesh {
  at::Tensor vertices;  // [V, 2]
  at::Tensor faces;     // [T, 3] int64
};

// An nx × ny vertex grid over [x0, x1] × [y0, y1], two triangles per cell, positive orientation on
// the raw numbers (as the rig's meshes are).
inline GridMesh grid_mesh(int nx, int ny, double x0, double y0, double x1, double y1, at::ScalarType dtype = at::kDouble) {
  std::vector<double> v;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) v.push_back(x0 + (x1 - x0) * i / (nx - 1)), v.push_back(y0 + (y1 - y0) * j / (ny - 1));
  std::vector<int64_t> f;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int64_t a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
      f.insert(f.end(), {a, b, c, a, c, d});
    }
  return {at::tensor(v, at::kDouble).reshape({-1, 2}).to(dtype), at::tensor(f, at::kLong).reshape({-1, 3})};
}

// A smooth premultiplied texture with an alpha that falls to 0 `border` texels from the edge.
inline at::Tensor smooth_texture(int w, int h, int border, at::ScalarType dtype = at::kDouble) {
  at::Tensor t = at::zeros({h, w, 4}, at::kDouble);
  auto a = t.accessor<double, 3>();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = std::min(x, w - 1 - x) - border + 1, dy = std::min(y, h - 1 - y) - border + 1;
      const double alpha = std::clamp(std::min(dx, dy) / 3.0, 0.0, 1.0);
      const double r = 0.5 + 0.4 * std::sin(0.37 * x + 0.11 * y), g = 0.5 + 0.4 * std::cos(0.23 * y - 0.05 * x),
                   b = 0.5 + 0.3 * std::sin(0.17 * (x + y));
      a[y][x][0] = r * alpha, a[y][x][1] = g * alpha, a[y][x][2] = b * alpha, a[y][x][3] = alpha;
    }
  return t.to(dtype);
}

}  // namespace aniclipart::test
