// Test meshes: a regular triangulated grid, and the peers' man_dance ARAP reference mesh.
#pragma once

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>

#include <map>
#include <string>

#include "npy.h"
#include "test_paths.h"

namespace aniclipart::test {

struct TestMesh {
  at::Tensor vertices;  // [V, 2] double
  at::Tensor faces;     // [F, 3] long
  at::Tensor handles;   // [K] long
};

// A (nx+1) by (ny+1) grid with spacing h, each cell split into two triangles (alternating
// diagonals), slightly jittered so that no two neighbourhoods are congruent; handles at the given
// grid vertices.
inline TestMesh grid_mesh(int nx, int ny, double h, const std::vector<int64_t>& handles, uint64_t seed = 7) {
  TestMesh m;
  auto gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  m.vertices = at::empty({(nx + 1) * (ny + 1), 2}, at::kDouble);
  auto* v = m.vertices.data_ptr<double>();
  at::Tensor jitter = at::rand({(nx + 1) * (ny + 1), 2}, gen, at::kDouble).sub_(0.5).mul_(0.3 * h);
  auto* jt = jitter.data_ptr<double>();
  for (int y = 0; y <= ny; ++y)
    for (int x = 0; x <= nx; ++x) {
      const int k = y * (nx + 1) + x;
      v[2 * k] = 40 + x * h + jt[2 * k];
      v[2 * k + 1] = 30 + y * h + jt[2 * k + 1];
    }
  std::vector<int64_t> f;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const int64_t a = y * (nx + 1) + x, b = a + 1, c = a + nx + 1, d = c + 1;
      if ((x + y) % 2 == 0) f.insert(f.end(), {a, b, d, a, d, c});
      else f.insert(f.end(), {a, b, c, b, d, c});
    }
  m.faces = at::tensor(f, at::kLong).reshape({-1, 3});
  m.handles = at::tensor(handles, at::kLong);
  return m;
}

// The peers' man_dance ARAP mesh (V=286, F=402, K=13), copied from
// shared/peers/arap/man_dance_arap_ref.npz into tests/deform/data as plain .npy (V is float32 there).
inline TestMesh man_dance_mesh() {
  auto file = [](const std::string& n) {
    return read_npy(std::string(ANICLIPART_SOURCE_DIR) + "/tests/deform/data/man_dance_" + n + ".npy");
  };
  return {file("V").to(at::kDouble), file("F").to(at::kLong), file("handle_idx").to(at::kLong)};
}

}  // namespace aniclipart::test
