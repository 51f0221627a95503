"""aniclipart.pydiffvg: DiffVG's API and conventions on aniclipart's rasterizer."""
import os
import subprocess
import sys

import pytest
import torch

import aniclipart as ac
import aniclipart.pydiffvg as pydiffvg


def render(w, h, shapes, groups, bg=None):
    args = pydiffvg.RenderFunction.serialize_scene(w, h, shapes, groups)
    return pydiffvg.RenderFunction.apply(w, h, 2, 2, 0, bg, *args)


def over_white(img):
    a = img[..., 3:4]
    return img[..., :3] * a + (1 - a)


def test_shapes_render_where_they_are():
    circle = pydiffvg.Circle(radius=torch.tensor(6.0), center=torch.tensor([16.0, 16.0]))
    rect = pydiffvg.Rect(p_min=torch.tensor([2.0, 2.0]), p_max=torch.tensor([8.0, 10.0]))
    ell = pydiffvg.Ellipse(radius=torch.tensor([5.0, 2.0]), center=torch.tensor([24.0, 6.0]))
    poly = pydiffvg.Polygon(torch.tensor([[20.0, 24.0], [30.0, 24.0], [25.0, 30.0]]), True)
    groups = [pydiffvg.ShapeGroup(torch.tensor([i]), torch.tensor([1.0, 0.0, 0.0, 1.0])) for i in range(4)]
    img = render(32, 32, [circle, rect, ell, poly], groups)
    assert img.shape == (32, 32, 4) and img.dtype == torch.float32
    a = img[..., 3]
    assert a[16, 16] == 1 and a[5, 5] == 1 and a[6, 24] == 1 and a[26, 25] == 1
    assert a[0, 31] == 0 and a[30, 2] == 0
    # Areas: exact coverage.
    assert abs(a[:, :9].sum().item() - 6 * 8) < 1e-3           # the rectangle alone in those columns
    # The curves are flattened to within 0.02 px (inscribed chords): about perimeter × 0.013 px² less.
    assert abs(render(32, 32, [circle], groups[:1])[..., 3].sum().item() - 3.14159265 * 36) < 0.6
    # Straight (not premultiplied) colour, DiffVG's convention.
    half = render(32, 32, [rect], [pydiffvg.ShapeGroup(torch.tensor([0]), torch.tensor([0.2, 0.4, 0.6, 0.5]))])
    assert torch.allclose(half[5, 5], torch.tensor([0.2, 0.4, 0.6, 0.5]), atol=1e-6)


def test_path_segment_kinds_and_closing():
    # A closed path of a line, a quadratic and a cubic: 1 + 2 + 3 = 6 points, the first not repeated.
    pts = torch.tensor([[4.0, 4.0], [28.0, 4.0], [30.0, 16.0], [28.0, 28.0], [16.0, 34.0], [8.0, 20.0]])
    path = pydiffvg.Path(torch.tensor([0, 1, 2]), pts, is_closed=True)
    img = render(32, 32, [path], [pydiffvg.ShapeGroup(torch.tensor([0]), torch.tensor([0.0, 0.0, 1.0, 1.0]))])
    assert img[16, 16, 3] == 1 and img[1, 1, 3] == 0
    with pytest.raises(ValueError, match="need 6 points"):
        pydiffvg.Path(torch.tensor([0, 1, 2]), pts[:5], is_closed=True)
    with pytest.raises(ValueError, match="per-point stroke widths"):
        pydiffvg.Path(torch.tensor([0]), pts[:2], False, stroke_width=torch.tensor([1.0, 2.0]))


def test_strokes_use_the_half_width():
    line = pydiffvg.Path(torch.tensor([0]), torch.tensor([[4.0, 16.0], [28.0, 16.0]]), False,
                         stroke_width=torch.tensor(2.0))
    img = render(32, 32, [line], [pydiffvg.ShapeGroup(torch.tensor([0]), None,
                                                      stroke_color=torch.tensor([0.0, 0.0, 0.0, 1.0]))])
    a = img[..., 3]
    assert a[16, 16] == 1 and a[13, 16] == 0.0 or a[13, 16] < 0.01  # 4 px wide: rows 14..17
    assert abs(a[:, 10].sum().item() - 4.0) < 1e-3


def test_render_size_other_than_canvas_scales_the_scene():
    rect = pydiffvg.Rect(p_min=torch.tensor([0.0, 0.0]), p_max=torch.tensor([8.0, 8.0]))
    g = [pydiffvg.ShapeGroup(torch.tensor([0]), torch.tensor([0.0, 1.0, 0.0, 1.0]))]
    args = pydiffvg.RenderFunction.serialize_scene(16, 16, [rect], g)
    big = pydiffvg.RenderFunction.apply(64, 64, 4, 4, 7, None, *args)
    assert abs(big[..., 3].sum().item() - 32 * 32) < 1e-2


