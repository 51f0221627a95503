"""A drop-in replacement for DiffVG's `pydiffvg`, on aniclipart's exact differentiable rasterizer.

No DiffVG build: `import aniclipart.pydiffvg as pydiffvg` (or `import pydiffvg` after installing the
top-level shim, see the README) and the usual calls work unchanged:

    shapes, groups = [pydiffvg.Path(num_control_points, points, is_closed=True)], [pydiffvg.ShapeGroup(...)]
    args = pydiffvg.RenderFunction.serialize_scene(w, h, shapes, groups)
    img = pydiffvg.RenderFunction.apply(w, h, 2, 2, 0, None, *args)   # [H, W, 4], straight RGBA

DiffVG's conventions are kept: `num_control_points` per segment (0 line, 1 quadratic, 2 cubic), a closed
path does not repeat its first point, `stroke_width` is the half-width (svg_to_scene halves SVG widths,
save_svg doubles them back), colours are straight RGBA tensors, the output is straight (not premultiplied)
RGBA of float32, a render size other than the canvas size scales the scene.

Differences, by design: coverage is exact (an exact box filter of radius 0.5), so the sample counts and the
seed are accepted and change nothing; gradients reach the shapes' points (and circle centres and radii,
rect corners, through the shape-to-canvas matrix) and the fill and stroke colours exactly; stroke widths and
gradient parameters (stops, offsets, end points) get theirs from central differences of exact renders (two
renders per scalar, only for the tensors that require grad). Not supported, with a clear error: the SDF output,
prefiltering, eval_positions, filters other than the box of radius 0.5, per-point stroke widths.
"""
import math
import time
import warnings
from enum import IntEnum

import torch

from . import _aniclipart as _ext

__all__ = ["Path", "Polygon", "Circle", "Ellipse", "Rect", "ShapeGroup", "LinearGradient", "RadialGradient",
           "PixelFilter", "FilterType", "OutputType", "RenderFunction", "svg_to_scene", "save_svg", "imwrite",
           "set_use_gpu", "get_use_gpu", "set_device", "get_device", "set_print_timing"]

# ---------------------------------------------------------------------------------------------- devices
_use_gpu = False
_device = torch.device("cpu")
_print_timing = False


def set_use_gpu(use_gpu):
    """Render on the GPU (needs a build with the rasterizer's CUDA kernels and a visible device)."""
    global _use_gpu, _device
    if use_gpu and not (torch.cuda.is_available() and _ext.has_cuda_kernels()):
        raise RuntimeError("set_use_gpu(True): this aniclipart build has no CUDA rasterizer or no GPU is visible")
    _use_gpu = bool(use_gpu)
    _device = torch.device("cuda") if _use_gpu else torch.device("cpu")


def get_use_gpu():
    return _use_gpu


def set_device(device):
    global _device, _use_gpu
    _device = torch.device(device)
    _use_gpu = _device.type == "cuda"


def get_device():
    return _device


def set_print_timing(print_timing):
    global _print_timing
    _print_timing = bool(print_timing)


# ----------------------------------------------------------------------------------------------- shapes
def _t(x, dtype=torch.float32):
    return x if isinstance(x, torch.Tensor) else torch.tensor(x, dtype=dtype)


class Path:
    """A path of segments: num_control_points[i] ∈ {0, 1, 2} (line, quadratic, cubic). points [N, 2]:
    an open path has 1 + Σ(ncp + 1) points, a closed one Σ(ncp + 1) (the last segment returns to point 0).
    stroke_width: a scalar (the half-width, DiffVG's convention)."""

    def __init__(self, num_control_points, points, is_closed, stroke_width=torch.tensor(1.0), id="",
                 use_distance_approx=False):
        self.num_control_points = _t(num_control_points, torch.int32)
        self.points = points
        self.is_closed = bool(is_closed)
        self.stroke_width = _t(stroke_width)
        self.id = id
        self.use_distance_approx = use_distance_approx
        n = int(self.num_control_points.sum().item()) + self.num_control_points.numel()
        want = n if self.is_closed else n + 1
        if points.dim() != 2 or points.shape[1] != 2 or points.shape[0] != want:
            raise ValueError(f"Path: {self.num_control_points.numel()} segments with these num_control_points need "
                             f"{want} points ({'closed' if self.is_closed else 'open'}), got {tuple(points.shape)}")
        if self.stroke_width.numel() > 1:
            raise ValueError("Path: per-point stroke widths are not supported by aniclipart.pydiffvg "
                             "(give one stroke width per path)")


