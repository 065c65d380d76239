#!/usr/bin/python3
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Measure thin opaque features of a scene's cloud layers (docs/look.md).

A layer's opaque pixels are those whose layer alpha exceeds 0.5; the thin
ones are those a 3×3 morphological opening (erosion, then dilation, by the
3×3 square) removes: slivers, threads and outlines narrower than three
pixels.  Two figures per layer, each over the opaque pixels:

* thin: the pixels the opening removes;
* threads: those of them in 8-connected groups of at least 20 pixels
  (slivers, hooks and outlines as long as a few texture cells; the grain of
  a thresholded texture's fringe comes in smaller groups).

    edges.py SCENE.json [SCENE.json ...] [--layer NAME] [--build DIR]
             [--res WxH] [--json OUT]

Every layer of ellipsoids (types `ellipsoids`, `cluster`, `field`, or a
heaped preset without a type) is measured unless --layer names some.
Pixels outside the image count as transparent for the erosion, so a cloud
cut by the frame keeps its cut edge.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import OpenImageIO as oiio

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
HEAPED = ("cumulus", "cumulonimbus")


def erode(mask):
    """3×3 erosion; outside the image is False."""
    p = np.pad(mask, 1, constant_values=False)
    h, w = mask.shape
    out = np.ones_like(mask)
    for dy in range(3):
        for dx in range(3):
            out &= p[dy:dy + h, dx:dx + w]
    return out


def dilate(mask):
    """3×3 dilation; outside the image is False."""
    p = np.pad(mask, 1, constant_values=False)
    h, w = mask.shape
    out = np.zeros_like(mask)
    for dy in range(3):
        for dx in range(3):
            out |= p[dy:dy + h, dx:dx + w]
    return out


def thin_mask(opaque):
    """The pixels of `opaque` that a 3×3 opening removes."""
    return opaque & ~dilate(erode(opaque))


THREAD_PIXELS = 20


def group_sizes(mask):
    """Sizes of the 8-connected groups of `mask`'s True pixels."""
    h, w = mask.shape
    seen = np.zeros_like(mask)
    sizes = []
    for y0, x0 in zip(*np.nonzero(mask)):
        if seen[y0, x0]:
            continue
        seen[y0, x0] = True
        stack, n = [(y0, x0)], 0
        while stack:
            y, x = stack.pop()
            n += 1
            for yy in range(max(0, y - 1), min(h, y + 2)):
                for xx in range(max(0, x - 1), min(w, x + 2)):
                    if mask[yy, xx] and not seen[yy, xx]:
                        seen[yy, xx] = True
                        stack.append((yy, xx))
        sizes.append(n)
    return sizes


def thin_fraction(alpha, threshold=0.5):
    """(thin / opaque, threads / opaque, opaque pixels) of a layer's alpha:
    the figures of the module's docstring."""
    opaque = np.asarray(alpha) > threshold
    n = int(opaque.sum())
    if n == 0:
        return float("nan"), float("nan"), 0
    thin = thin_mask(opaque)
    threads = sum(k for k in group_sizes(thin) if k >= THREAD_PIXELS)
    return float(thin.sum()) / n, float(threads) / n, n


def ellipsoid_layers(scene):
    out = []
    for l in scene.get("layers", []):
        t = l.get("type")
        if t in ("ellipsoids", "cluster", "field") or (
                t is None and l.get("preset") in HEAPED):
            out.append(l["name"])
    return out


def render(build, scene_path, res, out):
    cmd = [os.path.join(build, "tools", "gardner-composite",
                        "gardner-composite"), scene_path, "-q", "--type",
           "float", "-o", out]
    if res:
        cmd += ["--res", res]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True)
    if r.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd),
                                                   r.returncode, r.stderr))


def measure(build, scene_path, layers, res, work):
    with open(scene_path) as f:
        scene = json.load(f)
    names = layers or ellipsoid_layers(scene)
    exr = os.path.join(work, os.path.splitext(
        os.path.basename(scene_path))[0] + ".exr")
    render(build, scene_path, res, exr)
    buf = oiio.ImageBuf(exr)
    if buf.has_error:
        raise RuntimeError("%s: %s" % (exr, buf.geterror()))
    pix = buf.get_pixels(oiio.FLOAT)
    chans = list(buf.spec().channelnames)
    out = []
    for name in names:
        key = name + ".A"
        if key not in chans:
            raise RuntimeError("%s: no layer named %r (channels: %s)"
                               % (scene_path, name, ", ".join(chans)))
        thin, threads, n = thin_fraction(pix[..., chans.index(key)])
        out.append({"scene": os.path.basename(scene_path), "layer": name,
                    "opaque_pixels": n, "thin": thin, "threads": threads})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenes", nargs="+", help="scene files")
    ap.add_argument("--layer", action="append", default=[],
                    help="a layer to measure (repeatable); default: every "
                    "layer of ellipsoids")
    ap.add_argument("--build", default=os.environ.get(
        "GARDNER_BUILD_DIR", os.path.join(SOURCE, "build")))
    ap.add_argument("--res", help="override the scenes' resolution, WxH")
    ap.add_argument("--json", help="also write the figures to this file")
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="gardner-edges-")
    rows = []
    try:
        for s in args.scenes:
            rows += measure(args.build, s, args.layer, args.res, work)
    except RuntimeError as e:
        sys.exit("edges.py: %s" % e)
    finally:
        for f in os.listdir(work):
            os.unlink(os.path.join(work, f))
        os.rmdir(work)
    for r in rows:
        print("%-26s %-8s opaque %7d  thin %.4f  threads %.4f" % (
            r["scene"], r["layer"], r["opaque_pixels"], r["thin"],
            r["threads"]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
