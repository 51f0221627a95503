"""The aniclipart module: scenes, rendering, the rasterizer's gradients, rigging, ARAP, animations."""
import os
import subprocess

import pytest
import torch

import aniclipart as ac


def test_read_normalize_write_roundtrip(dancer):
    raw = ac.read_svg(dancer)
    s = ac.normalize(raw, canvas=256, max_segment=5)
    assert (s.width, s.height) == (256, 256)
    assert s.num_paths == 12 and s.point_count() > raw.point_count()  # long segments were split
    text = ac.write_svg(s)
    again = ac.read_svg(text)  # SVG text is read as text
    assert again.point_count() == s.point_count()
    assert torch.allclose(again.points(), s.points(), atol=1e-3)
    paths = s.paths()
    assert paths[0]["contours"] and {p["fill"]["kind"] for p in paths} >= {"solid", "gradient"}


def test_errors_are_python_exceptions_with_our_message(tmp_path):
    bad = tmp_path / "broken.svg"
    bad.write_text("<svg xmlns='http://www.w3.org/2000/svg'><path d='M 0 0 L")
    with pytest.raises(ValueError, match="broken.svg"):
        ac.read_svg(str(bad))
    with pytest.raises(ValueError, match="no-such-file.svg"):
        ac.read_svg(str(tmp_path / "no-such-file.svg"))
    with pytest.raises(ValueError, match="template"):
        ac.rig(str(bad.with_name("x.svg")), template="person")


def test_render_equals_the_cli_render(dancer, cli, tmp_path):
    ours = tmp_path / "ours.png"
    cli_png = tmp_path / "cli.png"
    subprocess.run([cli, "render", dancer, "-o", str(cli_png), "-w", "96", "-h", "96"], check=True)
    img = ac.render(ac.read_svg(dancer), 96, 96)
    assert img.shape == (96, 96, 4) and img.dtype == torch.float32
    ac._ext.write_png(str(ours), ac.to_rgba8(img))
    assert ours.read_bytes() == cli_png.read_bytes()


def test_tensors_cross_without_copies():
    t = torch.arange(12, dtype=torch.float64).reshape(6, 2)
    assert ac._ext._data_ptr(t) == t.data_ptr()
    view = t[2:]
    assert ac._ext._data_ptr(view) == view.data_ptr()


def _triangle():
    return ac.read_svg("<svg xmlns='http://www.w3.org/2000/svg' width='16' height='16'>"
                       "<path d='M 3 3 C 8 1 12 4 13 12 L 2 13 Z' fill='#c04020'/></svg>")


def test_rasterize_gradients_match_finite_differences_in_float64():
    s = _triangle()
    layout = ac.Layout(s, 16, 16)
    p0 = layout.points(s, "float64")
    c0 = layout.colors(s, "float64")
    w = torch.rand(16, 16, 4, dtype=torch.float64, generator=torch.Generator().manual_seed(3))

    def loss(p, c):
        return (ac.rasterize(layout, p, c) * w).sum()

    p = p0.clone().requires_grad_()
    c = c0.clone().requires_grad_()
    loss(p, c).backward()
    h = 1e-5
    for i in range(p0.shape[0]):
        for k in range(2):
            dp = torch.zeros_like(p0)
            dp[i, k] = h
            fd = (loss(p0 + dp, c0) - loss(p0 - dp, c0)) / (2 * h)
            assert abs(fd.item() - p.grad[i, k].item()) < 1e-5 * max(1.0, abs(fd.item())), (i, k)
    dc = torch.zeros_like(c0)
    dc[0, 1] = h
    fd = (loss(p0, c0 + dc) - loss(p0, c0 - dc)) / (2 * h)
    assert abs(fd.item() - c.grad[0, 1].item()) < 1e-6


def test_rasterize_batches_frames():
    s = _triangle()
    layout = ac.Layout(s, 16, 16)
    p = layout.points(s)
    frames = torch.stack([p, p + 1.5])
    out = ac.rasterize(layout, frames, layout.colors(s))
    assert out.shape == (2, 16, 16, 4)
    assert not torch.equal(out[0], out[1])
    assert torch.allclose(out[0], ac.rasterize(layout, p, layout.colors(s)))
    assert layout.layers == [(0, False)]