def test_gradients_reach_points_colours_and_shape_parameters():
    pts = torch.tensor([[6.0, 6.0], [26.0, 8.0], [20.0, 26.0]], requires_grad=True)
    color = torch.tensor([0.8, 0.2, 0.1, 1.0], requires_grad=True)
    radius = torch.tensor(4.0, requires_grad=True)
    center = torch.tensor([10.0, 22.0], requires_grad=True)
    shapes = [pydiffvg.Polygon(pts, True), pydiffvg.Circle(radius, center)]
    groups = [pydiffvg.ShapeGroup(torch.tensor([0]), color),
              pydiffvg.ShapeGroup(torch.tensor([1]), torch.tensor([0.0, 0.0, 1.0, 1.0]))]
    img = render(32, 32, shapes, groups)
    target = torch.zeros(32, 32, 3)
    loss = ((over_white(img) - target) ** 2).mean()
    loss.backward()
    for t in (pts, color, radius, center):
        assert t.grad is not None and torch.isfinite(t.grad).all() and t.grad.abs().sum() > 0
    # d L / d radius against central differences, for a loss linear in the image (the curves' flattening adapts
    # to the radius, so the difference quotient carries a little noise of its own).
    w = torch.rand(32, 32, 3, generator=torch.Generator().manual_seed(5))

    def f(r, keep_graph=False):
        s = [pydiffvg.Polygon(pts.detach(), True), pydiffvg.Circle(r, center.detach())]
        gs = [pydiffvg.ShapeGroup(torch.tensor([0]), color.detach()), groups[1]]
        return (over_white(render(32, 32, s, gs)) * w).sum()

    r = torch.tensor(4.0, requires_grad=True)
    f(r).backward()
    h = 0.05
    fd = (f(torch.tensor(4.0 + h)) - f(torch.tensor(4.0 - h))).item() / (2 * h)
    assert abs(fd - r.grad.item()) < 3e-2 * abs(fd), (fd, r.grad.item())


