#!/usr/bin/python3
"""Rewrites tests/data/resvg-expected-failures.txt from a run of raster_resvg_suite_tests.

usage: ANICLIPART_RESVG_ALL=1 raster_resvg_suite_tests --gtest_brief=1 > run.txt
       tests/tools/resvg_expected_failures.py run.txt
The reason of each case: the feature still missing, or how much the render differs.
"""
import re
import sys
from pathlib import Path

LIST = Path(__file__).resolve().parents[1] / "data" / "resvg-expected-failures.txt"
NOT_IMPLEMENTED = {}
COMPLEX_TRANSFORM = "filter under a rotation or skew: blurred and offset along the canvas axes"


def reason_for(key, mad, text):
    """Why a case fails: the missing feature, or what the render differs by (with hints)."""
    category = key.rsplit("/", 1)[0]
    if category in NOT_IMPLEMENTED:
        return NOT_IMPLEMENTED[category]
    how = "refused: " + re.sub(r"^.*?\.svg: ", "", text) if mad < 0 else f"differs by {mad:.2f}/255"
    if "text" in key or "tspan" in key or "tref" in key or "font" in key:
        return f"text layout or font features ({how})"
    if "image" in key:
        return f"uses an image ({how})"
    if key.startswith("filters/") and key.endswith("complex-transform"):
        return f"{COMPLEX_TRANSFORM} ({how})"
    if "stdDeviation" in key:
        return f"blur kernel (SVG's box blurs / sampled Gaussian, resvg an IIR filter) ({how})"
    if "filter" in key:
        return f"uses a filter ({how})"
    return how


def main():
    failed = []
    for line in Path(sys.argv[1]).read_text().splitlines():
        m = re.match(r"([a-z-]+/[A-Za-z-]+/\S+): mean \|Δ\| = (\S+)/255(.*)", line.strip())
        if m:
            failed.append((m.group(1), float(m.group(2)), m.group(3).strip(" ()")))
    header = ("# resvg suite cases that fail today (mean |Δ| > 1/255 against resvg's reference), with the\n"
              "# reason. Read by tests/raster/resvg_suite_test.cpp; rewritten by\n"
              "# tests/tools/resvg_expected_failures.py from a run of the test with an empty list\n"
              "# (ANICLIPART_RESVG_ALL=1), which reports every failing case.\n")
    LIST.write_text(header + "".join(f"{k}  # {reason_for(k, mad, text)}\n" for k, mad, text in sorted(failed)))
    print(f"{len(failed)} expected failures written to {LIST}")


if __name__ == "__main__":
    main()
