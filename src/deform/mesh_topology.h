// Internal: undirected edges of a triangle mesh with their opposite vertices, and connected
// components. Shared by ARAP (edge neighbourhoods) and LBS (Laplacian). Plain C++.
#pragma once

#include <cstdint>
#include <vector>

namespace aniclipart::deform {

struct MeshEdge {
  int64_t i = 0, j = 0;  ///< i < j
  int64_t l = -1, r = -1;  ///< third vertex of the first / second face containing the edge (face order), −1 if none
};

struct MeshTopology {
  std::vector<MeshEdge> edges;  ///< unique, sorted by (i, j)
  std::vector<int> component;   ///< #V component id per vertex
  int num_components = 0;
};

/// faces: #F by 3 vertex indices, row-major. Throws Error(Usage) on out-of-range or repeated
/// indices in a face, or on a vertex in [0, num_vertices) that no face uses.
MeshTopology mesh_topology(const int64_t* faces, int64_t num_faces, int64_t num_vertices);

}  // namespace aniclipart::deform