class Polygon:
    def __init__(self, points, is_closed, stroke_width=torch.tensor(1.0), id=""):
        self.points = points
        self.is_closed = bool(is_closed)
        self.stroke_width = _t(stroke_width)
        self.id = id


class Circle:
    def __init__(self, radius, center, stroke_width=torch.tensor(1.0), id=""):
        self.radius = _t(radius)
        self.center = _t(center)
        self.stroke_width = _t(stroke_width)
        self.id = id


class Ellipse:
    def __init__(self, radius, center, stroke_width=torch.tensor(1.0), id=""):
        self.radius = _t(radius)
        self.center = _t(center)
        self.stroke_width = _t(stroke_width)
        self.id = id


class Rect:
    def __init__(self, p_min, p_max, stroke_width=torch.tensor(1.0), id=""):
        self.p_min = _t(p_min)
        self.p_max = _t(p_max)
        self.stroke_width = _t(stroke_width)
        self.id = id


class LinearGradient:
    def __init__(self, begin=torch.tensor([0.0, 0.0]), end=torch.tensor([0.0, 0.0]), offsets=torch.tensor([0.0]),
                 stop_colors=torch.tensor([0.0, 0.0, 0.0, 0.0])):
        self.begin, self.end, self.offsets, self.stop_colors = _t(begin), _t(end), _t(offsets), _t(stop_colors)


class RadialGradient:
    def __init__(self, center=torch.tensor([0.0, 0.0]), radius=torch.tensor([0.0, 0.0]), offsets=torch.tensor([0.0]),
                 stop_colors=torch.tensor([0.0, 0.0, 0.0, 0.0])):
        self.center, self.radius, self.offsets, self.stop_colors = _t(center), _t(radius), _t(offsets), _t(stop_colors)


class ShapeGroup:
    """Shapes painted together: filled as one (their contours combined with the fill rule), each stroked
    with its own width. Colours: RGBA tensors (straight), or Linear/RadialGradient, or None."""

    def __init__(self, shape_ids, fill_color, use_even_odd_rule=True, stroke_color=None,
                 shape_to_canvas=torch.eye(3), id=""):
        self.shape_ids = _t(shape_ids, torch.int32)
        self.fill_color = fill_color
        self.use_even_odd_rule = use_even_odd_rule
        self.stroke_color = stroke_color
        self.shape_to_canvas = shape_to_canvas
        self.id = id


class FilterType(IntEnum):
    box = 0
    tent = 1
    parabolic = 2
    hann = 3


class OutputType(IntEnum):
    color = 1
    sdf = 2


class PixelFilter:
    def __init__(self, type=FilterType.box, radius=torch.tensor(0.5)):
        self.type = type
        self.radius = _t(radius)


# ------------------------------------------------------------------------------- shapes → cubic contours
_KAPPA = 4.0 * (math.sqrt(2.0) - 1.0) / 3.0  # cubic circle-arc handle length for a quarter circle
_structure_cache = {}


