#!/usr/bin/env python3
"""Counts the pixels of a screenshot region that meet a condition, for the app tests.

    pixels.py count FILE WxH+X+Y CONDITION   -> how many pixels of the region meet it
    pixels.py box   FILE WxH+X+Y CONDITION   -> WxH+X+Y of those pixels within the region
                                                 (nothing when none do)

CONDITION is an ImageMagick -fx condition over r, g and b in [0, 1] (`&&`, `||`, `max`,
`min`, and an optional trailing `? 1 : 0`), the form tests/support/app_harness.sh writes
them in. ImageMagick interprets -fx once a pixel, 10 to 50 s a screenshot region on the
2-core CI machine, which made the app's window tests most of the Release suite's time;
this reads the region's bytes once (`convert ... ppm:-`) and tests each pixel in Python.
"""
import re
import subprocess
import sys


def condition(text):
    text = re.sub(r"\?\s*1\s*:\s*0\s*$", "", text.strip())
    text = text.replace("&&", " and ").replace("||", " or ")
    return eval("lambda r, g, b: bool(" + text + ")", {"max": max, "min": min})


def main():
    what, path, region, cond = sys.argv[1:5]
    m = re.fullmatch(r"(\d+)x(\d+)\+(\d+)\+(\d+)", region)
    if what not in ("count", "box") or not m:
        sys.exit("usage: pixels.py count|box FILE WxH+X+Y CONDITION")
    # One binary PPM of the crop (clipped to the image): "P6 W H 255" and the RGB bytes.
    ppm = subprocess.run(["convert", path, "-crop", region, "+repage", "-depth", "8", "ppm:-"],
                         check=True, capture_output=True).stdout
    # (A comment line may follow the magic number: "#xwdump" from an xwd screenshot.)
    header = re.match(rb"P6\s+(?:#[^\n]*\n\s*)*(\d+)\s+(\d+)\s+255\s", ppm)
    width = int(header.group(1))
    raw = ppm[header.end():]
    test = condition(cond)
    seen = {}
    n = 0
    x0 = y0 = None
    x1 = y1 = -1
    for i in range(0, len(raw) - 2, 3):
        key = raw[i:i + 3]
        hit = seen.get(key)
        if hit is None:
            hit = seen[key] = test(key[0] / 255.0, key[1] / 255.0, key[2] / 255.0)
        if hit:
            n += 1
            if what == "box":
                x, y = (i // 3) % width, (i // 3) // width
                x0 = x if x0 is None else min(x0, x)
                y0 = y if y0 is None else min(y0, y)
                x1, y1 = max(x1, x), max(y1, y)
    if what == "count":
        print(n)
    elif n:
        print(f"{x1 - x0 + 1}x{y1 - y0 + 1}+{x0}+{y0}")


if __name__ == "__main__":
    main()
