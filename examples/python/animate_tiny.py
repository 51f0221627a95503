#!/usr/bin/python3
"""Animate a clipart from Python with a progress callback, then export and score it.

    /usr/bin/python3 examples/python/animate_tiny.py --model ../shared/fixtures/tiny-t2v [--steps 4]
        [clipart.svg] [--out DIR]

With the tiny random test model the motion is meaningless (a smoke run); give the real
ali-vilab/text-to-video-ms-1.7b folder for a real animation (and --steps 500 --frames 24 --render-size 256).
"""
import argparse
import os
import time

import aniclipart as ac

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("clipart", nargs="?", default=os.path.join(here, "..", "clipart", "dancer.svg"))
parser.add_argument("--model", required=True)
parser.add_argument("--prompt", default="a person dancing")
parser.add_argument("--steps", type=int, default=4)
parser.add_argument("--frames", type=int, default=4)
parser.add_argument("--render-size", type=int, default=64)
parser.add_argument("--out", default="animate_tiny_out")
args = parser.parse_args()

t0 = time.time()


def progress(p):
    print(f"step {p['step']:4d}/{args.steps}  loss {p['loss']:.3f}  t {p['t']}  ({time.time() - t0:.1f} s)")


result = ac.animate(args.clipart, args.prompt, args.out,
                    {"model": args.model, "steps": args.steps, "frames": args.frames, "loop_count": 1,
                     "render_size": args.render_size, "formats": ["gif", "lottie"]},
                    progress=progress)
print("outputs:", result["outputs"])
anim = ac.Animation.read(os.path.join(args.out, "anim.json"))
anim.export(os.path.join(args.out, "animation.html"))
print("motion metrics:", ac.eval_motion(anim))