def _elevation_matrix(ncp, closed):
    """M [n_cubic_points, n_points] with cubic = M @ points for a DiffVG path structure."""
    key = (tuple(ncp), closed)
    m = _structure_cache.get(key)
    if m is not None:
        return m
    n_pts = sum(c + 1 for c in ncp) + (0 if closed else 1)
    rows = []

    def unit(i):
        r = [0.0] * n_pts
        r[i % n_pts] = 1.0
        return r

    def mix(a, b, wa, wb):
        return [wa * x + wb * y for x, y in zip(a, b)]

    at = 0
    rows.append(unit(0))
    for c in ncp:
        p0 = unit(at)
        if c == 0:
            p1 = unit(at + 1)
            rows += [mix(p0, p1, 2 / 3, 1 / 3), mix(p0, p1, 1 / 3, 2 / 3), p1]
        elif c == 1:
            q, p1 = unit(at + 1), unit(at + 2)
            rows += [mix(p0, q, 1 / 3, 2 / 3), mix(p1, q, 1 / 3, 2 / 3), p1]
        elif c == 2:
            rows += [unit(at + 1), unit(at + 2), unit(at + 3)]
        else:
            raise ValueError(f"num_control_points must be 0, 1 or 2 per segment, got {c}")
        at += c + 1
    m = torch.tensor(rows, dtype=torch.float32)
    _structure_cache[key] = m
    return m


def _line_path(points, closed):
    """Cubic points of a polyline [N, 2] (closed: back to the first point)."""
    n = points.shape[0]
    return _elevation_matrix([0] * (n if closed else n - 1), closed).to(points) @ points


def _ellipse_cubic(center, rx, ry):
    """A closed 4-arc cubic ellipse (13 points), differentiable in center and radii."""
    k = _KAPPA
    unit = torch.tensor([[1, 0], [1, k], [k, 1], [0, 1], [-k, 1], [-1, k], [-1, 0], [-1, -k], [-k, -1], [0, -1],
                         [k, -1], [1, -k], [1, 0]], dtype=center.dtype)
    return center.reshape(1, 2) + unit * torch.stack([rx.reshape(()), ry.reshape(())]).reshape(1, 2)


def _shape_contour(shape):
    """(cubic points [1 + 3n, 2], closed) of one shape, in shape coordinates."""
    if isinstance(shape, Path):
        ncp = [int(c) for c in shape.num_control_points.tolist()]
        return _elevation_matrix(ncp, shape.is_closed).to(shape.points) @ shape.points, shape.is_closed
    if isinstance(shape, Polygon):
        return _line_path(shape.points, shape.is_closed), shape.is_closed
    if isinstance(shape, Circle):
        r = shape.radius.reshape(())
        return _ellipse_cubic(shape.center.float(), r, r), True
    if isinstance(shape, Ellipse):
        return _ellipse_cubic(shape.center.float(), shape.radius[0], shape.radius[1]), True
    if isinstance(shape, Rect):
        a, b = shape.p_min, shape.p_max
        corners = torch.stack([a, torch.stack([b[0], a[1]]), b, torch.stack([a[0], b[1]])])
        return _line_path(corners, True), True
    raise NotImplementedError(f"aniclipart.pydiffvg: unsupported shape type {type(shape).__name__}")


def _paint(color, scale_x, scale_y):
    """(paint spec for the scene, colour row tensor or None, warn)."""
    if color is None:
        return None, None
    if isinstance(color, LinearGradient):
        b, e = color.begin.detach().tolist(), color.end.detach().tolist()
        spec = {"kind": "linear", "begin": (b[0] * scale_x, b[1] * scale_y), "end": (e[0] * scale_x, e[1] * scale_y),
                "offsets": color.offsets.detach().reshape(-1).tolist(),
                "colors": color.stop_colors.detach().reshape(-1, 4).tolist()}
        return spec, torch.ones(4)
    if isinstance(color, RadialGradient):
        c, r = color.center.detach().tolist(), color.radius.detach().reshape(-1).tolist()
        if len(r) == 1:
            r = [r[0], r[0]]
        spec = {"kind": "radial", "center": (c[0] * scale_x, c[1] * scale_y), "radius": (r[0] * scale_x, r[1] * scale_y),
                "offsets": color.offsets.detach().reshape(-1).tolist(),
                "colors": color.stop_colors.detach().reshape(-1, 4).tolist()}
        return spec, torch.ones(4)
    return {"kind": "solid"}, _t(color).reshape(4)


class _SerializedScene:
    """What serialize_scene returns (one object: RenderFunction.apply accepts it back as *args)."""

    def __init__(self, canvas_width, canvas_height, shapes, shape_groups):
        self.canvas_width, self.canvas_height = canvas_width, canvas_height
        self.shapes, self.shape_groups = shapes, shape_groups


