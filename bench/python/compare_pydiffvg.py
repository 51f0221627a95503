#!/usr/bin/python3
"""Compare aniclipart's drop-in `pydiffvg` (aniclipart.pydiffvg) with the real DiffVG.

Run with Debian's interpreter (the one both backends are built for):

    /usr/bin/python3 bench/python/compare_pydiffvg.py \
        --diffvg-path "$(cat /work/peers/diffvg/PYTHONPATH)" --ours [--ours-path build/python] \
        [--out /tmp/pydiffvg_compare.md]

The real DiffVG peer is built by bench/python/build_diffvg_peer.sh (it writes the PYTHONPATH to use into
PEER/PYTHONPATH; --diffvg-path defaults to /work/peers/diffvg/PYTHONPATH's content when that file exists).

Both backends are imported as `pydiffvg`, so each runs in its own subprocess (this same file with
--worker) with its own PYTHONPATH, builds the same scenes with the standard pydiffvg API, and saves its
outputs to an .npz; the parent (numpy only) compares them and prints a Markdown table.

Scenes, all at a SIZE x SIZE canvas (render size = canvas size):
  blob      a filled closed cubic path
  evenodd   a square with a square hole: two Polygons in one even-odd ShapeGroup
  stroke    a stroked open quadratic path (no fill)
  alpha     a circle and a rect overlapping, both with alpha 0.5
  svg:NAME  pydiffvg.svg_to_scene of real clipart, fitted onto the canvas (uniform scale + centring,
            applied to the shapes' own tensors, their stroke widths and shape_to_canvas, so both backends
            get geometry already in canvas pixels)

With --ours, each SVG is also rendered by ours from DiffVG's own parse of it (DiffVG's worker dumps the
fitted scene as JSON into --work-dir; rows "NAME (DiffVG's parse)"), which compares the renderers without
the two SVG parsers' differences.

Figures per scene:
  image  composite over white as AniClipart does (a * rgb + 1 - a), mean and max |Δ| in /255 units of
         ours (--ours-samples, default 2x2; ours is exact) against DiffVG at --ref-samples (16x16: its
         closest to exact coverage); for context, DiffVG at --time-samples (2x2) against its own 16x16.
  grad   L = sum(W * composite), W ~ U(0,1) per pixel and channel from a fixed numpy seed; the cosine
         similarity between backends of dL/d(geometry: path/polygon points, circle centres and radii,
         rect corners), dL/d(fill colours) and dL/d(stroke colours). DiffVG's at --grad-samples (4x4),
         seed 0; its own seed 0 vs seed 1 cosine is given as the noise floor of its estimator.
  fd     central finite differences of the same loss on --fd geometry coordinates (a fixed random subset):
         each backend's analytic gradient against its own FD (DiffVG at --fd-samples, h --fd-h-diffvg;
         ours h --fd-h-ours), and the two backends' FDs against each other.
  time   wall time of one render (serialize_scene + RenderFunction.apply) and of forward + backward
         (+ composite and loss), median of --runs after --warmup runs, DiffVG at --time-samples, ours at
         --ours-samples; ratio = DiffVG time / ours time (> 1: ours faster).

If --ours is given but aniclipart.pydiffvg cannot be imported (or crashes), DiffVG's figures are still
printed and ours is marked "not available".
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_PEER = "/work/peers/diffvg"
DEFAULT_OURS_PATH = os.path.join(REPO, "build", "python")
OPENCLIPART = "/usr/share/openclipart/svg"
DEFAULT_SVGS = [
    os.path.join(OPENCLIPART, "animals/mammals/a_simple_pig_01.svg"),
    os.path.join(OPENCLIPART, "animals/mammals/angry_monkey_benji_park_01.svg"),
    os.path.join(OPENCLIPART, "animals/fish/pescetto_arancione_archi_01.svg"),
    os.path.join(REPO, "examples/clipart/dancer.svg"),
]
LOSS_SEED = 1234


# =============================================================================================== worker
# Everything below up to main() runs inside a backend's subprocess, where `pydiffvg` and torch are
# importable. Nothing here imports aniclipart except through `pydiffvg` itself.

def _scene_blob(pydiffvg, torch, size):
    s = size / 256.0
    pts = torch.tensor([[128, 40], [190, 40], [222, 100], [216, 138],
                        [208, 190], [160, 220], [118, 214], [60, 206],
                        [34, 160], [44, 118], [54, 70], [80, 40]], dtype=torch.float32) * s
    path = pydiffvg.Path(num_control_points=torch.tensor([2, 2, 2, 2]), points=pts, is_closed=True,
                         stroke_width=torch.tensor(1.0))
    group = pydiffvg.ShapeGroup(shape_ids=torch.tensor([0]),
                                fill_color=torch.tensor([0.20, 0.45, 0.85, 1.0]))
    return [path], [group]


def _scene_evenodd(pydiffvg, torch, size):
    s = size / 256.0
    outer = torch.tensor([[40, 36], [220, 44], [212, 218], [46, 210]], dtype=torch.float32) * s
    inner = torch.tensor([[96, 90], [170, 100], [160, 168], [92, 158]], dtype=torch.float32) * s
    shapes = [pydiffvg.Polygon(points=outer, is_closed=True), pydiffvg.Polygon(points=inner, is_closed=True)]
    group = pydiffvg.ShapeGroup(shape_ids=torch.tensor([0, 1]), fill_color=torch.tensor([0.85, 0.30, 0.10, 1.0]),
                                use_even_odd_rule=True)
    return shapes, [group]


def _scene_stroke(pydiffvg, torch, size):
    s = size / 256.0
    pts = torch.tensor([[30, 200], [60, 40], [110, 130], [150, 210], [180, 110], [200, 30], [230, 120]],
                       dtype=torch.float32) * s
    path = pydiffvg.Path(num_control_points=torch.tensor([1, 1, 1]), points=pts, is_closed=False,
                         stroke_width=torch.tensor(6.0 * s))
    group = pydiffvg.ShapeGroup(shape_ids=torch.tensor([0]), fill_color=None,
                                stroke_color=torch.tensor([0.10, 0.55, 0.20, 1.0]))
    return [path], [group]


def _scene_alpha(pydiffvg, torch, size):
    s = size / 256.0
    circle = pydiffvg.Circle(radius=torch.tensor(62.0 * s), center=torch.tensor([100.0, 112.0]) * s)
    rect = pydiffvg.Rect(p_min=torch.tensor([96.0, 80.0]) * s, p_max=torch.tensor([214.0, 200.0]) * s)
    groups = [pydiffvg.ShapeGroup(shape_ids=torch.tensor([0]), fill_color=torch.tensor([0.9, 0.1, 0.1, 0.5])),
              pydiffvg.ShapeGroup(shape_ids=torch.tensor([1]), fill_color=torch.tensor([0.1, 0.2, 0.9, 0.5]))]
    return [circle, rect], groups


BUILTIN_SCENES = {"blob": _scene_blob, "evenodd": _scene_evenodd, "stroke": _scene_stroke,
                  "alpha": _scene_alpha}


def _fit_svg(pydiffvg, torch, path, size, info):
    """svg_to_scene(path), then fitted onto a size x size canvas: canvas' = A canvas with A a uniform
    scale s and a centring translation. Geometry g (shape space) becomes A g, stroke widths s * w and a
    group's shape_to_canvas M becomes A M A^-1, so canvas' = (A M A^-1)(A g) = A (M g)."""
    w, h, shapes, groups = pydiffvg.svg_to_scene(path)
    info["svg_canvas"] = [float(w), float(h)]
    w, h = float(w), float(h)
    s = size / max(w, h)
    tx, ty = (size - s * w) / 2.0, (size - s * h) / 2.0
    A = torch.tensor([[s, 0.0, tx], [0.0, s, ty], [0.0, 0.0, 1.0]], dtype=torch.float32)
    A_inv = torch.linalg.inv(A)

    def pt(x):  # [..., 2]
        x = x.detach().to(torch.float32)
        return (x * s + torch.tensor([tx, ty], dtype=torch.float32)).contiguous()

    def sc(x):
        return (x.detach().to(torch.float32) * s).contiguous() if isinstance(x, torch.Tensor) else x * s

    kinds = {}
    for shp in shapes:
        kinds[type(shp).__name__] = kinds.get(type(shp).__name__, 0) + 1
        if isinstance(shp, (pydiffvg.Path, pydiffvg.Polygon)):
            shp.points = pt(shp.points)
        elif isinstance(shp, pydiffvg.Circle):
            shp.center, shp.radius = pt(shp.center), sc(shp.radius)
        elif hasattr(pydiffvg, "Ellipse") and isinstance(shp, pydiffvg.Ellipse):
            shp.center, shp.radius = pt(shp.center), sc(shp.radius)
        elif isinstance(shp, pydiffvg.Rect):
            shp.p_min, shp.p_max = pt(shp.p_min), pt(shp.p_max)
        else:
            raise TypeError("unknown shape type %s" % type(shp).__name__)
        shp.stroke_width = sc(shp.stroke_width)
    for g in groups:
        m = getattr(g, "shape_to_canvas", None)
        if m is not None:
            g.shape_to_canvas = (A @ m.to(torch.float32) @ A_inv).contiguous()
        for attr in ("fill_color", "stroke_color"):
            c = getattr(g, attr)
            if c is None or isinstance(c, torch.Tensor):
                continue
            if hasattr(c, "begin"):  # linear gradient: canvas-space end points
                c.begin, c.end = pt(c.begin), pt(c.end)
            elif hasattr(c, "center"):  # radial
                c.center, c.radius = pt(c.center), sc(c.radius)
    info["kinds"] = kinds
    info["groups"] = len(groups)
    info["gradient_paints"] = sum(1 for g in groups for c in (g.fill_color, g.stroke_color)
                                  if c is not None and not isinstance(c, torch.Tensor))
    return shapes, groups


def _scene_to_json(pydiffvg, torch, shapes, groups):
    """A plain description of a (fitted) scene, so that the other backend can rebuild exactly the scene
    this backend's svg_to_scene produced (renderer compared without the parser)."""
    L = lambda t: t.detach().to(torch.float64).tolist() if isinstance(t, torch.Tensor) else t  # noqa: E731

    def paint(c):
        if c is None:
            return None
        if isinstance(c, torch.Tensor):
            return {"constant": L(c)}
        if hasattr(c, "begin"):
            return {"linear": [L(c.begin), L(c.end), L(c.offsets), L(c.stop_colors)]}
        return {"radial": [L(c.center), L(c.radius), L(c.offsets), L(c.stop_colors)]}

    js = {"shapes": [], "groups": []}
    for shp in shapes:
        d = {"type": type(shp).__name__, "stroke_width": L(shp.stroke_width)}
        if isinstance(shp, pydiffvg.Path):
            d.update(ncp=[int(v) for v in shp.num_control_points.tolist()], points=L(shp.points), closed=bool(shp.is_closed))
        elif isinstance(shp, pydiffvg.Polygon):
            d.update(points=L(shp.points), closed=bool(shp.is_closed))
        elif isinstance(shp, pydiffvg.Rect):
            d.update(p_min=L(shp.p_min), p_max=L(shp.p_max))
        else:  # Circle, Ellipse
            d.update(radius=L(shp.radius), center=L(shp.center))
        js["shapes"].append(d)
    for g in groups:
        js["groups"].append({"shape_ids": [int(v) for v in g.shape_ids.tolist()], "fill": paint(g.fill_color),
                             "stroke": paint(g.stroke_color), "even_odd": bool(g.use_even_odd_rule),
                             "shape_to_canvas": L(g.shape_to_canvas)})
    return js