def test_even_odd_holes_and_transforms():
    outer = pydiffvg.Rect(p_min=torch.tensor([2.0, 2.0]), p_max=torch.tensor([30.0, 30.0]))
    inner = pydiffvg.Rect(p_min=torch.tensor([10.0, 10.0]), p_max=torch.tensor([22.0, 22.0]))
    g = pydiffvg.ShapeGroup(torch.tensor([0, 1]), torch.tensor([0.0, 0.0, 0.0, 1.0]), use_even_odd_rule=True)
    img = render(32, 32, [outer, inner], [g])
    assert img[16, 16, 3] == 0 and img[5, 5, 3] == 1
    shift = torch.tensor([[1.0, 0.0, 4.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    moved = render(32, 32, [inner], [pydiffvg.ShapeGroup(torch.tensor([0]), torch.tensor([0.0, 0.0, 0.0, 1.0]),
                                                         shape_to_canvas=shift)])
    assert moved[16, 12, 3] == 0 and moved[16, 24, 3] == 1


def test_a_groups_stroke_is_painted_under_its_fill_as_in_diffvg():
    rect = pydiffvg.Rect(p_min=torch.tensor([8.0, 8.0]), p_max=torch.tensor([24.0, 24.0]), stroke_width=torch.tensor(2.0))
    g = pydiffvg.ShapeGroup(torch.tensor([0]), torch.tensor([0.0, 0.0, 1.0, 1.0]),
                            stroke_color=torch.tensor([1.0, 0.0, 0.0, 1.0]))
    img = render(32, 32, [rect], [g])
    assert torch.allclose(img[16, 9], torch.tensor([0.0, 0.0, 1.0, 1.0]))   # inside the edge: the fill covers the stroke
    assert torch.allclose(img[16, 6], torch.tensor([1.0, 0.0, 0.0, 1.0]))   # outside: the stroke's outer half


def test_svg_to_scene_uses_user_units_and_closes_filled_paths(tmp_path):
    f = tmp_path / "pt.svg"
    f.write_text("<svg xmlns='http://www.w3.org/2000/svg' width='150pt' height='75pt'>"
                 "<path d='M 10 10 L 100 10 L 100 60' fill='#00f' stroke='#000' stroke-width='4'/></svg>")
    w, h, shapes, groups = pydiffvg.svg_to_scene(str(f))
    assert (w, h) == (150, 75)  # units stripped, as DiffVG does
    assert torch.allclose(shapes[0].points[0], torch.tensor([10.0, 10.0]), atol=1e-4)
    assert shapes[0].is_closed  # filled: closed
    assert abs(float(shapes[0].stroke_width) - 2.0) < 1e-5  # the half-width, in user units


def test_svg_to_scene_leaves_images_out_with_a_warning_as_diffvg(tmp_path):
    pic = ("iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg==")
    f = tmp_path / "img.svg"
    f.write_text("<svg xmlns='http://www.w3.org/2000/svg' width='20' height='20'>"
                 f"<image id='photo' width='10' height='10' href='data:image/png;base64,{pic}'/>"
                 "<rect x='12' y='12' width='5' height='5' fill='red'/></svg>")
    with pytest.warns(UserWarning, match="photo"):
        w, h, shapes, groups = pydiffvg.svg_to_scene(str(f))
    # The picture's rectangle has no colour (not a black box); the rectangle after it is kept.
    assert groups[0].fill_color is None and groups[0].stroke_color is None
    assert groups[-1].fill_color is not None
    # Our own renderer draws the picture.
    img = ac.render(ac.read_svg(str(f)), 20, 20)
    assert img[5, 5, 3].item() > 0.4  # the 1 × 1 picture is half transparent


def test_unsupported_features_raise_clearly():
    with pytest.raises(NotImplementedError, match="sdf"):
        pydiffvg.RenderFunction.serialize_scene(8, 8, [], [], output_type=pydiffvg.OutputType.sdf)
    with pytest.raises(NotImplementedError, match="box pixel filter"):
        pydiffvg.RenderFunction.serialize_scene(8, 8, [], [], filter=pydiffvg.PixelFilter(pydiffvg.FilterType.tent))
    with pytest.raises(NotImplementedError, match="prefiltering"):
        pydiffvg.RenderFunction.serialize_scene(8, 8, [], [], use_prefiltering=True)


def test_svg_to_scene_matches_our_render_and_save_svg_round_trips(dancer, tmp_path):
    w, h, shapes, groups = pydiffvg.svg_to_scene(dancer)
    assert (w, h) == (512, 512)  # DiffVG's canvas: the viewBox size (the document is 256 px)
    img = render(w, h, shapes, groups)
    ref = ac.render(ac.read_svg(dancer), w, h)
    ref_white = ref[..., :3] + (1 - ref[..., 3:4])
    assert (over_white(img) - ref_white).abs().mean().item() * 255 < 0.5
    out = tmp_path / "saved.svg"
    pydiffvg.save_svg(str(out), w, h, shapes, groups)
    w2, h2, shapes2, groups2 = pydiffvg.svg_to_scene(str(out))
    assert len(groups2) == len(groups)
    again = render(w2, h2, shapes2, groups2)
    assert (over_white(again) - over_white(img)).abs().mean().item() * 255 < 1.0


def test_aniclipart_style_optimisation_loop(dancer):
    """The official code's rendering calls, unchanged: svg_to_scene → serialize_scene → apply(w, h, 2, 2, 0,
    None, *args) → composite over white → loss → backward → Adam."""
    canvas_width, canvas_height, shapes, shape_groups = pydiffvg.svg_to_scene(dancer)
    points = [s.points.requires_grad_(True) for s in shapes]
    target = torch.ones(canvas_height, canvas_width, 3)
    optim = torch.optim.Adam(points, lr=0.5)
    losses = []
    for _ in range(3):
        optim.zero_grad()
        scene_args = pydiffvg.RenderFunction.serialize_scene(canvas_width, canvas_height, shapes, shape_groups)
        img = pydiffvg.RenderFunction.apply(canvas_width, canvas_height, 2, 2, 0, None, *scene_args)
        img = img[:, :, 3:4] * img[:, :, :3] + torch.ones(img.shape[0], img.shape[1], 3) * (1 - img[:, :, 3:4])
        loss = ((img - target) ** 2).mean()
        loss.backward()
        optim.step()
        losses.append(loss.item())
    assert losses[-1] < losses[0]


def test_devices_and_helpers(tmp_path):
    assert pydiffvg.get_use_gpu() is False and pydiffvg.get_device().type == "cpu"
    if not (torch.cuda.is_available() and ac.has_cuda_kernels()):
        with pytest.raises(RuntimeError, match="CUDA"):
            pydiffvg.set_use_gpu(True)
    pydiffvg.set_print_timing(False)
    img = torch.rand(8, 8, 4)
    pydiffvg.imwrite(img, str(tmp_path / "x.png"), gamma=1.0)
    assert (tmp_path / "x.png").read_bytes()[:4] == b"\x89PNG"


def test_top_level_pydiffvg_shim():
    import os
    shim = os.path.join(os.path.dirname(os.path.dirname(ac.__file__)), "shim")
    code = "import pydiffvg, aniclipart.pydiffvg as a; assert pydiffvg.RenderFunction is a.RenderFunction; print('ok')"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([shim, os.path.dirname(os.path.dirname(ac.__file__))]))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.stdout.strip() == "ok", out.stderr


def test_the_examples_run(dancer, tiny_model, tmp_path):
    import pathlib
    ex = pathlib.Path(dancer).parents[1] / "python"
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(ac.__file__)))
    runs = [[str(ex / "optimize_shape.py"), "--steps", "40", "--out", str(tmp_path / "opt")],
            [str(ex / "rig_and_pose.py"), "--out", str(tmp_path / "pose")],
            [str(ex / "animate_tiny.py"), "--model", tiny_model, "--steps", "2", "--out", str(tmp_path / "anim")],
            [str(ex / "aniclipart_rendering_excerpt.py"), "--steps", "3"]]
    for argv in runs:
        out = subprocess.run([sys.executable] + argv, env=env, capture_output=True, text=True, cwd=tmp_path)
        assert out.returncode == 0, (argv, out.stdout[-2000:], out.stderr[-2000:])
    assert (tmp_path / "opt" / "final.png").exists() and (tmp_path / "pose" / "posed.svg").exists()
    assert (tmp_path / "anim" / "animation.html").exists()