class RenderFunction:
    """DiffVG's renderer interface: serialize_scene(...) then apply(w, h, ns_x, ns_y, seed, bg, *args)."""

    @staticmethod
    def serialize_scene(canvas_width, canvas_height, shapes, shape_groups, filter=PixelFilter(type=FilterType.box,
                        radius=torch.tensor(0.5)), output_type=OutputType.color, use_prefiltering=False,
                        eval_positions=torch.tensor([])):
        if output_type != OutputType.color:
            raise NotImplementedError("aniclipart.pydiffvg renders colour images only (OutputType.sdf is not supported)")
        if use_prefiltering:
            raise NotImplementedError("aniclipart.pydiffvg: use_prefiltering is not supported (coverage is already exact)")
        if eval_positions is not None and eval_positions.numel() > 0:
            raise NotImplementedError("aniclipart.pydiffvg: eval_positions is not supported")
        if filter is not None and (filter.type != FilterType.box or abs(float(filter.radius) - 0.5) > 1e-9):
            raise NotImplementedError("aniclipart.pydiffvg supports only the box pixel filter of radius 0.5 "
                                      "(exact pixel-area coverage)")
        return [_SerializedScene(int(canvas_width), int(canvas_height), list(shapes), list(shape_groups))]

    @staticmethod
    def apply(width, height, num_samples_x, num_samples_y, seed, background_image, *args):
        if len(args) != 1 or not isinstance(args[0], _SerializedScene):
            raise ValueError("RenderFunction.apply: pass the list serialize_scene returned, unpacked (*scene_args)")
        t0 = time.perf_counter()
        s = args[0]
        out = _render(width, height, s, background_image)
        # Stroke widths and gradient parameters are constants of the rasterizer: their gradients come from central
        # differences of exact renders, when they ask for one.
        params = _fd_parameters(s) if torch.is_grad_enabled() else []
        if params:
            def again():
                with torch.no_grad():
                    return _render(width, height, s, background_image)
            out = _FiniteDifferences.apply(out, again, [h for _, h in params], *[p for p, _ in params])
        if _print_timing:
            print(f"aniclipart.pydiffvg: render {width}x{height}: {(time.perf_counter() - t0) * 1000:.2f} ms")
        return out


def _fd_parameters(s):
    """(tensor, step) of every stroke width and gradient parameter that requires grad."""
    out, seen = [], set()

    def add(t, h):
        if isinstance(t, torch.Tensor) and t.requires_grad and id(t) not in seen:
            seen.add(id(t))
            out.append((t, h))

    for g in s.shape_groups:
        for c in (g.fill_color, g.stroke_color):
            if isinstance(c, LinearGradient):
                add(c.begin, 0.05), add(c.end, 0.05)
            if isinstance(c, RadialGradient):
                add(c.center, 0.05), add(c.radius, 0.05)
            if isinstance(c, (LinearGradient, RadialGradient)):
                add(c.offsets, 1e-3), add(c.stop_colors, 1e-3)
        if g.stroke_color is not None:
            for i in g.shape_ids.tolist():
                add(s.shapes[i].stroke_width, 0.02)
    return out


class _FiniteDifferences(torch.autograd.Function):
    """Identity on the image; its backward gives each listed parameter ∂L/∂θ = Σ grad · (I(θ + h) − I(θ − h)) / 2h."""

    @staticmethod
    def forward(ctx, image, render, steps, *params):
        ctx.render, ctx.steps, ctx.params = render, steps, params
        return image.clone()

    @staticmethod
    def backward(ctx, grad):
        grads = []
        for p, h in zip(ctx.params, ctx.steps):
            g = torch.zeros_like(p)
            flat, gflat = p.data.view(-1), g.view(-1)
            for i in range(flat.numel()):
                old = flat[i].item()
                flat[i] = old + h
                plus = ctx.render()
                flat[i] = old - h
                minus = ctx.render()
                flat[i] = old
                gflat[i] = ((plus - minus) * grad).sum() / (2 * h)
            grads.append(g)
        return (grad, None, None, *grads)


