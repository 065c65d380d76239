# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: `shadow_density` (docs/look.md) against an analytic
two-ellipsoid case.  A sphere under a flat ellipsoid, the sun straight
overhead, seen by an orthographic camera along +Y: at each visible point P
of the sphere the sun ray P + t·(0,0,1) crosses the flat ellipsoid along
a chord of closed form, and eq. 8's diffuse term is darkened by
exp(-shadow_density × chord) (the ambient term stays).  The texture is held
at the constant T = 1/4 (one term at 1e6 cycles per unit, truncated) and
the ellipsoids are opaque, so eq. 8 is the only thing under test:

    I = (1 - a)·max(0, N·L)·exp(-σ·chord) + a.

Also: shadow_density 0 (and no key) is eq. 8 exactly; the flat ellipsoid's
own top, facing the sun, is unshadowed; the key is refused on a plane and
below 0.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("look_shadow")

W = H = 64
R = 100.0                              # the sphere, at the origin
TOP_C, TOP_R = (0.0, 0.0, 250.0), (400.0, 400.0, 80.0)
SIGMA, AMB = 0.01, 0.2


def scene(density):
    layer = {
        "name": "cloud", "type": "ellipsoids",
        "terms": 1, "fx": 1e6, "fy": 1e6, "aa_widen": 0,
        "t1": -2, "t2": -2, "d": 1, "ambient": AMB, "texmix": 0,
        "specmix": 0,
        "ellipsoids": [{"center": [0, 0, 0], "radii": [R, R, R]},
                       {"center": list(TOP_C), "radii": list(TOP_R)}],
    }
    if density is not None:
        layer["shadow_density"] = density
    return {
        "camera": {"position": [0, -1000, 125], "heading": 0, "pitch": 0,
                   "orthographic": True, "view_height": 500,
                   "resolution": [W, H]},
        "sun": {"direction": [0, 0, 1]},
        "background": {"color": [0, 0, 0, 0]},
        "layers": [layer],
    }


# Pixel centres in the view plane: x to the right, z up (model.md §8).
i = np.arange(W) + 0.5
j = np.arange(H) + 0.5
X = (i[None, :] / W - 0.5) * 500.0 + 0 * j[:, None]
Z = 125.0 + (0.5 - j[:, None] / H) * 500.0 + 0 * i[None, :]
r2 = X ** 2 + Z ** 2
on_sphere = r2 < (R * 0.98) ** 2      # away from the silhouette's edge
Y = -np.sqrt(np.maximum(0.0, R * R - r2))   # the near side
NdotL = np.maximum(0.0, Z / R)
# The chord of x = X, y = Y through the flat ellipsoid (semi-axes a, a, c):
# ((X² + Y²)/a² + (z - zc)²/c² <= 1) from z = max(Z, ...) upward.
q = 1 - (X ** 2 + Y ** 2) / TOP_R[0] ** 2
half = TOP_R[2] * np.sqrt(np.maximum(0.0, q))
lo = np.maximum(Z, TOP_C[2] - half)
chord = np.where(q > 0, np.maximum(0.0, TOP_C[2] + half - lo), 0.0)

for density, label in ((None, "no key"), (0, "0"), (SIGMA, str(SIGMA))):
    r, img = ce.render(t, scene(density), "s_%s.exr" % label.replace(" ", ""),
                       "--type", "float")
    t.check("renders with shadow_density %s" % label, r.rc == 0, r)
    if img is None:
        continue
    got = img.channel("cloud.R")
    sun = np.exp(-(density or 0) * chord)
    expected = (1 - AMB) * NdotL * sun + AMB
    t.check_close("shadow_density %s: the sphere's shading is eq. 8 with "
                  "the diffuse term times exp(-density x chord)" % label,
                  got[on_sphere], expected[on_sphere], 2e-5)
    if density:
        shadowed = on_sphere & (chord > 50)
        t.check("some of the sphere is deep in the shadow (%d pixels)"
                % shadowed.sum(), shadowed.sum() > 50)
        unlit = (1 - AMB) * NdotL + AMB
        t.check("the shadowed part is darker than without the key",
                got[shadowed].mean() < 0.8 * unlit[shadowed].mean())
        # The flat ellipsoid's top faces the sun with nothing above it.
        top = np.abs(X) < 200
        ztop = TOP_C[2] + TOP_R[2] * np.sqrt(np.maximum(
            0.0, 1 - X ** 2 / TOP_R[0] ** 2))
        rows = (Z > TOP_C[2] + 5) & (Z < ztop - 5) & top
        t.check("the flat ellipsoid's upper half is not darkened (its sun "
                "rays leave the cluster)",
                np.all(got[rows] > AMB + 1e-3) and rows.sum() > 10)

bad = scene(-1)
r, _ = ce.render(t, bad, "neg.exr")
t.check("shadow_density -1 is refused, naming the key",
        r.rc != 0 and "layers[0].shadow_density" in r.err
        and ">= 0" in r.err, r)
plane = scene(None)
plane["layers"][0] = {"name": "p", "type": "plane", "altitude": 900,
                      "shadow_density": 0.1}
r, _ = ce.render(t, plane, "plane.exr")
t.check("shadow_density on a plane is refused",
        r.rc != 0 and "layers[0].shadow_density" in r.err
        and "only ellipsoids" in r.err, r)
t.finish()
