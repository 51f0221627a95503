// Scenes (svg::Scene), rendering and the differentiable rasterizer for Python.
#include <ATen/ATen.h>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/warp_scene.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/raster/rasterize.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"
#include "bindings.h"

namespace aniclipart::python {

namespace {

py::dict paint_dict(const svg::Paint& p) {
  py::dict d;
  d["kind"] = p.kind == svg::Paint::Kind::None    ? "none"
              : p.kind == svg::Paint::Kind::Solid ? "solid"
              : p.kind == svg::Paint::Kind::Image ? "picture"
                                                  : "gradient";
  d["color"] = py::make_tuple(p.color.r, p.color.g, p.color.b, p.color.a);
  d["opacity"] = p.opacity;
  if (p.kind == svg::Paint::Kind::Gradient) {
    const svg::Gradient& g = p.gradient;
    const svg::Affine& m = g.to_canvas;
    d["type"] = g.type == svg::Gradient::Type::Linear ? "linear" : "radial";
    auto pt = [](svg::Vec2 v) { return py::make_tuple(v.x, v.y); };
    d["begin"] = pt(m.apply(g.p0));
    d["end"] = pt(m.apply(g.p1));
    d["center"] = pt(m.apply(g.center));
    d["radius"] = py::make_tuple(g.radius * std::hypot(m.a, m.b), g.radius * std::hypot(m.c, m.d));
    py::list offsets, colors;
    for (const auto& s : g.stops) {
      offsets.append(s.offset);
      colors.append(py::make_tuple(s.color.r, s.color.g, s.color.b, s.color.a));
    }
    d["offsets"] = offsets;
    d["stop_colors"] = colors;
  }
  if (p.kind == svg::Paint::Kind::Image && p.image.picture) {
    const svg::Affine& m = p.image.to_canvas;
    d["id"] = p.image.id;
    d["size"] = py::make_tuple(p.image.picture->width, p.image.picture->height);
    d["to_canvas"] = py::make_tuple(m.a, m.b, m.c, m.d, m.e, m.f);
  }
  return d;
}

// A paint from a Python spec: None, {"kind": "solid"}, or a gradient
// {"kind": "linear", "begin": (x, y), "end": (x, y), "offsets": [...], "colors": [(r, g, b, a), ...]} /
// {"kind": "radial", "center": (x, y), "radius": (rx, ry), ...} in canvas pixels. Solid colours and
// opacities come from the colour tensor at render time, so a solid paint is opaque white here.
svg::Paint paint_from(const py::handle& spec) {
  svg::Paint p;
  if (spec.is_none()) return p;
  const py::dict d = py::reinterpret_borrow<py::dict>(spec);
  const std::string kind = py::str(d["kind"]);
  if (kind == "solid") {
    p.kind = svg::Paint::Kind::Solid;
    p.color = {1, 1, 1, 1};
    return p;
  }
  if (kind != "linear" && kind != "radial") throw usage_error("paint kind must be solid, linear or radial, got " + kind);
  p.kind = svg::Paint::Kind::Gradient;
  svg::Gradient& g = p.gradient;
  if (kind == "linear") {
    g.type = svg::Gradient::Type::Linear;
    const auto b = d["begin"].cast<std::vector<double>>(), e = d["end"].cast<std::vector<double>>();
    g.p0 = {b.at(0), b.at(1)}, g.p1 = {e.at(0), e.at(1)};
  } else {
    // DiffVG's radial gradient has a radius per axis: a unit circle scaled into an ellipse.
    g.type = svg::Gradient::Type::Radial;
    const auto c = d["center"].cast<std::vector<double>>(), r = d["radius"].cast<std::vector<double>>();
    g.center = g.focal = {0, 0};
    g.radius = 1;
    g.to_canvas = svg::Affine{r.at(0), 0, 0, r.at(1), c.at(0), c.at(1)};
  }
  const auto offsets = d["offsets"].cast<std::vector<double>>();
  const auto colors = d["colors"].cast<std::vector<std::vector<double>>>();
  if (offsets.empty() || offsets.size() != colors.size()) throw usage_error("a gradient needs as many offsets as stop colours (≥ 1)");
  for (size_t i = 0; i < offsets.size(); ++i) {
    const auto& c = colors[i];
    if (c.size() != 4) throw usage_error("gradient stop colours must be RGBA");
    g.stops.push_back({offsets[i], svg::Rgba{float(c[0]), float(c[1]), float(c[2]), float(c[3])}});
  }
  return p;
}

// A scene from path specs (the pydiffvg shapes, converted to cubic contours by the Python side):
// [{"contours": [(point_count, closed), …], "fill": paint, "stroke": paint, "stroke_width": w,
//   "fill_rule": "nonzero"|"evenodd", "id": ""}, …]. Point positions come from the points tensor at
// render time; here every point is (0, 0).
svg::Scene scene_from_specs(double width, double height, const py::list& specs) {
  svg::Scene s;
  s.width = width, s.height = height;
  for (const auto& item : specs) {
    const py::dict d = py::reinterpret_borrow<py::dict>(item);
    svg::Path p;
    p.element = "path";
    if (d.contains("id")) p.id = py::str(d["id"]);
    for (const auto& c : d["contours"]) {
      const auto t = c.cast<std::pair<int64_t, bool>>();
      if (t.first < 1 || (t.first - 1) % 3 != 0) throw usage_error("a cubic contour has 1 + 3n points");
      svg::Contour contour;
      contour.points.assign(static_cast<size_t>(t.first), svg::Vec2{0, 0});
      contour.closed = t.second;
      p.contours.push_back(std::move(contour));
    }
    p.fill = paint_from(d.contains("fill") ? py::object(d["fill"]) : py::object(py::none()));
    p.stroke = paint_from(d.contains("stroke") ? py::object(d["stroke"]) : py::object(py::none()));
    p.stroke_style.width = d.contains("stroke_width") ? d["stroke_width"].cast<double>() : 1.0;
    p.fill_rule = d.contains("fill_rule") && py::str(d["fill_rule"]).cast<std::string>() == "evenodd"
                      ? svg::FillRule::EvenOdd
                      : svg::FillRule::NonZero;
    if (d.contains("join")) {
      const std::string j = py::str(d["join"]);
      p.stroke_style.join = j == "round" ? svg::LineJoin::Round : j == "bevel" ? svg::LineJoin::Bevel : svg::LineJoin::Miter;
    }
    if (d.contains("cap")) {
      const std::string c = py::str(d["cap"]);
      p.stroke_style.cap = c == "round" ? svg::LineCap::Round : c == "square" ? svg::LineCap::Square : svg::LineCap::Butt;
    }
    s.paths.push_back(std::move(p));
  }
  return s;
}

at::ScalarType float_dtype(const std::string& name) {
  if (name == "float32") return at::kFloat;
  if (name == "float64") return at::kDouble;
  throw usage_error("dtype must be \"float32\" or \"float64\", got \"" + name + "\"");
}

// The rasterizer's layout of a scene at an output size, with the view that maps canvas to output pixels.
struct Layout {
  raster::RasterLayout layout;
  svg::Affine view;
};

}  // namespace

void bind_scene_and_raster(py::module_& m) {
  py::class_<svg::Scene>(m, "Scene", "A clipart: cubic Bézier paths with their paints, in paint order, canvas pixels.")
      .def(py::init<>())
      .def_readwrite("width", &svg::Scene::width, "canvas width, px")
      .def_readwrite("height", &svg::Scene::height, "canvas height, px")
      .def_property_readonly("num_paths", [](const svg::Scene& s) { return s.paths.size(); })
      .def_readonly("warnings", &svg::Scene::warnings, "one line per unsupported SVG feature met")
      .def("point_count", [](const svg::Scene& s) {
        size_t n = 0;
        for (const auto& p : s.paths) n += p.point_count();
        return n;
      }, "number of Bézier points (paths, contours, points)")
      .def("points", [](const svg::Scene& s) { return raster::scene_points(s, svg::Affine{}, at::kDouble); },
           "all path points, [N, 2] float64 canvas px, in path, contour, point order")
      .def("with_points", [](const svg::Scene& s, const at::Tensor& points) {
        ANICLIPART_CHECK(points.dim() == 2 && points.size(1) == 2, "points must be [N, 2], got ", points.sizes());
        return deform::warp_scene(s, points.detach().to(at::kDouble).unsqueeze(0)).at(0);
      }, py::arg("points"), "a copy whose path points are `points` ([N, 2], canvas px; gradients move along)")
      .def("paths", [](const svg::Scene& s) {
        py::list out;
        for (const auto& p : s.paths) {
          py::dict d;
          d["id"] = p.id;
          d["element"] = p.element;
          d["fill"] = paint_dict(p.fill);
          d["stroke"] = paint_dict(p.stroke);
          d["stroke_width"] = p.stroke_style.width;
          d["fill_rule"] = p.fill_rule == svg::FillRule::EvenOdd ? "evenodd" : "nonzero";
          d["opacity"] = p.opacity;
          py::list contours;
          for (const auto& c : p.contours) contours.append(py::make_tuple(c.points.size(), c.closed));
          d["contours"] = contours;
          out.append(d);
        }
        return out;
      }, "per path: id, element, fill, stroke, stroke_width, fill_rule, opacity, contours [(point count, closed)]")
      .def("__repr__", [](const svg::Scene& s) {
        return "<aniclipart.Scene " + std::to_string(s.width) + "x" + std::to_string(s.height) + ", " +
               std::to_string(s.paths.size()) + " paths>";
      });

  m.def("read_svg", [](const std::string& source) {
    const bool text = source.find('<') != std::string::npos;
    return text ? svg::read_svg_string(source, "<string>") : svg::read_svg_file(source);
  }, py::arg("source"), "Reads an SVG file (a path) or SVG text (anything containing '<') into a Scene.");
  m.def("normalize", [](const svg::Scene& s, double canvas, double max_segment, double min_point_distance) {
    svg::NormalizeOptions o;
    o.canvas_size = canvas;
    o.max_segment_length = max_segment;
    o.min_point_distance = min_point_distance;
    return svg::normalize(s, o);
  }, py::arg("scene"), py::arg("canvas") = 256.0, py::arg("max_segment") = 5.0, py::arg("min_point_distance") = 0.2,
     "AniClipart's preprocessing: scale into a canvas × canvas square (centred), split segments longer than "
     "max_segment px, drop near-duplicate points.");
  m.def("write_svg", [](const svg::Scene& s) { return svg::write_svg(s); }, py::arg("scene"), "The scene as SVG text.");
  m.def("scene_from_specs", &scene_from_specs, py::arg("width"), py::arg("height"), py::arg("paths"),
        "A scene from path specs (used by aniclipart.pydiffvg): see the package documentation.");
  m.def("render", [](const svg::Scene& s, int width, int height, py::object background) {
    raster::RenderOptions o = raster::fit_options(s, width, height);
    if (!background.is_none()) {
      const auto c = background.cast<std::vector<double>>();
      ANICLIPART_CHECK(c.size() == 4, "background must be (r, g, b, a) in [0, 1]");
      o.background = {float(c[0]), float(c[1]), float(c[2]), float(c[3])};
    }
    return raster::render_scene(s, o);
  }, py::arg("scene"), py::arg("width") = 0, py::arg("height") = 0, py::arg("background") = py::none(),
     "Renders the scene: [H, W, 4] float32 premultiplied RGBA in [0, 1]. width/height 0: the scene's own size "
     "(one given: the other keeps the aspect), as `aniclipart render`.");
  m.def("to_rgba8", [](const at::Tensor& premultiplied) { return raster::to_straight_rgba8(premultiplied); },
        py::arg("image"), "premultiplied [H, W, 4] float → straight RGBA uint8 (what `aniclipart render` writes)");

  py::class_<Layout>(m, "Layout", "The rasterizer's static structure of a scene at an output size.")
      .def(py::init([](const svg::Scene& s, int width, int height, double tolerance) {
        Layout l;
        raster::RenderOptions o = raster::fit_options(s, width, height);
        o.tolerance = tolerance;
        l.view = o.view;
        l.layout = raster::make_layout(s, o);
        return l;
      }), py::arg("scene"), py::arg("width") = 0, py::arg("height") = 0, py::arg("tolerance") = 0.02)
      .def_property_readonly("width", [](const Layout& l) { return l.layout.width; })
      .def_property_readonly("height", [](const Layout& l) { return l.layout.height; })
      .def_property_readonly("point_count", [](const Layout& l) { return l.layout.point_count; })
      .def_property_readonly("layers", [](const Layout& l) {
        py::list out;
        for (const auto& s : l.layout.layers) out.append(py::make_tuple(s.path, s.stroke));
        return out;
      }, "(path index, is_stroke) of each painted layer, in paint order: the rows of the colours tensor")
      .def_property_readonly("view", [](const Layout& l) {
        return py::make_tuple(l.view.a, l.view.b, l.view.c, l.view.d, l.view.e, l.view.f);
      }, "canvas → output pixels, SVG matrix(a, b, c, d, e, f) order")
      .def("points", [](const Layout& l, const svg::Scene& s, const std::string& dtype) {
        return raster::scene_points(s, l.view, float_dtype(dtype));
      }, py::arg("scene"), py::arg("dtype") = "float32", "the scene's points in output pixels, [N, 2]")
      .def("colors", [](const Layout& l, const svg::Scene& s, const std::string& dtype) {
        return raster::layer_colors(s, l.layout, float_dtype(dtype));
      }, py::arg("scene"), py::arg("dtype") = "float32", "each layer's straight RGBA colour, [L, 4]");

  m.def("rasterize", [](const Layout& l, const at::Tensor& points, const at::Tensor& colors) {
    const bool single = points.dim() == 2;
    const at::Tensor out = raster::rasterize(l.layout, single ? points.unsqueeze(0) : points, colors);
    return single ? out.squeeze(0) : out;
  }, py::arg("layout"), py::arg("points"), py::arg("colors"),
     "Differentiable rasterization: points [F, N, 2] (or [N, 2]) output px, colors [L, 4] straight RGBA; both "
     "float32 or both float64, CPU (or CUDA when built with its kernels) → [F, H, W, 4] (or [H, W, 4]) "
     "premultiplied RGBA. Gradients reach points and colors (exact box-filter coverage).");
  m.def("_data_ptr", [](const at::Tensor& t) { return reinterpret_cast<uintptr_t>(t.data_ptr()); }, py::arg("tensor"),
        "the address of a tensor's data as the C++ side sees it (tests: tensors cross without copies)");
  m.def("has_cuda_kernels", &raster::has_cuda_kernels, "whether this build has the rasterizer's CUDA kernels");
  m.def("write_png", [](const std::string& path, const at::Tensor& rgba8) {
    ANICLIPART_CHECK(rgba8.dim() == 3 && rgba8.size(2) == 4 && rgba8.scalar_type() == at::kByte,
                     "write_png needs [H, W, 4] uint8 RGBA, got ", rgba8.sizes(), " ", rgba8.scalar_type());
    const at::Tensor c = rgba8.contiguous().cpu();
    imageio::ImageRgba8 img;
    img.width = static_cast<int>(c.size(1)), img.height = static_cast<int>(c.size(0));
    img.pixels.assign(c.data_ptr<uint8_t>(), c.data_ptr<uint8_t>() + c.numel());
    imageio::write_png(path, img);
  }, py::arg("path"), py::arg("rgba8"), "writes [H, W, 4] uint8 straight RGBA as a PNG file (atomically)");
}

}  // namespace aniclipart::python