def _scene_from_json(pydiffvg, torch, js):
    T = lambda v, dt=torch.float32: torch.tensor(v, dtype=dt)  # noqa: E731

    def paint(p):
        if p is None:
            return None
        if "constant" in p:
            return T(p["constant"])
        if "linear" in p:
            a, b, o, c = p["linear"]
            return pydiffvg.LinearGradient(begin=T(a), end=T(b), offsets=T(o), stop_colors=T(c))
        a, b, o, c = p["radial"]
        return pydiffvg.RadialGradient(center=T(a), radius=T(b), offsets=T(o), stop_colors=T(c))

    shapes = []
    for d in js["shapes"]:
        sw = T(d["stroke_width"])
        if d["type"] == "Path":
            shapes.append(pydiffvg.Path(num_control_points=T(d["ncp"], torch.int32), points=T(d["points"]),
                                        is_closed=d["closed"], stroke_width=sw))
        elif d["type"] == "Polygon":
            shapes.append(pydiffvg.Polygon(points=T(d["points"]), is_closed=d["closed"], stroke_width=sw))
        elif d["type"] == "Rect":
            shapes.append(pydiffvg.Rect(p_min=T(d["p_min"]), p_max=T(d["p_max"]), stroke_width=sw))
        else:
            shapes.append(getattr(pydiffvg, d["type"])(radius=T(d["radius"]), center=T(d["center"]), stroke_width=sw))
    groups = [pydiffvg.ShapeGroup(shape_ids=T(g["shape_ids"], torch.int32), fill_color=paint(g["fill"]),
                                  use_even_odd_rule=g["even_odd"], stroke_color=paint(g["stroke"]),
                                  shape_to_canvas=T(g["shape_to_canvas"]))
              for g in js["groups"]]
    return shapes, groups


