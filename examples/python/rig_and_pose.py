#!/usr/bin/python3
"""Rig a clipart automatically, raise its right wrist with ARAP, write the posed SVG and a PNG.

    /usr/bin/python3 examples/python/rig_and_pose.py [clipart.svg] [--out DIR]
"""
import argparse
import os

import torch

import aniclipart as ac

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("clipart", nargs="?", default=os.path.join(here, "..", "clipart", "dancer.svg"))
parser.add_argument("--out", default="rig_and_pose_out")
args = parser.parse_args()
os.makedirs(args.out, exist_ok=True)

rig = ac.rig(args.clipart)  # the person template when the figure has a person's layout
print(rig)
for name, (x, y) in zip(rig.names or [""] * len(rig.keypoints), rig.keypoints.tolist()):
    print(f"  {name or '-':15s} ({x:6.1f}, {y:6.1f})")
rig.write(os.path.join(args.out, "rig.json"))

targets = rig.keypoints.clone()
wrist = rig.names.index("right_wrist") if "right_wrist" in rig.names else len(targets) - 1
targets[wrist] += torch.tensor([10.0, -30.0])
posed = rig.deformer("arap").scenes(targets[None])[0]
with open(os.path.join(args.out, "posed.svg"), "w") as f:
    f.write(ac.write_svg(posed))
ac._ext.write_png(os.path.join(args.out, "posed.png"), ac.to_rgba8(ac.render(posed, 256, 256)))
print("wrote", os.path.join(args.out, "posed.svg"), "and posed.png")
