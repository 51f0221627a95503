// Barycentric warp: path points bound to mesh triangles follow the deformed mesh (a fixed sparse
// linear map, differentiable w.r.t. the vertices). Canvas pixels.
#pragma once

#include <ATen/core/Tensor.h>

#include <vector>

namespace aniclipart::deform {

/// Where each path point of a scene sits in a (layered) rig: one row per point, in scene order
/// (paths, then contours, then points).
struct PointBinding {
  at::Tensor layer;     ///< #P int64 layer index
  at::Tensor triangle;  ///< #P int64 face index in that layer's mesh
  at::Tensor bary;      ///< #P by 3 barycentric coordinates (b0, b1, b2) w.r.t. the face's corners
};

/// Warps points of one mesh: out[f, p] = Σ_j bary[p, j] · vertices[f, faces[triangle[p], j]].
///  vertices: #Fr by #V by 2 floating; faces: #F by 3 int64; triangle: #P int64 in [0, #F);
///  bary: #P by 3 floating. Returns #Fr by #P by 2 in vertices' dtype, differentiable w.r.t.
///  vertices (gather). Throws aniclipart::Error(Usage) on bad shapes or indices.
at::Tensor warp_points(const at::Tensor& vertices, const at::Tensor& faces, const at::Tensor& triangle,
                       const at::Tensor& bary);

/// Warps every bound point with its own layer's mesh: layer_vertices[l] is #Fr by #V_l by 2 and
/// layer_faces[l] is #F_l by 3. Returns #Fr by #P by 2 in binding (scene) order, differentiable
/// w.r.t. every layer's vertices.
at::Tensor warp_layered(const std::vector<at::Tensor>& layer_vertices, const std::vector<at::Tensor>& layer_faces,
                        const PointBinding& binding);

}  // namespace aniclipart::deform
