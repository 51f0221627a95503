#!/usr/bin/python3
"""AniClipart's own rendering calls, unchanged but for the import: with aniclipart.pydiffvg (or the top-level
`pydiffvg` shim) they run without building DiffVG. This is the sequence of the official painter: read the
clipart into DiffVG shapes, serialize the scene, render with 2×2 samples, composite over white, a loss, backward,
an Adam step on the points.

    /usr/bin/python3 examples/python/aniclipart_rendering_excerpt.py [clipart.svg] [--steps 5]
"""
import argparse
import os

import torch

try:
    import pydiffvg  # the shim (scripts/install-python.sh --pydiffvg), or DiffVG itself
except ImportError:
    import aniclipart.pydiffvg as pydiffvg

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("clipart", nargs="?", default=os.path.join(here, "..", "clipart", "dancer.svg"))
parser.add_argument("--steps", type=int, default=5)
args = parser.parse_args()

device = torch.device("cuda" if torch.cuda.is_available() and pydiffvg.get_use_gpu() else "cpu")
canvas_width, canvas_height, shapes_init, shape_groups_init = pydiffvg.svg_to_scene(args.clipart)
parameters = []
for path in shapes_init:
    path.points.requires_grad = True
    parameters.append(path.points)
optimizer = torch.optim.Adam(parameters, lr=0.5)
target = torch.ones(canvas_height, canvas_width, 3, device=device) * torch.tensor([0.2, 0.6, 0.9])
for step in range(args.steps):
    optimizer.zero_grad()
    scene_args = pydiffvg.RenderFunction.serialize_scene(canvas_width, canvas_height, shapes_init, shape_groups_init)
    img = pydiffvg.RenderFunction.apply(canvas_width, canvas_height, 2, 2, 0, None, *scene_args)
    img = img[:, :, 3:4] * img[:, :, :3] + torch.ones(img.shape[0], img.shape[1], 3, device=device) * (1 - img[:, :, 3:4])
    loss = ((img - target) ** 2).mean()
    loss.backward()
    optimizer.step()
    print(f"step {step}: loss {loss.item():.6f}, pydiffvg from {pydiffvg.__name__}")