def _render(width, height, s, background_image):
    """The straight [H, W, 4] image of a serialized scene (differentiable w.r.t. points and colours)."""
    sx, sy = width / s.canvas_width, height / s.canvas_height
    scale = torch.tensor([sx, sy], dtype=torch.float32)
    specs, points, colors = [], [], []
    for g in s.shape_groups:
        m = g.shape_to_canvas.to(torch.float32) if isinstance(g.shape_to_canvas, torch.Tensor) else torch.eye(3)
        contours = []
        for i in g.shape_ids.tolist():
            shape = s.shapes[i]
            pts, closed = _shape_contour(shape)
            pts = pts.to(torch.float32)
            if not torch.equal(m, torch.eye(3)):
                h = torch.cat([pts, torch.ones(pts.shape[0], 1)], 1) @ m.t()
                pts = h[:, :2] / h[:, 2:3]
            contours.append((pts * scale, closed, shape))
        # DiffVG paints a group's strokes under its fill (only their outer half shows).
        stroke_spec, stroke_row = _paint(g.stroke_color, sx, sy)
        if stroke_spec is not None:
            for pts, closed, shape in contours:
                w = shape.stroke_width
                full = 2.0 * float(w) * math.sqrt(abs(sx * sy))  # DiffVG's width is the half-width
                if full <= 0:
                    continue
                specs.append({"contours": [(pts.shape[0], closed)], "stroke": stroke_spec, "stroke_width": full,
                              "join": "round", "cap": "round", "id": g.id})
                points.append(pts)
                colors.append(stroke_row)
        fill_spec, fill_row = _paint(g.fill_color, sx, sy)
        if fill_spec is not None:
            specs.append({"contours": [(c[0].shape[0], c[1]) for c in contours], "fill": fill_spec,
                          "fill_rule": "evenodd" if g.use_even_odd_rule else "nonzero", "id": g.id})
            points += [c[0] for c in contours]
            colors.append(fill_row)
    device = get_device()
    if specs:
        scene = _ext.scene_from_specs(float(width), float(height), specs)
        layout = _ext.Layout(scene, int(width), int(height))
        pts = torch.cat(points, 0).to(device=device, dtype=torch.float32)
        col = torch.stack([c.to(torch.float32) for c in colors]).to(device)
        img = _ext.rasterize(layout, pts, col)  # [H, W, 4] premultiplied
    else:
        img = torch.zeros(int(height), int(width), 4, device=device)
    if background_image is not None:
        bg = background_image.to(device=device, dtype=torch.float32)
        bgp = torch.cat([bg[..., :3] * bg[..., 3:4], bg[..., 3:4]], -1)
        img = img + bgp * (1 - img[..., 3:4])
    alpha = img[..., 3:4]
    rgb = torch.where(alpha > 1e-6, img[..., :3] / alpha.clamp_min(1e-6), torch.zeros_like(img[..., :3]))
    return torch.cat([rgb, alpha], -1)


# --------------------------------------------------------------------------------------------- SVG files
def _segments_to_path(points, closed, stroke_width):
    """A Path (all cubic segments) from a cubic contour [1 + 3n, 2]."""
    n = (points.shape[0] - 1) // 3
    if closed and n > 0 and (points[0] - points[-1]).abs().max() <= 1e-5:
        pts = points[:-1]
    elif closed:
        # An implicit closing line: make it an explicit cubic back to the start.
        a, b = points[-1], points[0]
        pts = torch.cat([points, (2 * a + b).unsqueeze(0) / 3, (a + 2 * b).unsqueeze(0) / 3], 0)
        n += 1
    else:
        pts = points
    return Path(torch.full((n,), 2, dtype=torch.int32), pts.contiguous(), closed, stroke_width=stroke_width)


