// Rigging, ARAP and the rig's deformation for Python.
#include <ATen/ATen.h>

#include "aniclipart/anim/deformer.h"
#include "aniclipart/anim/rigged.h"
#include "aniclipart/core/error.h"
#include "aniclipart/deform/arap.h"
#include "aniclipart/deform/warp_scene.h"
#include "aniclipart/rig/rig_input.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/svg/write_svg.h"
#include "bindings.h"

namespace aniclipart::python {

namespace {

at::Tensor points_tensor(const std::vector<svg::Vec2>& pts) {
  at::Tensor t = at::empty({static_cast<int64_t>(pts.size()), 2}, at::kDouble);
  auto a = t.accessor<double, 2>();
  for (size_t i = 0; i < pts.size(); ++i) a[i][0] = pts[i].x, a[i][1] = pts[i].y;
  return t;
}

// The rig as Python data: tensors for geometry, lists for structure, and the rig.json text.
py::dict rig_dict(const rig::Rig& r, const std::string& rig_json) {
  py::dict d;
  d["rig_json"] = rig_json;
  d["keypoints"] = points_tensor(r.keypoints);
  py::list bones;
  for (const auto& b : r.bones) bones.append(py::make_tuple(b[0], b[1]));
  d["bones"] = bones;
  d["names"] = r.keypoint_names;
  d["template"] = r.rig_template;
  d["kind"] = rig::is_bitmap_rig(r) ? "png" : "svg";
  d["warnings"] = r.warnings;
  d["notes"] = r.notes;
  py::list layers;
  for (const auto& l : r.layers) {
    py::dict ld;
    ld["name"] = l.name;
    ld["paths"] = l.paths;
    ld["keypoint_indices"] = l.keypoint_indices;
    ld["keypoint_vertices"] = l.keypoint_vertices;
    ld["vertices"] = points_tensor(l.mesh.vertices);
    at::Tensor f = at::empty({static_cast<int64_t>(l.mesh.triangles.size()), 3}, at::kLong);
    auto fa = f.accessor<int64_t, 2>();
    for (size_t i = 0; i < l.mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) fa[i][k] = l.mesh.triangles[i][k];
    ld["faces"] = f;
    layers.append(ld);
  }
  d["layers"] = layers;
  return d;
}

rig::RigInputOptions rig_options(const std::string& rig_template, double max_area, double min_angle, double rho,
                                 double canvas, bool subdivide) {
  rig::RigInputOptions o;
  o.rig_template = rig::rig_template_from_name(rig_template);
  o.max_area = max_area, o.min_angle = min_angle, o.rho = rho, o.canvas = canvas, o.subdivide = subdivide;
  return o;
}

// A rig's deformer, built once (ARAP factorised or LBS weights), then applied to keypoint batches.
struct PyDeformer {
  anim::RiggedClipart rigged;
  anim::Deformer deformer;
};

}  // namespace

void bind_rig_and_deform(py::module_& m) {
  m.def("rig_file", [](const std::string& path, const std::string& rig_template, double max_area, double min_angle,
                       double rho, double canvas, bool subdivide, const std::string& keypoints,
                       const std::string& skeleton, const std::string& layers) {
    rig::RigInputOptions o = rig_options(rig_template, max_area, min_angle, rho, canvas, subdivide);
    o.keypoints = keypoints, o.skeleton = skeleton, o.layers = layers;
    py::gil_scoped_release release;
    const rig::RiggedInput in = rig::rig_input_file(path, o);
    const std::string text = rig::rig_to_json(in.rig, in.scene_svg);
    py::gil_scoped_acquire acquire;
    return rig_dict(in.rig, text);
  }, py::arg("path"), py::arg("template") = "auto", py::arg("max_area") = 30.0, py::arg("min_angle") = 20.0,
     py::arg("rho") = 0.75, py::arg("canvas") = 256.0, py::arg("subdivide") = true, py::arg("keypoints") = "",
     py::arg("skeleton") = "", py::arg("layers") = "",
     "Rigs an SVG or PNG file as `aniclipart rig` does; returns the rig as a dict (see aniclipart.Rig).");
  m.def("rig_scene", [](const svg::Scene& scene, const std::string& rig_template, double max_area, double min_angle,
                        double rho, bool subdivide) {
    rig::RigOptions o;
    o.rig_template = rig::rig_template_from_name(rig_template);
    o.max_area = max_area, o.min_angle = min_angle, o.rho = rho, o.subdivide = subdivide;
    const rig::Rig r = rig::rig_scene(scene, o, nullptr, {}, "scene");
    return rig_dict(r, rig::rig_to_json(r, svg::write_svg(scene)));
  }, py::arg("scene"), py::arg("template") = "auto", py::arg("max_area") = 30.0, py::arg("min_angle") = 20.0,
     py::arg("rho") = 0.75, py::arg("subdivide") = true,
     "Rigs a scene that is already in canvas pixels (e.g. aniclipart.normalize's output).");
  m.def("rig_from_json", [](const std::string& text) {
    const rig::Rig r = rig::rig_from_json(text, "rig.json");
    return rig_dict(r, text);
  }, py::arg("text"), "Parses a rig.json document into the rig dict.");

  py::class_<deform::ARAPData>(m, "ARAPData", "A mesh's ARAP system, factorised (arap_precompute).")
      .def_property_readonly("num_vertices", &deform::ARAPData::num_vertices)
      .def_property_readonly("num_handles", &deform::ARAPData::num_handles);
  m.def("arap_precompute", [](const at::Tensor& v, const at::Tensor& f, const at::Tensor& h, double w) {
    return deform::arap_precompute(v, f, h, w);
  }, py::arg("vertices"), py::arg("faces"), py::arg("handles"), py::arg("weight") = 3000.0,
     "vertices [V, 2], faces [F, 3] int, handles [K] int (mesh vertex per keypoint) → ARAPData (float64, CPU).");
  m.def("arap_solve", [](const deform::ARAPData& d, const at::Tensor& targets) {
    const bool single = targets.dim() == 2;
    const at::Tensor out = deform::arap_solve(d, single ? targets.unsqueeze(0) : targets);
    return single ? out.squeeze(0) : out;
  }, py::arg("data"), py::arg("targets"),
     "targets [F, K, 2] (or [K, 2]) canvas px → deformed vertices [F, V, 2] float64; differentiable w.r.t. targets.");

  py::class_<PyDeformer>(m, "Deformer", "A rig's meshes precomputed for ARAP (or LBS) posing.")
      .def(py::init([](const std::string& rig_json, const std::string& method, double handle_weight) {
        PyDeformer d;
        d.rigged = anim::rigged_from_json(rig_json, "rig.json");
        d.deformer = anim::make_deformer(d.rigged, anim::parse_deform_method(method, "method"), handle_weight, "rig.json");
        return d;
      }), py::arg("rig_json"), py::arg("method") = "arap", py::arg("handle_weight") = 3000.0)
      .def("layers", [](const PyDeformer& d, const at::Tensor& k) { return anim::deform_layers(d.deformer, k); },
           py::arg("keypoints"), "keypoints [Q, K, 2] → per layer deformed vertices [Q, V, 2] float64 (differentiable)")
      .def("scene_points", [](const PyDeformer& d, const at::Tensor& k) { return anim::deform_scene_points(d.deformer, k); },
           py::arg("keypoints"), "keypoints [Q, K, 2] → the clipart's path points [Q, P, 2] float64 (differentiable)")
      .def("scenes", [](const PyDeformer& d, const at::Tensor& k) {
        ANICLIPART_CHECK(!rig::is_bitmap_rig(d.rigged.rig), "a bitmap (PNG) rig has no vector scene to pose");
        at::NoGradGuard g;
        return deform::warp_scene(d.rigged.scene, anim::deform_scene_points(d.deformer, k));
      }, py::arg("keypoints"), "keypoints [Q, K, 2] → Q posed Scenes")
      .def_property_readonly("rest_keypoints", [](const PyDeformer& d) { return anim::rest_keypoints(d.rigged.rig); });
}

}  // namespace aniclipart::python