def _params(pydiffvg, torch, shapes, groups):
    """Marks the differentiable tensors, in a fixed order; returns {'geom': [...], 'fill': [...],
    'stroke': [...]} of leaf tensors."""
    out = {"geom": [], "fill": [], "stroke": []}

    def leaf(obj, attr, key):
        t = getattr(obj, attr)
        t = t.detach().clone().to(torch.float32).contiguous().requires_grad_(True)
        setattr(obj, attr, t)
        out[key].append(t)

    for shp in shapes:
        if isinstance(shp, (pydiffvg.Path, pydiffvg.Polygon)):
            leaf(shp, "points", "geom")
        elif isinstance(shp, pydiffvg.Circle):
            leaf(shp, "center", "geom")
            leaf(shp, "radius", "geom")
        elif isinstance(shp, pydiffvg.Rect):
            leaf(shp, "p_min", "geom")
            leaf(shp, "p_max", "geom")
    for g in groups:
        if isinstance(g.fill_color, torch.Tensor):
            leaf(g, "fill_color", "fill")
        if isinstance(g.stroke_color, torch.Tensor):
            leaf(g, "stroke_color", "stroke")
    return out


def _worker(args):
    import warnings
    warnings.filterwarnings("ignore")
    result = {"backend": args.worker, "available": False, "scenes": {}}
    t0 = time.perf_counter()
    try:
        if args.worker == "ours":
            import aniclipart.pydiffvg as pydiffvg  # noqa: F401
        else:
            import pydiffvg  # noqa: F401
            import diffvg  # noqa: F401
        import torch
    except Exception as e:  # noqa: BLE001
        result["error"] = "%s: %s" % (type(e).__name__, e)
        _save(args.result, result, {})
        return 3
    result["available"] = True
    result["import_s"] = time.perf_counter() - t0
    result["module_file"] = getattr(pydiffvg, "__file__", "?")
    result["torch"] = torch.__version__
    result["torch_threads"] = torch.get_num_threads()
    if hasattr(pydiffvg, "set_use_gpu"):
        pydiffvg.set_use_gpu(False)
    if args.worker == "diffvg":
        if hasattr(pydiffvg, "set_device"):
            pydiffvg.set_device(torch.device("cpu"))

    size = args.size
    rng = np.random.RandomState(LOSS_SEED)
    W = torch.from_numpy(rng.uniform(0.0, 1.0, size=(size, size, 3)).astype(np.float32))
    arrays = {}

    def composite(img):
        img = img[:, :, :4]
        return img[:, :, 3:4] * img[:, :, :3] + (1 - img[:, :, 3:4])

    def build(name):
        info = {}
        if name in BUILTIN_SCENES:
            shapes, groups = BUILTIN_SCENES[name](pydiffvg, torch, size)
        elif name.startswith("json:"):
            with open(name[5:]) as f:
                shapes, groups = _scene_from_json(pydiffvg, torch, json.load(f))
        else:
            shapes, groups = _fit_svg(pydiffvg, torch, name[4:], size, info)
            if args.dump_dir:
                with open(os.path.join(args.dump_dir, "scene_%s_%s.json" % (
                        args.worker, os.path.splitext(os.path.basename(name))[0])), "w") as f:
                    json.dump(_scene_to_json(pydiffvg, torch, shapes, groups), f)
        params = _params(pydiffvg, torch, shapes, groups)
        info["shapes"] = len(shapes)
        info["groups"] = len(groups)
        info["param_sizes"] = {k: [int(t.numel()) for t in v] for k, v in params.items()}
        return shapes, groups, params, info

    def render(shapes, groups, ns, seed):
        scene_args = pydiffvg.RenderFunction.serialize_scene(size, size, shapes, groups)
        return pydiffvg.RenderFunction.apply(size, size, ns, ns, seed, None, *scene_args)

    def grads(ns, seed, name):
        shapes, groups, params, _ = build(name)
        img = render(shapes, groups, ns, seed)
        loss = (W * composite(img)).sum()
        loss.backward()
        out = {}
        for k, ts in params.items():
            parts = [(t.grad if t.grad is not None else torch.zeros_like(t)).detach().reshape(-1) for t in ts]
            out[k] = torch.cat(parts).numpy().astype(np.float64) if parts else np.zeros(0)
            out[k + "_none"] = sum(1 for t in ts if t.grad is None)
        return out, float(loss.detach())

    def timeit(fn, runs, warmup):
        for _ in range(warmup):
            fn()
        ts = []
        for _ in range(runs):
            t = time.perf_counter()
            fn()
            ts.append(time.perf_counter() - t)
        return float(np.median(ts)), [float(x) for x in ts]

    ours = args.worker == "ours"
    fast_ns = args.ours_samples if ours else args.time_samples
    for si, name in enumerate(args.scene_names):
        if si < args.start:
            continue
        key = "s%d" % si
        rec = {"name": name}
        result["scenes"][key] = rec

        def stage(st):
            # Saved before each stage: if the process dies (a crash in native code), the parent knows
            # where, keeps what was done and restarts the worker at the next scene.
            rec["stage"] = st
            _save(args.result, result, arrays)

        try:
            stage("build")
            shapes, groups, params, info = build(name)
            rec.update(info)
            stage("forward")
            with torch.no_grad():
                img_fast = render(shapes, groups, fast_ns, 0)
            rec["output_shape"] = list(img_fast.shape)
            rec["output_dtype"] = str(img_fast.dtype)
            a = img_fast.detach()
            rec["alpha_range"] = [float(a[:, :, 3].min()), float(a[:, :, 3].max())]
            arrays[key + "_rgba_fast"] = a[:, :, :4].numpy().astype(np.float32)
            arrays[key + "_comp_fast"] = composite(a).numpy().astype(np.float32)
            if not ours:
                stage("reference render")
                t = time.perf_counter()
                with torch.no_grad():
                    img_ref = render(shapes, groups, args.ref_samples, 0)
                rec["ref_render_s"] = time.perf_counter() - t
                arrays[key + "_rgba_ref"] = img_ref[:, :, :4].numpy().astype(np.float32)
                arrays[key + "_comp_ref"] = composite(img_ref).numpy().astype(np.float32)
            # forward timing
            stage("forward timing")
            shapes, groups, params, _ = build(name)

            def fwd():
                return render(shapes, groups, fast_ns, 0)

            rec["fwd_s"], rec["fwd_runs"] = timeit(fwd, args.runs, args.warmup)
            rec["samples_timed"] = fast_ns
            # gradients
            stage("gradient (backward)")
            g0, loss0 = grads(args.ours_samples if ours else args.grad_samples, 0, name)
            rec["loss"] = loss0
            for k, v in g0.items():
                if k.endswith("_none"):
                    rec["grad_" + k] = v
                else:
                    arrays[key + "_grad0_" + k] = v
            if not ours:
                stage("gradient seed 1")
                g1, _ = grads(args.grad_samples, 1, name)
                for k, v in g1.items():
                    if not k.endswith("_none"):
                        arrays[key + "_grad1_" + k] = v
            # finite differences of the same loss on a fixed subset of geometry coordinates
            if args.fd > 0:
                stage("finite differences")
                fd_ns = args.ours_samples if ours else args.fd_samples
                fd_h = args.fd_h_ours if ours else args.fd_h_diffvg
                shapes_fd, groups_fd, params_fd, _ = build(name)
                flat = [(t, i) for t in params_fd["geom"] for i in range(t.numel())]
                if flat:
                    idx = np.sort(np.random.RandomState(7).choice(len(flat), min(args.fd, len(flat)), replace=False))

                    def loss_fd():
                        with torch.no_grad():
                            return float((W * composite(render(shapes_fd, groups_fd, fd_ns, 0))).sum())

                    fd = []
                    with torch.no_grad():
                        for j in idx:
                            t, i = flat[j]
                            v = t.view(-1)
                            old = float(v[i])
                            v[i] = old + fd_h
                            lp = loss_fd()
                            v[i] = old - fd_h
                            lm = loss_fd()
                            v[i] = old
                            fd.append((lp - lm) / (2 * fd_h))
                    arrays[key + "_fd_idx"] = idx.astype(np.int64)
                    arrays[key + "_fd"] = np.array(fd, dtype=np.float64)
                    rec["fd"] = {"samples": fd_ns, "h": fd_h, "n": int(len(idx))}
            # forward + backward timing
            stage("forward+backward timing")

            def fwd_bwd():
                for ts in params.values():
                    for t in ts:
                        t.grad = None
                loss = (W * composite(render(shapes, groups, fast_ns, 0))).sum()
                loss.backward()

            rec["fwdbwd_s"], rec["fwdbwd_runs"] = timeit(fwd_bwd, args.runs, args.warmup)
            rec["stage"] = "done"
        except Exception as e:  # noqa: BLE001
            import traceback
            rec["error"] = "%s in %s: %s" % (type(e).__name__, rec.get("stage"), e)
            rec["traceback"] = traceback.format_exc()[-3000:]
        print("[%s] %-32s %s" % (args.worker, os.path.basename(name),
                                  rec.get("error") or "fwd %.1f ms, fwd+bwd %.1f ms" %
                                  (1e3 * rec["fwd_s"], 1e3 * rec["fwdbwd_s"])), file=sys.stderr, flush=True)
        _save(args.result, result, arrays)
    return 0