def test_edges_on_whole_pixels_get_their_gradient():
    # An axis-aligned rectangle at integer corners: every edge lies on a pixel boundary.
    a = torch.tensor([4.0, 4.0], requires_grad=True)
    b = torch.tensor([20.0, 24.0], requires_grad=True)
    g = [pydiffvg.ShapeGroup(torch.tensor([0]), torch.tensor([1.0, 0.0, 0.0, 0.5]))]
    img = render(32, 32, [pydiffvg.Rect(a, b)], g)
    img[..., 3].sum().backward()  # = 0.5 · area: ∂/∂p_max = 0.5 · (height, width)
    assert torch.allclose(b.grad, torch.tensor([10.0, 8.0]), atol=1e-4)
    assert torch.allclose(a.grad, torch.tensor([-10.0, -8.0]), atol=1e-4)


def test_stroke_width_gradient():
    # A horizontal round-capped line of length L, half-width w: area 2wL + πw², ∂area/∂w = 2L + 2πw.
    w = torch.tensor(2.0, requires_grad=True)
    line = pydiffvg.Path(torch.tensor([0]), torch.tensor([[4.3, 16.4], [27.7, 16.4]]), False, stroke_width=w)
    g = [pydiffvg.ShapeGroup(torch.tensor([0]), None, stroke_color=torch.tensor([0.0, 0.0, 0.0, 1.0]))]
    img = render(32, 32, [line], g)
    assert abs(img[..., 3].sum().item() - (2 * 2.0 * 23.4 + 3.14159265 * 4)) < 0.3
    img[..., 3].sum().backward()
    want = 2 * 23.4 + 2 * 3.14159265 * 2.0
    assert abs(w.grad.item() - want) < 0.02 * want, (w.grad.item(), want)


def test_gradient_stop_gradients():
    # A linear gradient across a canvas-filling rect: red(x) = r0 (1 − t) + r1 t at pixel centres, t = (x + ½)/32.
    stops = torch.tensor([[1.0, 0.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]], requires_grad=True)
    grad_paint = pydiffvg.LinearGradient(torch.tensor([0.0, 0.0]), torch.tensor([32.0, 0.0]), torch.tensor([0.0, 1.0]), stops)
    rect = pydiffvg.Rect(p_min=torch.tensor([0.0, 0.0]), p_max=torch.tensor([32.0, 32.0]))
    img = render(32, 32, [rect], [pydiffvg.ShapeGroup(torch.tensor([0]), grad_paint)])
    assert img[5, 0, 0] > 0.9 and img[5, 31, 2] > 0.9
    img[..., 0].sum().backward()
    assert abs(stops.grad[0, 0].item() - 512.0) < 1.0, stops.grad   # Σ (1 − t) over 32 × 32 pixels
    assert abs(stops.grad[1, 0].item() - 512.0) < 1.0, stops.grad
    assert abs(stops.grad[0, 2].item()) < 1e-3                       # blue does not reach the red channel
