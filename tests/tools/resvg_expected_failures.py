#!/usr/bin/python3
"""Rewrites tests/data/resvg-expected-failures.txt from a run of raster_resvg_suite_tests.

usage: raster_resvg_suite_tests --gtest_brief=1 > run.txt; tests/tools/resvg_expected_failures.py run.txt
Keeps the reason of every case already listed, and gives new failures the reason of their
category's feature (edit those by hand when the cause is more specific).
"""
import re
import sys
from pathlib import Path

LIST = Path(__file__).resolve().parents[1] / "data" / "resvg-expected-failures.txt"
CATEGORY_REASON = {
    "masking/clipPath": "clipPath", "masking/clip": "the CSS clip property", "masking/clip-rule": "clip-rule",
    "masking/mask": "mask", "paint-servers/pattern": "pattern paint servers", "painting/marker": "markers",
    "painting/paint-order": "paint-order", "structure/image": "the image element",
    "structure/transform-origin": "transform-origin", "filters/feGaussianBlur": "filters",
    "filters/feOffset": "filters", "filters/feFlood": "filters", "filters/feMerge": "filters",
    "structure/switch": "switch", "structure/systemLanguage": "systemLanguage",
}


def reason_for(key, old):
    if key in old:
        return old[key]
    if "text" in key or "tspan" in key or "tref" in key:
        return "text is not rendered"
    if "pattern" in key:
        return "pattern paint servers"
    category = key.rsplit("/", 1)[0]
    return CATEGORY_REASON.get(category, "to analyse")


def main():
    old = {}
    if LIST.exists():
        for line in LIST.read_text().splitlines():
            if line and not line.startswith("#"):
                key, _, why = line.partition("#")
                old[key.strip()] = why.strip()
    failed = []
    for line in Path(sys.argv[1]).read_text().splitlines():
        m = re.match(r"([a-z-]+/[A-Za-z-]+/\S+): mean \|Δ\| = (\S+)/255", line.strip())
        if m:
            failed.append((m.group(1), float(m.group(2))))
        m = re.match(r"(\S+) now passes", line.strip())
        if m:
            old.pop(m.group(1), None)
    keys = sorted(set(old) | {k for k, _ in failed})
    header = ("# resvg suite cases that fail today (mean |Δ| > 1/255 against resvg's reference), with the\n"
              "# reason. Read by tests/raster/resvg_suite_test.cpp; rewritten by\n"
              "# tests/tools/resvg_expected_failures.py from a test run.\n")
    LIST.write_text(header + "".join(f"{k}  # {reason_for(k, old)}\n" for k in keys))
    print(f"{len(keys)} expected failures written to {LIST}")


if __name__ == "__main__":
    main()