def _user_units(filename, scene):
    """(scale, offset, canvas w, canvas h) from our pixel coordinates to DiffVG's: the viewBox's user units with
    its origin ignored and its size (truncated) as the canvas; without a viewBox the coordinates stay (user units
    are pixels) and the canvas is width/height with their units stripped (DiffVG reads "170pt" as 170)."""
    import re
    with open(filename, "rb") as f:
        head = f.read(65536).decode("utf-8", "replace")
    m = re.search(r"<svg\b[^>]*>", head, re.S)
    root = m.group(0) if m else ""

    def attr(name):
        a = re.search(r"\s" + name + r"\s*=\s*([\"'])(.*?)\1", root, re.S)
        return a.group(2) if a else None

    vb = attr("viewBox")
    if vb:
        nums = [float(v) for v in re.split(r"[\s,]+", vb.strip()) if v]
        if len(nums) == 4 and nums[2] > 0 and nums[3] > 0 and scene.width > 0:
            k = nums[2] / scene.width
            return k, (nums[0], nums[1]), int(nums[2]), int(nums[3])
    w, h = attr("width"), attr("height")

    def number(v):
        n = re.match(r"\s*([0-9.eE+-]+)", v or "")
        return float(n.group(1)) if n else None

    nw, nh = number(w), number(h)
    if nw and nh:
        return 1.0, (0.0, 0.0), int(nw), int(nh)  # no viewBox: user units are pixels; the canvas is the bare numbers
    return 1.0, (0.0, 0.0), int(round(scene.width)), int(round(scene.height))


def svg_to_scene(filename):
    """Reads an SVG as DiffVG does: (canvas_width, canvas_height, shapes, shape_groups). Every contour becomes a
    cubic Path; a path element's contours share one ShapeGroup; filled paths are closed (the repeated first point
    dropped); stroke widths are halved (DiffVG's half-width); opacities are folded into the colours' alpha;
    gradients become Linear/RadialGradient (their transforms applied to the geometry). Coordinates and the canvas
    are in the viewBox's user units (its origin ignored), as DiffVG's parser gives them."""
    scene = _ext.read_svg(str(filename))
    k, (ox, oy), canvas_w, canvas_h = _user_units(str(filename), scene)
    offset = torch.tensor([ox, oy], dtype=torch.float32)
    points = scene.points().to(torch.float32) * k + offset
    shapes, groups = [], []
    at = 0
    for p in scene.paths():
        ids = []
        half = torch.tensor(p["stroke_width"] * k / 2.0)
        filled = p["fill"]["kind"] != "none"
        for count, closed in p["contours"]:
            pts = points[at:at + count]
            at += count
            if count < 4:
                continue
            ids.append(len(shapes))
            shapes.append(_segments_to_path(pts, closed or filled, half))
        if not ids:
            continue

        def color(paint):
            if paint["kind"] == "none":
                return None
            if paint["kind"] == "picture":
                # DiffVG has no image shapes (its svg_to_scene skips <image>): left out, as there.
                warnings.warn(f"{filename}: <image> {paint.get('id', '')!r} is not a DiffVG shape; left out")
                return None
            fade = paint["opacity"] * p["opacity"]
            if paint["kind"] == "gradient":
                stops = torch.tensor(paint["stop_colors"], dtype=torch.float32)
                stops[:, 3] *= fade
                offsets = torch.tensor(paint["offsets"], dtype=torch.float32)
                if paint["type"] == "linear":
                    return LinearGradient(torch.tensor(paint["begin"]) * k + offset, torch.tensor(paint["end"]) * k + offset,
                                          offsets, stops)
                return RadialGradient(torch.tensor(paint["center"]) * k + offset, torch.tensor(paint["radius"]) * k,
                                      offsets, stops)
            r, g, b, a = paint["color"]
            return torch.tensor([r, g, b, a * fade])

        groups.append(ShapeGroup(torch.tensor(ids, dtype=torch.int32), color(p["fill"]),
                                 use_even_odd_rule=p["fill_rule"] == "evenodd", stroke_color=color(p["stroke"]),
                                 id=p["id"]))
    return canvas_w, canvas_h, shapes, groups


