# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: `haze` (docs/look.md) against its formula, and the `ground`
layer.  An opaque ground (the plane Z = 0 seen from above) under a pinhole
camera: without haze every pixel is eq. 8 on the plane; with haze of
visibility V and colour h each pixel is C·τ + h·(1 - τ), τ = exp(-Z/V),
Z the distance the Z channel holds, alpha unchanged; the background is not
hazed; haze's colour defaults to the gradient's horizon.  The ground is
opaque everywhere below the horizon and absent above it, and seen from
below it is not drawn.
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("look_haze")

W, H = 48, 32
HORIZON = [0.4, 0.5, 0.7]


def scene(haze=None, z=100.0):
    s = {
        "camera": {"position": [0, 0, z], "heading": 0, "pitch": -5,
                   "vfov": 40, "resolution": [W, H]},
        "sun": {"azimuth": 90, "elevation": 40},
        "background": {"gradient": {"zenith": [0.1, 0.2, 0.5],
                                    "horizon": HORIZON}},
        "layers": [{"name": "ground", "type": "ground", "fx": 0.01,
                    "fy": 0.013, "seed": 4, "texmix": 0.5,
                    "color": [0.3, 0.35, 0.2], "texture_rotation": 30}],
    }
    if haze is not None:
        s["haze"] = haze
    return s


r, clear = ce.render(t, scene(), "clear.exr", "--type", "float")
t.check("a ground layer renders", r.rc == 0, r)
V = 2000.0
r, hazy = ce.render(t, scene({"visibility": V}), "hazy.exr", "--type",
                    "float")
t.check("with haze it renders", r.rc == 0, r)
if clear is not None and hazy is not None:
    A = clear.channel("ground.A")
    Z = clear.channel("Z")
    below = Z < 1e10  # the far depth where nothing is hit
    t.check("the ground covers the rows below the horizon and no row above "
            "(%d of %d pixels)" % (below.sum(), W * H),
            below[-1].all() and not below[0].any() and
            np.all(A[below] == 1) and np.all(A[~below] == 0))
    tau = np.exp(-Z[below] / V)
    for k, c in enumerate("RGB"):
        expected = clear.channel(c)[below] * tau + HORIZON[k] * (1 - tau)
        t.check_close("haze: %s = C·exp(-Z/V) + horizon·(1 - exp(-Z/V)) "
                      "(Koschmieder; colour defaults to the horizon)" % c,
                      hazy.channel(c)[below], expected, 2e-5)
        t.check_close("haze: the sky above the horizon is not hazed (%s)" % c,
                      hazy.channel(c)[~below], clear.channel(c)[~below], 0)
    t.check("haze leaves alpha and Z as they were",
            np.array_equal(hazy.channel("ground.A"), A)
            and np.array_equal(hazy.channel("Z"), Z))
    far = Z[below].max()
    t.check("the farthest ground (%.0f units) is mostly horizon" % far,
            np.exp(-far / V) < 0.2)

r, col = ce.render(t, scene({"visibility": V, "color": [1, 0, 0]}),
                   "red.exr", "--type", "float")
if col is not None and clear is not None:
    Z = clear.channel("Z")
    below = Z < 1e10  # the far depth where nothing is hit
    tau = np.exp(-Z[below] / V)
    t.check_close("haze.color is used as given",
                  col.channel("G")[below], clear.channel("G")[below] * tau,
                  2e-5)

r, under = ce.render(t, scene(z=-50.0), "under.exr", "--type", "float")
if under is not None:
    t.check("from below, the ground is not drawn",
            np.all(under.channel("ground.A") == 0))

for haze, path, words in (({"visibility": 0}, "haze.visibility", "> 0"),
                          ({}, "haze", "visibility"),
                          ({"visibility": 10, "fog": 1}, "haze", "fog")):
    r, _ = ce.render(t, scene(haze), "bad.exr")
    t.check("haze %s is refused, naming %s" % (haze, path),
            r.rc != 0 and path in r.err and words in r.err, r)
s = scene()
s["layers"][0]["altitude"] = 5
r, _ = ce.render(t, s, "bad2.exr")
t.check("the ground refuses an altitude",
        r.rc != 0 and "layers[0].altitude" in r.err and "Z = 0" in r.err, r)
t.finish()
