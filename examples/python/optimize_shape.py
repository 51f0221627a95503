#!/usr/bin/python3
"""The classic DiffVG demo with aniclipart.pydiffvg: fit a closed cubic path and its colour to a target image.

    /usr/bin/python3 examples/python/optimize_shape.py [--steps 100] [--out DIR]
"""
import argparse
import math
import os

import torch

import aniclipart.pydiffvg as pydiffvg

parser = argparse.ArgumentParser()
parser.add_argument("--steps", type=int, default=100)
parser.add_argument("--out", default="optimize_shape_out")
args = parser.parse_args()
os.makedirs(args.out, exist_ok=True)
W = H = 64


def render(shapes, groups):
    scene = pydiffvg.RenderFunction.serialize_scene(W, H, shapes, groups)
    img = pydiffvg.RenderFunction.apply(W, H, 2, 2, 0, None, *scene)
    return img[:, :, 3:4] * img[:, :, :3] + (1 - img[:, :, 3:4])  # over white


# The target: a red disc.
disc = pydiffvg.Circle(radius=torch.tensor(18.0), center=torch.tensor([36.0, 30.0]))
target = render([disc], [pydiffvg.ShapeGroup(torch.tensor([0]), torch.tensor([0.9, 0.1, 0.1, 1.0]))]).detach()

# The model: a closed path of 4 cubics around a smaller circle elsewhere, in grey.
angles = [2 * math.pi * i / 12 for i in range(12)]
points = torch.tensor([[24 + 10 * math.cos(a), 26 + 10 * math.sin(a)] for a in angles], requires_grad=True)
color = torch.tensor([0.5, 0.5, 0.5, 1.0], requires_grad=True)
path = pydiffvg.Path(torch.tensor([2, 2, 2, 2]), points, is_closed=True)
groups = [pydiffvg.ShapeGroup(torch.tensor([0]), color)]
optim = torch.optim.Adam([{"params": [points], "lr": 1.0}, {"params": [color], "lr": 0.02}])
for step in range(args.steps):
    optim.zero_grad()
    img = render([path], groups)
    loss = ((img - target) ** 2).mean()
    loss.backward()
    optim.step()
    with torch.no_grad():
        color.clamp_(0, 1)
    if step % 20 == 0 or step == args.steps - 1:
        print(f"step {step:4d}  loss {loss.item():.6f}")
pydiffvg.imwrite(target, os.path.join(args.out, "target.png"), gamma=1.0)
pydiffvg.imwrite(render([path], groups).detach(), os.path.join(args.out, "final.png"), gamma=1.0)
pydiffvg.save_svg(os.path.join(args.out, "final.svg"), W, H, [path], groups)
print("final loss", loss.item(), "; wrote", args.out)
