// Internal: the linear systems of the two-step ARAP and of LBS's harmonic weights, checked and
// assembled on plain arrays (float64). Shared by the LibTorch solvers (arap_precompute,
// lbs_precompute: dense factorisations, differentiable, any device) and the Eigen playback solvers
// (deform_cpu.h: sparse factorisations, CPU), so both solve exactly the same equations.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh_topology.h"

namespace aniclipart::deform {

/// One entry of a sparse matrix; entries at the same (row, col) add up, in list order.
struct MatrixEntry {
  int64_t row = 0, col = 0;
  double value = 0;
};

/// arap.h's system for one mesh and handle set.
struct ArapSystem {
  MeshTopology topo;
  int64_t num_vertices = 0, num_handles = 0;
  double weight = 0;
  std::vector<int64_t> edges;       ///< #E by 2 (i < j), topo.edges' order
  std::vector<int64_t> neighbours;  ///< #E by 4 (i, j, l, r), a missing r stored as i
  std::vector<double> edge_fit;     ///< #E by 2 by 8 similarity-fit rows (ARAPData::edge_fit)
  std::vector<double> edge_rest;    ///< #E by 2 rest edge vectors
  /// Step 1: A1 [(2E + 2K) by 2V] (unknowns interleaved x0, y0, x1, …); its right-hand side is
  /// [0; w I] acting on the interleaved targets (row 2E + 2c + xy, column 2c + xy, value w).
  std::vector<MatrixEntry> step1;
  /// Step 2: A2ᵀA2 [V by V], the edge graph Laplacian + w² at the handles' diagonal.
  std::vector<MatrixEntry> step2;
};

/// Checks and assembles the ARAP system (arap_precompute's contract and error messages).
///  rest: #V by 2 (V >= 3), faces: #F by 3, handles: #K >= 2 distinct, at least 2 per connected
///  component; weight > 0. Throws aniclipart::Error(Usage) naming the problem.
ArapSystem arap_system(const double* rest, int64_t num_vertices, const int64_t* faces, int64_t num_faces,
                       const int64_t* handles, int64_t num_handles, double weight);

/// lbs.h's harmonic-weight system: the clamped cotangent Laplacian L [V by V] (positive
/// semi-definite form) and, per vertex, its handle index (−1 for a free vertex).
struct HarmonicSystem {
  int64_t num_vertices = 0, num_handles = 0;
  std::vector<MatrixEntry> laplacian;
  std::vector<int64_t> handle_of_vertex;
};

/// Checks and assembles the LBS system (lbs_precompute's contract and error messages): handles
/// #K >= 1 distinct, at least one per connected component, no zero-area face.
HarmonicSystem harmonic_system(const double* rest, int64_t num_vertices, const int64_t* faces, int64_t num_faces,
                               const int64_t* handles, int64_t num_handles);

}  // namespace aniclipart::deform
