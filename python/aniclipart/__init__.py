"""aniclipart: clipart animation with text-to-video priors, from Python.

Everything runs in aniclipart's C++ library; torch tensors cross without copies and autograd works through
the rasterizer and ARAP. Units: canvas pixels (x right, y down); colours straight RGBA in [0, 1].

    import aniclipart as ac
    scene = ac.normalize(ac.read_svg("dancer.svg"))         # 256 x 256 canvas
    image = ac.render(scene, 256, 256)                        # [H, W, 4] float32, premultiplied
    rig = ac.rig("dancer.svg")                                # keypoints, bones, meshes
    posed = rig.deformer().scenes(targets[None])              # ARAP
    result = ac.animate("dancer.svg", "a person dancing", "out/", {"model": "...", "steps": 500})

`aniclipart.pydiffvg` is a drop-in for DiffVG's `pydiffvg` (see its docstring).
"""
import torch  # noqa: F401  (loads LibTorch and its Python bindings before the extension)

from . import _aniclipart as _ext
from ._aniclipart import (Animation, ARAPData, Deformer, Layout, Scene, arap_precompute, arap_solve,
                          has_cuda_kernels, normalize, read_svg, scene_from_specs, to_rgba8, write_svg)

__all__ = ["Animation", "ARAPData", "Deformer", "Layout", "Rig", "Scene", "animate", "arap_precompute",
           "arap_solve", "eval_motion", "has_cuda_kernels", "normalize", "rasterize", "read_svg", "render",
           "resume", "rig", "to_rgba8", "write_svg"]


def render(scene, width=0, height=0, background=None):
    """Renders `scene` to a [H, W, 4] float32 premultiplied RGBA tensor (values in [0, 1]).

    width/height 0 keep the scene's own size (one given: the other follows the aspect), as
    `aniclipart render` does; background is an (r, g, b, a) tuple or None (transparent)."""
    return _ext.render(scene, int(width), int(height), background)


def rasterize(layout, points, colors):
    """Differentiable rasterization (exact box-filter coverage).

    layout: Layout(scene, width, height); points: [F, N, 2] or [N, 2] output pixels (layout.points(scene)
    gives the scene's own); colors: [L, 4] straight RGBA, one row per layout.layers entry. Both float32 or
    both float64 on one device. Returns [F, H, W, 4] (or [H, W, 4]) premultiplied RGBA; gradients flow to
    points and colors."""
    return _ext.rasterize(layout, points, colors)


class Rig:
    """A rig: keypoints [K, 2] float64, bones [(i, j)], names, template, per-layer meshes
    (vertices [V, 2] float64, faces [F, 3] int64, keypoint_vertices), warnings and notes; `rig_json` is the
    document `aniclipart rig` writes (animate --rig reads it)."""

    def __init__(self, data):
        self._d = data
        for k, v in data.items():
            setattr(self, k, v)

    @staticmethod
    def from_json(text):
        return Rig(_ext.rig_from_json(text))

    @staticmethod
    def read(path):
        with open(path) as f:
            return Rig.from_json(f.read())

    def to_json(self):
        return self.rig_json

    def write(self, path):
        with open(path, "w") as f:
            f.write(self.rig_json)

    def deformer(self, method="arap", handle_weight=3000.0):
        """The rig's meshes precomputed for posing: .scene_points(k) / .layers(k) / .scenes(k) with
        keypoints k of shape [Q, K, 2] (differentiable w.r.t. k)."""
        return Deformer(self.rig_json, method, handle_weight)

    def __repr__(self):
        return f"<aniclipart.Rig {len(self.names) or self.keypoints.shape[0]} keypoints, {len(self.bones)} bones, template {self.template}>"


def rig(source, template="auto", max_area=30.0, min_angle=20.0, rho=0.75, canvas=256.0, subdivide=True,
        keypoints="", skeleton="", layers=""):
    """Rigs a clipart: `source` is a file path (SVG or PNG, normalized onto the canvas as `aniclipart rig`
    does) or a Scene already in canvas pixels. template: auto | human | none. Returns a Rig."""
    if isinstance(source, Scene):
        return Rig(_ext.rig_scene(source, template, max_area, min_angle, rho, subdivide))
    return Rig(_ext.rig_file(str(source), template, max_area, min_angle, rho, canvas, subdivide,
                             str(keypoints), str(skeleton), str(layers)))


def deform(rig_, keypoints, method="arap"):
    """The clipart's path points [Q, P, 2] for keypoint targets [Q, K, 2] (or [K, 2]); differentiable."""
    k = keypoints if keypoints.dim() == 3 else keypoints.unsqueeze(0)
    out = rig_.deformer(method).scene_points(k)
    return out if keypoints.dim() == 3 else out[0]


def animate(input, prompt, output, options=None, progress=None, stop_after=-1):
    """Runs `aniclipart animate` into the run folder `output` and returns {steps_done, complete, outputs}.

    options: the keys of the run's config.json (docs/animate.md), e.g. {"model": DIR, "frames": 24,
    "steps": 500, "seed": 1000, "loss": "video-sds", "render_size": 256, "formats": ["gif", "lottie"]}.
    progress: called with {step, loss, guidance, skeleton, t, lr} after every step; raising in it stops
    the run (resumable with aniclipart.resume) and re-raises."""
    return _ext.animate(str(input), prompt, str(output), dict(options or {}), progress, int(stop_after))


def resume(output, stop_after=-1):
    """Continues the run folder `output` from its checkpoint."""
    return _ext.resume(str(output), int(stop_after))


def eval_motion(animation):
    """Motion vibrancy, temporal consistency and geometric deviation of an Animation (or anim.json path)."""
    if not isinstance(animation, Animation):
        animation = Animation.read(str(animation))
    return _ext.eval_motion(animation)