def _color_attr(c):
    if c is None:
        return "none", 1.0
    if isinstance(c, (LinearGradient, RadialGradient)):
        return None, 1.0
    c = c.detach().reshape(4).tolist()
    return f"rgb({round(c[0] * 255)}, {round(c[1] * 255)}, {round(c[2] * 255)})", c[3]


def save_svg(filename, width, height, shapes, shape_groups, use_gamma=False, background=None):
    """Writes shapes and groups as an SVG file (stroke widths doubled back to SVG's full width)."""
    out = [f'<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" width="{width}" '
           f'height="{height}" viewBox="0 0 {width} {height}">']
    defs = []
    for gi, g in enumerate(shape_groups):
        fill, fill_a = _color_attr(g.fill_color)
        stroke, stroke_a = _color_attr(g.stroke_color)
        for kind, c in (("fill", g.fill_color), ("stroke", g.stroke_color)):
            if isinstance(c, (LinearGradient, RadialGradient)):
                gid = f"g{gi}{kind}"
                stops = "".join(f'<stop offset="{o}" stop-color="rgb({round(s[0] * 255)}, {round(s[1] * 255)}, '
                                f'{round(s[2] * 255)})" stop-opacity="{s[3]}"/>'
                                for o, s in zip(c.offsets.tolist(), c.stop_colors.reshape(-1, 4).tolist()))
                if isinstance(c, LinearGradient):
                    b, e = c.begin.tolist(), c.end.tolist()
                    defs.append(f'<linearGradient id="{gid}" gradientUnits="userSpaceOnUse" x1="{b[0]}" y1="{b[1]}" '
                                f'x2="{e[0]}" y2="{e[1]}">{stops}</linearGradient>')
                else:
                    ce, r = c.center.tolist(), c.radius.reshape(-1).tolist()
                    defs.append(f'<radialGradient id="{gid}" gradientUnits="userSpaceOnUse" cx="{ce[0]}" cy="{ce[1]}" '
                                f'r="{r[0]}">{stops}</radialGradient>')
                if kind == "fill":
                    fill = f"url(#{gid})"
                else:
                    stroke = f"url(#{gid})"
        ds = []
        width_attr = 1.0
        for i in g.shape_ids.tolist():
            pts, closed = _shape_contour(shapes[i])
            pts = pts.detach().tolist()
            d = f"M {pts[0][0]} {pts[0][1]}"
            for k in range(1, len(pts), 3):
                d += f" C {pts[k][0]} {pts[k][1]} {pts[k + 1][0]} {pts[k + 1][1]} {pts[k + 2][0]} {pts[k + 2][1]}"
            ds.append(d + (" Z" if closed else ""))
            width_attr = 2.0 * float(shapes[i].stroke_width)
        rule = "evenodd" if g.use_even_odd_rule else "nonzero"
        out.append(f'<path d="{" ".join(ds)}" fill="{fill}" fill-opacity="{fill_a}" fill-rule="{rule}" '
                   f'stroke="{stroke}" stroke-opacity="{stroke_a}" stroke-width="{width_attr}"/>')
    if defs:
        out.insert(1, "<defs>" + "".join(defs) + "</defs>")
    out.append("</svg>\n")
    with open(filename, "w") as f:
        f.write("\n".join(out))


def imwrite(img, filename, gamma=2.2, normalize=False):
    """Writes an [H, W, 3|4] float image in [0, 1] as PNG (DiffVG applies 1/gamma first; pass gamma=1 for none)."""
    img = img.detach().cpu().to(torch.float32)
    if normalize:
        lo, hi = img.min(), img.max()
        img = (img - lo) / (hi - lo).clamp_min(1e-12)
    if img.dim() == 2:
        img = img.unsqueeze(-1).expand(-1, -1, 3)
    if img.shape[2] == 3:
        img = torch.cat([img, torch.ones_like(img[..., :1])], -1)
    rgb = img[..., :3].clamp(0, 1) ** (1.0 / gamma)
    out = torch.cat([rgb, img[..., 3:4].clamp(0, 1)], -1)
    _ext.write_png(str(filename), (out * 255 + 0.5).clamp(0, 255).to(torch.uint8).contiguous())
