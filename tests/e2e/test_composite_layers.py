# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: the multi-layer EXR of gardner-composite, on the built-in
default scene (a sky plane and a cumulus group of ellipsoids) at a small
resolution.

* each layer's <layer>.R/G/B/A equals a render of that layer alone, and a
  lone layer's composite is that layer over the background, the gradient
  computed here from the scene's numbers;
* the composite is cumulus over cirrus over the background (the cumulus is
  below the cirrus plane, so nearer along every ray);
* same pixels for any thread count; --samples N is deterministic too;
* --type half stores the float values rounded to half, Z stays float;
* the shipped example scenes all render.
"""

import glob
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_layers")

W, H = 128, 72
RES = "%dx%d" % (W, H)

r = ce.composite("--print-default-scene")
t.check("--print-default-scene exits 0", r.rc == 0, r)
default = json.loads(r.out)
names = [l["name"] for l in default["layers"]]
t.check("the default scene has a ground, a plane and an ellipsoid layer",
        sorted(l["type"] for l in default["layers"]) == ["ellipsoids",
                                                          "ground", "plane"],
        names)


def render(name, scene, *extra):
    r, img = ce.render(t, scene, name, "--type", "float", "--res", RES,
                       *extra)
    t.check("%s: render exits 0" % name, r.rc == 0, r)
    return img


full = render("full.exr", default)
if full is not None:
    expected_channels = (["R", "G", "B", "A"]
                         + ["%s.%s" % (n, c) for n in names for c in "RGBA"]
                         + ["Z"])
    t.check("channels are R,G,B,A, <layer>.R,G,B,A for each layer, Z",
            sorted(full.channels) == sorted(expected_channels), full.channels)

# The background gradient of model.md §9, from the scene's numbers.
cam = default["camera"]
h, p = math.radians(cam["heading"]), math.radians(cam["pitch"])
F = np.array([math.sin(h) * math.cos(p), math.cos(h) * math.cos(p),
              math.sin(p)])
d, _ = ce.pinhole_rays(cam["position"], np.asarray(cam["position"]) + F,
                       cam["vfov"], W, H)
g = default["background"]["gradient"]
up = np.maximum(0, d[..., 2] / np.linalg.norm(d, axis=-1))
tt = (up ** g["exponent"])[..., np.newaxis]
bg_rgb = (np.asarray(g["horizon"]) + (np.asarray(g["zenith"])
                                      - np.asarray(g["horizon"])) * tt)
bg = np.concatenate([bg_rgb, np.ones((H, W, 1))], axis=-1)

alone = {}
for layer in default["layers"]:
    n = layer["name"]
    sc = dict(default, layers=[layer])
    img = render("alone_%s.exr" % n, sc)
    if img is None or full is None:
        continue
    alone[n] = img
    L = ce.rgba(img, n)
    mine = ce.rgba(full, n)
    if layer["type"] == "ground":
        # The clouds shadow the ground (model.md §10.11): alone, it is
        # the scene's ground with cloud_shadows false, and in the scene no
        # brighter than that, darker where a cloud's shadow falls.
        off = json.loads(json.dumps(default))
        for l in off["layers"]:
            if l["type"] == "ground":
                l["cloud_shadows"] = False
        unshadowed = render("full_unshadowed.exr", off)
        if unshadowed is not None:
            t.check("layer %s: with cloud_shadows false its channels in the "
                    "full EXR equal a render of it alone (identical)" % n,
                    np.array_equal(ce.rgba(unshadowed, n), L),
                    "max abs diff %g" % e2e.max_abs(ce.rgba(unshadowed, n),
                                                    L))
        darker = L[..., 0] - mine[..., 0]
        t.check("layer %s: in the scene the clouds' shadows darken it "
                "(%d pixels, by %.3f at most) and brighten nothing"
                % (n, (darker > 1e-3).sum(), darker.max()),
                (darker > 1e-3).sum() > 0 and darker.min() >= -1e-7)
    else:
        t.check("layer %s: its channels in the full EXR equal a render of "
                "it alone (identical)" % n, np.array_equal(mine, L),
                "max abs diff %g" % e2e.max_abs(mine, L))
    t.check("layer %s: it covers part of the frame (max alpha %.2f)"
            % (n, float(L[..., 3].max())), L[..., 3].max() > 0.5)
    t.check_close("layer %s: alone, the composite is the layer over the "
                  "background gradient" % n, ce.rgba(img), ce.over(L, bg),
                  2e-6)

if full is not None and len(alone) == 3:
    # The camera is between the ground and the cloud layers, so no ray meets
    # both the ground and the cirrus, and the cumulus is nearer than either.
    ground = ce.rgba(full, "ground")
    cirrus = ce.rgba(full, "cirrus")
    cumulus = ce.rgba(full, "cumulus")
    t.check("the ground and the cirrus never share a pixel",
            not np.any((ground[..., 3] > 0) & (cirrus[..., 3] > 0)))
    t.check_close("the composite is cumulus over cirrus over the ground over "
                  "the background", ce.rgba(full),
                  ce.over(cumulus, ce.over(cirrus, ce.over(ground, bg))),
                  2e-6)
else:
    t.check("every layer of the default scene rendered alone", False,
            sorted(alone))

# Determinism: any thread count, the same pixels.
one = render("threads1.exr", default, "--threads", "1")
two = render("threads2.exr", default, "--threads", "2")
three = render("threads3.exr", default, "--threads", "3")
if None not in (one, two, three, full):
    t.check("--threads 1, 2, 3 and the default give identical pixels",
            np.array_equal(one.pixels, two.pixels)
            and np.array_equal(one.pixels, three.pixels)
            and np.array_equal(one.pixels, full.pixels))

s2a = render("samples2a.exr", default, "--samples", "2", "--threads", "1")
s2b = render("samples2b.exr", default, "--samples", "2", "--threads", "2")
if None not in (s2a, s2b, full):
    t.check("--samples 2 is deterministic across thread counts",
            np.array_equal(s2a.pixels, s2b.pixels))
    diff = np.abs(ce.rgba(s2a) - ce.rgba(full))
    t.check("--samples 2 changes the image a little (max %.3f, mean %.4f)"
            % (float(diff.max()), float(diff.mean())),
            0 < diff.max() < 0.5 and diff.mean() < 0.02)

# --type half: the same values rounded to half; Z stays float.
r, half = ce.render(t, default, "half.exr", "--res", RES)
t.check("half render exits 0", r.rc == 0, r)
if half is not None and full is not None:
    ok = True
    for c in full.channels:
        if c == "Z":
            continue
        ok &= np.array_equal(half.channel(c),
                             full.channel(c).astype(np.float16)
                             .astype(np.float32))
    t.check("--type half stores every colour channel as the float value "
            "rounded to half", ok)
    t.check("Z is float in a half EXR (exact distances)",
            np.array_equal(half.channel("Z"), full.channel("Z")))
    info = e2e.iinfo("-v", t.path("half.exr"))
    attrs = half.spec["attribs"]
    t.check("iinfo shows Z as float and the rest as half",
            "Z (float)" in info.out and "R (half)" in info.out, info.out)
    t.check("metadata: composite:scene, working space, layer parameters",
            attrs.get("composite:working_space") == "Linear Rec.709 (sRGB)"
            and attrs.get("composite:scene", "").endswith("half.json")
            and "type=plane" in attrs.get("composite:layer:cirrus", "")
            and "t2=0.9" in attrs.get("composite:layer:cumulus", ""), attrs)

# The shipped example scenes render (small, fast).
for path in sorted(glob.glob(os.path.join(ce.SCENES, "*.json"))):
    out = t.path(os.path.basename(path) + ".exr")
    r = ce.composite(path, "-q", "--res", "64x36", "-o", out)
    t.check("tools/scenes/%s renders" % os.path.basename(path),
            r.rc == 0 and os.path.isfile(out), r)

# The README's first command: the default scene to an EXR and a PNG.
os.makedirs(t.path("out"))
r = ce.composite("--default-scene", "-q", "--res", RES,
                 "-o", t.path("out", "clouds.exr"),
                 "-o", t.path("out", "clouds.png"))
t.check("--default-scene -o out/clouds.exr -o out/clouds.png exits 0",
        r.rc == 0, r)
png = t.guard("read clouds.png", e2e.read_image, t.path("out", "clouds.png"))
if png is not None:
    t.check("clouds.png is %dx%d RGBA" % (W, H),
            png.pixels.shape == (H, W, 4) and "uint8" in png.spec["format"],
            (png.pixels.shape, png.spec["format"]))
t.check("no temporary file is left beside the outputs",
        sorted(os.listdir(t.path("out"))) == ["clouds.exr", "clouds.png"],
        os.listdir(t.path("out")))

t.finish()
