// Deformer: layered ARAP / LBS precompute and the keypoints → scene points map.
#include "aniclipart/anim/deformer.h"

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"

namespace aniclipart::anim {
namespace {

at::Tensor points_tensor(const std::vector<svg::Vec2>& pts) {
  std::vector<double> v;
  v.reserve(pts.size() * 2);
  for (const auto& p : pts) v.push_back(p.x), v.push_back(p.y);
  return at::tensor(v, at::kDouble).reshape({static_cast<int64_t>(pts.size()), 2});
}

at::Tensor triangles_tensor(const std::vector<std::array<int, 3>>& tris) {
  std::vector<int64_t> v;
  v.reserve(tris.size() * 3);
  for (const auto& t : tris) v.insert(v.end(), {t[0], t[1], t[2]});
  return at::tensor(v, at::kLong).reshape({static_cast<int64_t>(tris.size()), 3});
}

}  // namespace

at::Tensor rest_keypoints(const rig::Rig& rig) { return points_tensor(rig.keypoints); }

at::Tensor rest_scene_points(const RiggedClipart& rigged) {
  std::vector<svg::Vec2> pts;
  for (const auto& p : rigged.scene.paths)
    for (const auto& c : p.contours) pts.insert(pts.end(), c.points.begin(), c.points.end());
  return points_tensor(pts);
}

Deformer make_deformer(const RiggedClipart& rigged, DeformMethod method, double handle_weight,
                       const std::string& file) {
  if (method == DeformMethod::None) throw usage_error("deformation \"none\" has no mesh to precompute");
  const rig::Rig& r = rigged.rig;
  if (r.layers.empty()) throw input_error(file, "the rig has no layers");
  Deformer d;
  d.method = method;
  d.handle_weight = handle_weight;
  d.num_keypoints = static_cast<int64_t>(r.keypoints.size());
  for (size_t l = 0; l < r.layers.size(); ++l) {
    const rig::RigLayer& layer = r.layers[l];
    const LayerHandles lh = layer_handles(r, l, file);
    const at::Tensor verts = points_tensor(layer.mesh.vertices), faces = triangles_tensor(layer.mesh.triangles);
    const at::Tensor handles = at::tensor(lh.vertices, at::kLong);
    d.keypoint_indices.push_back(at::tensor(lh.keypoints, at::kLong));
    d.faces.push_back(faces);
    try {
      if (method == DeformMethod::Lbs)
        d.lbs.push_back(deform::lbs_precompute(verts, faces, handles));
      else
        d.arap.push_back(deform::arap_precompute(verts, faces, handles, handle_weight));
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::Usage) throw;
      throw input_error(file, str_cat("layer ", l, " (", layer.name, "): ", e.what()));
    }
  }
  std::vector<int64_t> lay, tri;
  std::vector<double> bary;
  lay.reserve(r.bindings.size()), tri.reserve(r.bindings.size()), bary.reserve(3 * r.bindings.size());
  check_bindings(r, file);
  for (const auto& b : r.bindings) {
    lay.push_back(b.layer), tri.push_back(b.triangle);
    bary.insert(bary.end(), b.weights.begin(), b.weights.end());
  }
  d.binding.layer = at::tensor(lay, at::kLong);
  d.binding.triangle = at::tensor(tri, at::kLong);
  d.binding.bary = at::tensor(bary, at::kDouble).reshape({-1, 3});
  d.scene_order = at::tensor(rigged.scene_order, at::kLong);
  return d;
}

Deformer deformer_to(const Deformer& d, c10::Device device) {
  Deformer out = d;
  for (auto& a : out.arap) a = deform::arap_data_to(a, device);
  for (auto& l : out.lbs) l = deform::lbs_data_to(l, device);
  for (auto& k : out.keypoint_indices) k = k.to(device);
  for (auto& f : out.faces) f = f.to(device);
  out.binding.layer = d.binding.layer.to(device);
  out.binding.triangle = d.binding.triangle.to(device);
  out.binding.bary = d.binding.bary.to(device);
  out.scene_order = d.scene_order.to(device);
  return out;
}

std::vector<at::Tensor> deform_layers(const Deformer& d, const at::Tensor& keypoints) {
  ANICLIPART_CHECK(keypoints.defined() && keypoints.dim() == 3 && keypoints.size(1) == d.num_keypoints &&
                       keypoints.size(2) == 2 && at::isFloatingType(keypoints.scalar_type()),
                   "keypoints must be a floating tensor of shape [Q, ", d.num_keypoints, ", 2], got ",
                   keypoints.defined() ? keypoints.sizes() : at::IntArrayRef{});
  const at::Tensor kp = keypoints.to(at::kDouble);
  std::vector<at::Tensor> out;
  const size_t layers = d.faces.size();
  for (size_t l = 0; l < layers; ++l) {
    const at::Tensor targets = kp.index_select(1, d.keypoint_indices[l]);
    out.push_back(d.method == DeformMethod::Lbs ? deform::lbs_solve(d.lbs[l], targets)
                                                : deform::arap_solve(d.arap[l], targets));
  }
  return out;
}

at::Tensor layer_vertices_to_scene_points(const Deformer& d, const std::vector<at::Tensor>& layer_vertices) {
  if (d.scene_order.numel() == 0) {  // a bitmap rig: no bound points
    const int64_t q = layer_vertices.empty() ? 0 : layer_vertices[0].size(0);
    return at::zeros({q, 0, 2}, at::kDouble);
  }
  return deform::warp_layered(layer_vertices, d.faces, d.binding).index_select(1, d.scene_order);
}

at::Tensor deform_scene_points(const Deformer& d, const at::Tensor& keypoints) {
  return layer_vertices_to_scene_points(d, deform_layers(d, keypoints));
}

}  // namespace aniclipart::anim