def _save(path, result, arrays):
    tmp = path + ".tmp.npz"
    np.savez_compressed(tmp, _meta=np.array(json.dumps(result)), **arrays)
    os.replace(tmp, path)


# =============================================================================================== parent
def _run_backend(backend, pythonpath, args, scene_names, work):
    """Runs the worker for `backend`; when it dies (e.g. a segfault in native code) the scene it was on
    is marked with the stage it died in, and a fresh worker goes on from the next scene."""
    env = dict(os.environ)
    env["PYTHONPATH"] = pythonpath
    env.pop("PYTHONHOME", None)
    meta, arrays = None, {}
    start, part, wall = 0, 0, 0.0
    while start < len(scene_names):
        result_file = os.path.join(work, "%s.part%d.npz" % (backend, part))
        log_file = os.path.join(work, "%s.part%d.log" % (backend, part))
        if os.path.exists(result_file):
            os.remove(result_file)
        cmd = [args.python, "-X", "faulthandler", os.path.abspath(__file__), "--worker", backend,
               "--result", result_file, "--start", str(start),
               "--size", str(args.size), "--ref-samples", str(args.ref_samples),
               "--grad-samples", str(args.grad_samples), "--time-samples", str(args.time_samples),
               "--ours-samples", str(args.ours_samples), "--runs", str(args.runs), "--warmup", str(args.warmup),
               "--fd", str(args.fd), "--fd-samples", str(args.fd_samples), "--fd-h-diffvg", str(args.fd_h_diffvg),
               "--fd-h-ours", str(args.fd_h_ours), "--dump-dir", work,
               "--scene-names", json.dumps(scene_names)]
        t = time.perf_counter()
        with open(log_file, "w") as log:
            try:
                rc = subprocess.run(cmd, env=env, timeout=args.timeout, cwd=work, stdout=log,
                                    stderr=subprocess.STDOUT).returncode
            except subprocess.TimeoutExpired:
                rc = "timeout after %d s" % args.timeout
        wall += time.perf_counter() - t
        log_text = open(log_file, errors="replace").read()
        sys.stderr.write(log_text)
        if not os.path.exists(result_file):
            err = "worker exited %s without a result" % rc
            tail = [ln for ln in log_text.splitlines() if ln.strip()][-3:]
            if meta is None:
                return {"available": False, "error": err + (": " + " | ".join(tail) if tail else ""),
                        "scenes": {}}, {}
            break
        z = np.load(result_file, allow_pickle=False)
        m = json.loads(str(z["_meta"]))
        arrays.update({k: z[k] for k in z.files if k != "_meta"})
        if meta is None:
            meta = m
        else:
            meta["scenes"].update(m["scenes"])
        if not m.get("available"):
            break
        if rc == 0:
            break
        # died: mark the scene it was on and go on from the next one
        done = [int(k[1:]) for k in m["scenes"]]
        cur = max(done) if done else start
        rec = meta["scenes"].setdefault("s%d" % cur, {"name": scene_names[cur]})
        sig = ("signal %d" % -rc) if isinstance(rc, int) and rc < 0 else str(rc)
        rec["error"] = "worker died (%s) during %s" % (sig, rec.get("stage", "?"))
        fault = [ln.strip() for ln in log_text.splitlines() if "File " in ln][:3]
        if fault:
            rec["traceback"] = "\n".join(fault)
        meta.setdefault("crashes", []).append(rec["error"] + " [%s]" % _scene_label(scene_names[cur]))
        start, part = cur + 1, part + 1
    meta["wall_s"] = wall
    return meta, arrays