def test_rig_pose_and_rig_json(dancer, tmp_path):
    r = ac.rig(dancer)
    assert r.template == "human" and r.keypoints.shape == (13, 2) and len(r.bones) == 14
    assert r.names[0] == "head"
    assert r.layers[0]["faces"].dtype == torch.int64
    path = tmp_path / "rig.json"
    r.write(str(path))
    assert ac.Rig.read(str(path)).keypoints.tolist() == r.keypoints.tolist()
    none = ac.rig(dancer, template="none", max_area=60)
    assert none.template == "none"
    scene = ac.normalize(ac.read_svg(dancer))
    assert ac.rig(scene).keypoints.shape == (13, 2)  # a Scene in canvas pixels rigs too
    k = r.keypoints.clone()
    k[6] += torch.tensor([12.0, -9.0])
    d = r.deformer()
    posed = d.scene_points(k[None])
    rest = d.scene_points(r.keypoints[None])
    assert posed.shape == rest.shape and not torch.allclose(posed, rest)
    scenes = d.scenes(k[None])
    assert scenes[0].num_paths == 12
    assert torch.allclose(ac.deform(r, k), posed[0])


def test_arap_solve_is_differentiable():
    v = torch.tensor([[0, 0], [1, 0], [2, 0], [0, 1], [1, 1], [2, 1]], dtype=torch.float64)
    f = torch.tensor([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]])
    data = ac.arap_precompute(v, f, torch.tensor([0, 2, 5]))
    t0 = v[[0, 2, 5]].clone() + torch.tensor([[0.0, 0.0], [0.3, 0.2], [0.1, 0.4]], dtype=torch.float64)
    t = t0.clone().requires_grad_()
    out = ac.arap_solve(data, t)
    assert out.shape == (6, 2)
    w = torch.linspace(-1, 1, 12, dtype=torch.float64).reshape(6, 2)
    (out * w).sum().backward()
    h = 1e-6
    for i in range(3):
        for k in range(2):
            d = torch.zeros_like(t0)
            d[i, k] = h
            fd = (((ac.arap_solve(data, t0 + d) - ac.arap_solve(data, t0 - d)) * w).sum() / (2 * h)).item()
            assert abs(fd - t.grad[i, k].item()) < 1e-5
    with pytest.raises(ValueError):
        ac.arap_precompute(v, f, torch.tensor([0, 9]))


def test_animate_with_progress_export_eval_and_resume(dancer, tiny_model, tmp_path):
    opts = {"model": tiny_model, "frames": 4, "loop_count": 1, "steps": 3, "render_size": 64, "inter_dim": 16,
            "formats": ["gif"], "rig": {"max_area": 120}}
    seen = []
    out = tmp_path / "run"

    def progress(p):
        seen.append(p["step"])
        if p["step"] == 2 and len(seen) == 2:
            raise KeyboardInterrupt("stop here")

    with pytest.raises(KeyboardInterrupt):
        ac.animate(dancer, "a person dancing", str(out), opts, progress=progress)
    assert seen == [1, 2]
    assert (out / "checkpoint.json").exists()
    res = ac.resume(str(out))
    assert res["complete"] and res["steps_done"] == 3
    anim = ac.Animation.read(str(out / "anim.json"))
    assert anim.frames == 4
    assert anim.frame_keypoints().shape == (4, 13, 2)
    frames = anim.render(32, 32)
    assert frames.shape == (4, 32, 32, 4) and frames.dtype == torch.uint8
    files = anim.export(str(tmp_path / "a.lottie.json"))
    assert files and os.path.getsize(files[0]) > 100
    gif = tmp_path / "a.gif"
    anim.export(str(gif))
    assert gif.read_bytes()[:6] == b"GIF89a"
    m = ac.eval_motion(anim)
    assert m["frames"] == 4 and m["motion_vibrancy"] >= 0
    again = ac.eval_motion(str(out / "anim.json"))
    assert again == pytest.approx(m, rel=1e-6)