def _cos(a, b):
    if a is None or b is None or a.shape != b.shape or a.size == 0:
        return None
    na, nb = np.linalg.norm(a), np.linalg.norm(b)
    if na == 0 or nb == 0:
        return None
    return float(np.dot(a, b) / (na * nb))


def _f(x, fmt="%.3f", none="—"):
    return none if x is None else fmt % x


def _scene_label(name):
    return os.path.splitext(os.path.basename(name[4:]))[0] if name.startswith("svg:") else name


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--diffvg-path", default=None,
                    help="PYTHONPATH for the real DiffVG (build dir with diffvg*.so : diffvg src : svgpathtools);"
                         " default: the content of %s/PYTHONPATH" % DEFAULT_PEER)
    ap.add_argument("--ours", action="store_true", help="also run aniclipart.pydiffvg")
    ap.add_argument("--ours-path", default=DEFAULT_OURS_PATH,
                    help="PYTHONPATH for aniclipart (default %(default)s)")
    ap.add_argument("--out", default="/tmp/pydiffvg_compare.md", help="Markdown report (default %(default)s)")
    ap.add_argument("--work-dir", default="/tmp/pydiffvg_compare", help="per-backend .npz + json (default %(default)s)")
    ap.add_argument("--python", default="/usr/bin/python3", help="interpreter for the workers (default %(default)s)")
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--ref-samples", type=int, default=16, help="DiffVG samples per axis for the reference image")
    ap.add_argument("--grad-samples", type=int, default=4, help="DiffVG samples per axis for its gradient")
    ap.add_argument("--time-samples", type=int, default=2, help="DiffVG samples per axis for timing")
    ap.add_argument("--ours-samples", type=int, default=2, help="samples per axis passed to ours")
    ap.add_argument("--fd", type=int, default=8,
                    help="geometry coordinates per scene checked by central finite differences (0: off)")
    ap.add_argument("--fd-samples", type=int, default=4, help="DiffVG samples per axis for finite differences")
    ap.add_argument("--fd-h-diffvg", type=float, default=0.5, help="FD step for DiffVG, px (sampled coverage)")
    ap.add_argument("--fd-h-ours", type=float, default=0.05, help="FD step for ours, px (exact coverage)")
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--warmup", type=int, default=2)
    ap.add_argument("--timeout", type=int, default=3600, help="per-backend subprocess timeout, s")
    ap.add_argument("--scenes", default="blob,evenodd,stroke,alpha",
                    help="comma-separated built-in scenes (blob,evenodd,stroke,alpha); empty for none")
    ap.add_argument("--svg", nargs="*", default=None, help="SVG files (default: 3 openclipart + dancer.svg)")
    ap.add_argument("--no-diffvg-parse", action="store_true",
                    help="do not also render DiffVG's parse of each SVG with ours")
    ap.add_argument("--save-png", action="store_true", help="write WORK/SCENE.png: DiffVG ref | DiffVG fast | ours | 1 - 4|ours - ref|")
    # worker mode (internal)
    ap.add_argument("--worker", choices=["diffvg", "ours"], help=argparse.SUPPRESS)
    ap.add_argument("--result", help=argparse.SUPPRESS)
    ap.add_argument("--scene-names", help=argparse.SUPPRESS)
    ap.add_argument("--start", type=int, default=0, help=argparse.SUPPRESS)
    ap.add_argument("--dump-dir", default="", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)

    if args.worker:
        args.scene_names = json.loads(args.scene_names)
        return _worker(args)

    if args.diffvg_path is None:
        pp_file = os.path.join(DEFAULT_PEER, "PYTHONPATH")
        if os.path.exists(pp_file):
            args.diffvg_path = open(pp_file).read().strip()
    scene_names = [s for s in args.scenes.split(",") if s]
    svgs = DEFAULT_SVGS if args.svg is None else args.svg
    scene_names += ["svg:" + os.path.abspath(p) for p in svgs if os.path.exists(p)]
    missing = [p for p in svgs if not os.path.exists(p)]
    os.makedirs(args.work_dir, exist_ok=True)

    res = {}
    if args.diffvg_path:
        print("running DiffVG (PYTHONPATH=%s)..." % args.diffvg_path, file=sys.stderr)
        res["diffvg"] = _run_backend("diffvg", args.diffvg_path, args, scene_names, args.work_dir)
    else:
        res["diffvg"] = ({"available": False, "error": "no --diffvg-path (and no %s/PYTHONPATH)" % DEFAULT_PEER,
                          "scenes": {}}, {})
    if args.ours:
        print("running ours (PYTHONPATH=%s)..." % args.ours_path, file=sys.stderr)
        # Also DiffVG's own parse of each SVG (dumped by its worker), to compare the renderers alone.
        extra = {}
        for si, name in enumerate(scene_names):
            if name.startswith("svg:") and not args.no_diffvg_parse:
                j = os.path.join(args.work_dir, "scene_diffvg_%s.json" % os.path.splitext(os.path.basename(name))[0])
                if os.path.exists(j):
                    extra[si] = len(scene_names) + len(extra)
        ours_names = scene_names + [
            "json:" + os.path.join(args.work_dir, "scene_diffvg_%s.json" % os.path.splitext(os.path.basename(scene_names[si]))[0])
            for si in extra]
        res["ours"] = _run_backend("ours", args.ours_path, args, ours_names, args.work_dir)
        res["ours"][0]["diffvg_parse_keys"] = {str(k): v for k, v in extra.items()}
    else:
        res["ours"] = ({"available": False, "error": "not requested (--ours)", "scenes": {}}, {})

    dm, da = res["diffvg"]
    om, oa = res["ours"]
    rows = []
    entries = [(_scene_label(name), name, si, si) for si, name in enumerate(scene_names)]
    for si, oi in sorted((int(k), v) for k, v in om.get("diffvg_parse_keys", {}).items()):
        pos = max(i for i, e in enumerate(entries) if e[2] == si) + 1
        entries.insert(pos, (_scene_label(scene_names[si]) + " (DiffVG's parse)", scene_names[si], si, oi))
    for label, name, si, oi in entries:
        key, okey = "s%d" % si, "s%d" % oi
        d = dm["scenes"].get(key, {})
        o = om["scenes"].get(okey, {})
        if oi != si and o:
            o = dict(o, svg_canvas=d.get("svg_canvas"), kinds=d.get("kinds"))  # it is DiffVG's own parse
        r = {"scene": label, "name": name, "diffvg": d, "ours": o}
        ok_d = key + "_comp_ref" in da
        ok_o = okey + "_comp_fast" in oa
        if ok_d and key + "_comp_fast" in da:
            r["d_fast_vs_ref_mean"] = float(np.abs(da[key + "_comp_fast"] - da[key + "_comp_ref"]).mean() * 255)
        if key + "_grad1_geom" in da:
            r["d_self_cos"] = {k: _cos(da.get(key + "_grad0_" + k), da.get(key + "_grad1_" + k))
                               for k in ("geom", "fill", "stroke")}
        if ok_d and ok_o:
            diff = np.abs(oa[okey + "_comp_fast"] - da[key + "_comp_ref"]) * 255
            r["o_vs_ref_mean"], r["o_vs_ref_max"] = float(diff.mean()), float(diff.max())
            r["alpha_mean_diff"] = float(np.abs(oa[okey + "_rgba_fast"][..., 3] - da[key + "_rgba_ref"][..., 3]).mean() * 255)
            notes = []
            if d.get("svg_canvas") != o.get("svg_canvas"):
                notes.append("svg_to_scene canvas DiffVG %s, ours %s" % tuple(
                    "×".join("%g" % v for v in x.get("svg_canvas", [])) for x in (d, o)))
            if d.get("kinds") != o.get("kinds"):
                notes.append("shapes DiffVG %s, ours %s" % tuple(
                    ", ".join("%d %s" % (n, k) for k, n in sorted(x.get("kinds", {}).items())) for x in (d, o)))
            for k in ("geom", "fill", "stroke"):
                a, b = d.get("param_sizes", {}).get(k, []), o.get("param_sizes", {}).get(k, [])
                if a != b:
                    notes.append("%s params DiffVG %d tensors / %d values, ours %d / %d: no cosine" %
                                 (k, len(a), sum(a), len(b), sum(b)))
            if notes:
                r["note"] = "; ".join(notes)
        if okey + "_grad0_geom" in oa and key + "_grad0_geom" in da:
            r["cos"] = {k: _cos(oa.get(okey + "_grad0_" + k), da.get(key + "_grad0_" + k))
                        for k in ("geom", "fill", "stroke")}
            r["cos_mean01"] = {k: _cos(oa.get(okey + "_grad0_" + k),
                                       (da[key + "_grad0_" + k] + da[key + "_grad1_" + k]) / 2
                                       if key + "_grad1_" + k in da else None)
                               for k in ("geom", "fill", "stroke")}
        # finite differences: each backend's analytic gradient against its own FD
        for who, arr in (("diffvg", da), ("ours", oa)):
            k0 = okey if who == "ours" else key
            if k0 + "_fd" in arr and k0 + "_grad0_geom" in arr:
                idx, fd = arr[k0 + "_fd_idx"], arr[k0 + "_fd"]
                an = arr[k0 + "_grad0_geom"][idx]
                r["fd_" + who] = {"cos": _cos(an, fd),
                                  "rel": float(np.linalg.norm(an - fd) / max(np.linalg.norm(fd), 1e-30))}
                if who == "diffvg" and key + "_grad1_geom" in arr:
                    an2 = 0.5 * (an + arr[key + "_grad1_geom"][idx])
                    r["fd_diffvg"]["cos_mean01"] = _cos(an2, fd)
        if (key + "_fd" in da and okey + "_fd" in oa and da[key + "_fd_idx"].shape == oa[okey + "_fd_idx"].shape
                and (da[key + "_fd_idx"] == oa[okey + "_fd_idx"]).all()
                and d.get("param_sizes", {}).get("geom") == o.get("param_sizes", {}).get("geom")):
            r["fd_cross"] = _cos(da[key + "_fd"], oa[okey + "_fd"])
            r["fd_ours_grad_vs_diffvg_fd"] = _cos(oa[okey + "_grad0_geom"][oa[okey + "_fd_idx"]], da[key + "_fd"])
        if args.save_png and ok_d:
            try:
                _save_png(os.path.join(args.work_dir, "%s.png" % r["scene"].replace(" (DiffVG's parse)", ".diffvg_parse")),
                          [da[key + "_comp_ref"], da[key + "_comp_fast"]] + ([oa[okey + "_comp_fast"]] if ok_o else []))
            except Exception as e:  # noqa: BLE001
                print("png: %s" % e, file=sys.stderr)
        rows.append(r)

    md = _markdown(args, dm, om, rows, missing)
    print(md)
    with open(args.out, "w") as f:
        f.write(md)
    with open(os.path.join(args.work_dir, "summary.json"), "w") as f:
        json.dump({"diffvg": dm, "ours": om, "rows": rows}, f, indent=1, default=str)
    print("wrote %s and %s" % (args.out, os.path.join(args.work_dir, "summary.json")), file=sys.stderr)
    return 0


def _save_png(path, comps):
    try:
        import skimage.io
    except ImportError:
        return
    if len(comps) == 3:  # DiffVG ref, DiffVG fast, ours: add |ours - ref| x4
        comps = comps + [1 - np.clip(4 * np.abs(comps[2] - comps[0]), 0, 1)]
    img = np.concatenate([np.pad(c, ((0, 0), (0, 4), (0, 0)), constant_values=0.5) for c in comps], axis=1)
    skimage.io.imsave(path, (np.clip(img, 0, 1) * 255 + 0.5).astype(np.uint8), check_contrast=False)


def _markdown(args, dm, om, rows, missing):
    L = []
    ours_ok = om.get("available")
    L.append("# pydiffvg: aniclipart.pydiffvg vs DiffVG")
    L.append("")
    L.append("%s, %s, %d CPU cores; %d×%d canvas = render size; composite over white `a*rgb + 1 - a`." %
             (time.strftime("%Y-%m-%d %H:%M"), platform.machine(), os.cpu_count() or 0, args.size, args.size))
    L.append("")
    L.append("- load average (1/5/15 min) when the report was written: %.2f / %.2f / %.2f"
             " (timings are wall clock: other load on the machine inflates them)" % os.getloadavg())
    L.append("- DiffVG: %s" % ("`%s`, torch %s (%s threads)" % (dm.get("module_file"), dm.get("torch"), dm.get("torch_threads"))
                               if dm.get("available") else "**not available** (%s)" % dm.get("error")))
    L.append("- ours: %s" % ("`%s`, torch %s (%s threads)" % (om.get("module_file"), om.get("torch"), om.get("torch_threads"))
                             if ours_ok else "**not available** (%s)" % om.get("error")))
    if ours_ok and om.get("error"):
        L.append("  - ours' worker: %s" % om["error"])
    for c in om.get("crashes", []):
        L.append("  - ours' worker crashed: %s" % c)
    for c in dm.get("crashes", []):
        L.append("  - DiffVG's worker crashed: %s" % c)
    if dm.get("available") and dm.get("error"):
        L.append("  - DiffVG's worker: %s" % dm["error"])
    L.append("- reference image: DiffVG %d×%d samples; DiffVG gradient %d×%d samples (seed 0; seed 1 for its noise floor);"
             " timing: DiffVG %d×%d, ours %d×%d; median of %d runs after %d warm-up." %
             (args.ref_samples, args.ref_samples, args.grad_samples, args.grad_samples, args.time_samples,
              args.time_samples, args.ours_samples, args.ours_samples, args.runs, args.warmup))
    L.append("- loss for gradients: sum(W * composite), W ~ U(0,1) per pixel/channel (numpy seed %d)." % LOSS_SEED)
    if missing:
        L.append("- SVGs not found (skipped): %s" % ", ".join(missing))
    L.append("")
    L.append("## Image and gradient agreement")
    L.append("")
    L.append("| scene | shapes (DiffVG/ours) | ours vs DiffVG-%d²: mean \\|Δ\\| /255 | max \\|Δ\\| /255 | mean \\|Δα\\| /255 |"
             " DiffVG-%d² vs its %d²: mean \\|Δ\\| /255 | cos ∇geom | cos ∇fill | cos ∇stroke | DiffVG self-cos ∇geom / ∇fill / ∇stroke |" %
             (args.ref_samples, args.time_samples, args.ref_samples))
    L.append("|---|---|---|---|---|---|---|---|---|---|")
    notes = []
    for r in rows:
        d, o = r["diffvg"], r["ours"]
        if r.get("note"):
            notes.append(r["note"])
        na = "not available" if not ours_ok else ("ours error" if o.get("error") else "—")
        shapes = "%s/%s" % (d.get("shapes", "—"), o.get("shapes", "—") if ours_ok else "—")
        cos = r.get("cos", {})
        sc = r.get("d_self_cos", {})
        L.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["scene"] + (" [%d]" % len(notes) if r.get("note") else ""), shapes,
            _f(r.get("o_vs_ref_mean"), "%.3f", na),
            _f(r.get("o_vs_ref_max"), "%.1f", na),
            _f(r.get("alpha_mean_diff"), "%.3f", na),
            _f(r.get("d_fast_vs_ref_mean"), "%.3f", "DiffVG error" if d.get("error") else "—"),
            _f(cos.get("geom"), "%.4f", na), _f(cos.get("fill"), "%.4f", na if "cos" not in r else "—"),
            _f(cos.get("stroke"), "%.4f", na if "cos" not in r else "—"),
            " / ".join(_f(sc.get(k), "%.4f") for k in ("geom", "fill", "stroke"))))
    if notes:
        L.append("")
        for i, n in enumerate(notes):
            L.append("[%d] %s" % (i + 1, n))
    errs = [(r["scene"], who, r[who]["error"]) for r in rows for who in ("diffvg", "ours") if r[who].get("error")]
    if errs:
        L.append("")
        for s, who, e in errs:
            L.append("- %s, %s: `%s`" % (s, who, e.splitlines()[0][:300]))
    L.append("")
    if args.fd > 0:
        L.append("## Gradients against finite differences")
        L.append("")
        L.append("Up to %d geometry coordinates per scene (fixed random subset), central differences of the same loss:"
                 " DiffVG at %d×%d samples (seed 0, h = %g px), ours h = %g px. cos and relative error"
                 " ‖∇ − FD‖/‖FD‖ of each backend's analytic gradient against its own FD; the last columns:"
                 " cos(ours FD, DiffVG FD) (do the two forward functions change the same way?) and"
                 " cos(ours ∇, DiffVG FD)." % (args.fd, args.fd_samples, args.fd_samples, args.fd_h_diffvg, args.fd_h_ours))
        L.append("")
        L.append("| scene | DiffVG ∇ vs its FD: cos | rel err | DiffVG ∇ (seeds 0+1) vs FD: cos | ours ∇ vs its FD: cos | rel err |"
                 " cos(ours FD, DiffVG FD) | cos(ours ∇, DiffVG FD) |")
        L.append("|---|---|---|---|---|---|---|---|")
        for r in rows:
            o = r["ours"]
            na = "not available" if not ours_ok else ("ours error" if o.get("error") else "—")
            fdd, fdo = r.get("fd_diffvg", {}), r.get("fd_ours", {})
            L.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
                r["scene"], _f(fdd.get("cos"), "%.4f"), _f(fdd.get("rel"), "%.3f"), _f(fdd.get("cos_mean01"), "%.4f"),
                _f(fdo.get("cos"), "%.4f", na), _f(fdo.get("rel"), "%.3f", na),
                _f(r.get("fd_cross"), "%.4f", na), _f(r.get("fd_ours_grad_vs_diffvg_fd"), "%.4f", na)))
        L.append("")
    L.append("## Speed (ms per call, %d×%d)" % (args.size, args.size))
    L.append("")
    L.append("| scene | DiffVG fwd (%d²) | ours fwd (%d²) | fwd ratio DiffVG/ours | DiffVG fwd+bwd (%d²) | ours fwd+bwd (%d²) |"
             " fwd+bwd ratio | DiffVG fwd at %d² |" % (args.time_samples, args.ours_samples, args.time_samples,
                                                      args.ours_samples, args.ref_samples))
    L.append("|---|---|---|---|---|---|---|---|")
    for r in rows:
        d, o = r["diffvg"], r["ours"]
        na = "not available" if not ours_ok else ("ours error" if o.get("error") else "—")
        dfw, dfb = d.get("fwd_s"), d.get("fwdbwd_s")
        ofw, ofb = o.get("fwd_s"), o.get("fwdbwd_s")
        ms = lambda x: None if x is None else 1e3 * x  # noqa: E731
        L.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["scene"], _f(ms(dfw), "%.1f"), _f(ms(ofw), "%.1f", na), _f(dfw / ofw if dfw and ofw else None, "%.2f×", na),
            _f(ms(dfb), "%.1f"), _f(ms(ofb), "%.1f", na), _f(dfb / ofb if dfb and ofb else None, "%.2f×", na),
            _f(ms(d.get("ref_render_s")), "%.0f")))
    L.append("")
    L.append("Output conventions seen: DiffVG %s; ours %s." % (
        _conv(dm, rows, "diffvg"), _conv(om, rows, "ours") if ours_ok else "not available"))
    L.append("")
    return "\n".join(L)


def _conv(meta, rows, who):
    shape = None
    canv = []
    for r in rows:
        s = r[who]
        if s and "output_shape" in s and shape is None:
            shape = "apply() → %s %s" % ("×".join(map(str, s["output_shape"])), s["output_dtype"])
        if s and "svg_canvas" in s and "DiffVG's parse" not in r["scene"]:
            canv.append("%s %s" % (r["scene"], "×".join("%g" % v for v in s["svg_canvas"])))
    if shape is None:
        return "no output"
    return shape + ("; svg_to_scene canvas: " + ", ".join(canv) if canv else "")


if __name__ == "__main__":
    sys.exit(main())
