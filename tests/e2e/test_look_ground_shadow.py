# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: the clouds' shadows on the ground (`cloud_shadows`, model.md
§10.11) against closed forms and gardner_spec.

An orthographic camera looks straight down at the ground, the sun stands
45° above the eastern horizon, L = (1, 0, 1)/√2.  The ground's texmix and
specmix are 0, so eq. 8 on it is I = (1 - a)·S·Id + a with Id = L·(0,0,1)
and S the sun's transmittance, the product of the translucencies of the
cloud surfaces the sun ray from the ground point crosses, each as the sun
sees it:

* a sphere of radius R centred at C: eq. 11 with g = 1 - r²/R² (the
  orthographic limb function along L; r the distance of the ray's line
  from C) and the constant texture T = 1/4 (one term at 1e6 cycles per
  unit, truncated): with t1 = -2, t2 = -2 the sphere is opaque, S = 0
  inside its shadow and 1 outside; with t1 = 0, t2 = 0.5, d = 0.5,
  TR = min(1, 1.5 - g);
* a sky plane at altitude A, met at P + (A / Lz)·L: eq. 9, with T = 1/4,
  t1 = 0, d = 0.5, TR = 1/2 everywhere; with a real texture, TR of
  gardner_spec's T at that point, filtered over the ground pixel's
  footprint, which the parallel projection between parallel planes keeps;
* `cloud_shadows: false` is eq. 8 unshadowed; a value that is not a
  boolean, and the key on another layer type, are refused.

The ground is read alone from its own layer's channels (each layer is
composited over nothing), so the clouds in front of it do not matter.
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402
import gardner_spec as spec  # noqa: E402

t = e2e.Test("look_ground_shadow")

W = H = 64
VIEW = 2000.0                      # the view's height and width, metres
AMB = 0.3
L = np.array([1.0, 0.0, 1.0]) / math.sqrt(2.0)
ID = L[2]                          # Lambert on the ground, N = (0, 0, 1)
C = np.array([600.0, 0.0, 600.0])  # its shadow is centred on the origin
R = 300.0
CONSTANT = {"terms": 1, "fx": 1e6, "fy": 1e6, "aa_ramp": "none"}  # T = 1/4

GROUND = {"name": "ground", "type": "ground", "ambient": AMB, "texmix": 0,
          "specmix": 0, "color": [1, 1, 1]}


def sphere(t1, t2, d):
    return dict(CONSTANT, name="cloud", type="ellipsoids", t1=t1, t2=t2, d=d,
                ellipsoids=[{"center": list(C), "radii": [R, R, R]}])


def plane(keys, altitude=2000.0):
    return dict(keys, name="sheet", type="plane", altitude=altitude)


def scene(*layers, ground=None):
    return {
        "camera": {"position": [0, 0, 5000], "heading": 0, "pitch": -90,
                   "orthographic": True, "view_height": VIEW,
                   "resolution": [W, H]},
        "sun": {"direction": list(L)},
        "background": {"color": [0, 0, 0, 0]},
        "layers": [dict(GROUND, **(ground or {}))] + list(layers),
    }


# Pixel centres on the ground: x to the right is +X, up the image is +Y
# (model.md §11.10 with pitch -90).
STEP = VIEW / W
X = ((np.arange(W) + 0.5) / W - 0.5)[None, :] * VIEW + np.zeros((H, 1))
Y = (0.5 - (np.arange(H) + 0.5) / H)[:, None] * VIEW + np.zeros((1, W))
# The distance of each ground point's sun ray from the sphere's centre.
CP = np.stack([C[0] - X, C[1] - Y, np.full_like(X, C[2])], axis=-1)
along = CP @ L
r2 = np.sum(CP * CP, axis=-1) - along ** 2
LIT = (1 - AMB) * ID + AMB


def sun_of(img):
    """S from the ground's own R: (I - a) / ((1 - a)·Id)."""
    return (img.channel("ground.R") - AMB) / ((1 - AMB) * ID)


inside, outside = r2 < (0.95 * R) ** 2, r2 > (1.05 * R) ** 2
t.check("the shadow lies in the view (%d pixels inside, %d outside)"
        % (inside.sum(), outside.sum()),
        inside.sum() > 300 and outside.sum() > 2000)

# An opaque sphere: S = 0 in its shadow, 1 outside it.
r, img = ce.render(t, scene(sphere(-2, -2, 1)), "opaque.exr", "--type",
                   "float")
t.check("renders the ground under an opaque sphere", r.rc == 0, r)
if img is not None:
    got = img.channel("ground.R")
    t.check_close("in the opaque sphere's shadow the ground is the ambient "
                  "term alone, a", got[inside], np.full(inside.sum(), AMB),
                  1e-6)
    t.check_close("outside it the ground is (1 - a)·Id + a",
                  got[outside], np.full(outside.sum(), LIT), 1e-6)
    t.check("the shadow is an ellipse R/sin 45° long along the sun's "
            "azimuth, R across: %d pixels, %.0f expected"
            % ((got < AMB + 1e-3).sum(), math.pi * R * R * math.sqrt(2)
               / STEP ** 2),
            abs((got < AMB + 1e-3).sum() - math.pi * R * R * math.sqrt(2)
                / STEP ** 2) < 0.05 * math.pi * R * R * math.sqrt(2)
            / STEP ** 2)

# A translucent sphere: eq. 11 as the sun sees it.
r, img = ce.render(t, scene(sphere(0, 0.5, 0.5)), "translucent.exr",
                   "--type", "float")
t.check("renders the ground under a translucent sphere", r.rc == 0, r)
g = np.clip(1 - r2 / R ** 2, 0, 1)
expected_sphere = np.where(r2 < R * R, np.minimum(1.0, 1.5 - g), 1.0)
edge = np.abs(np.sqrt(r2) - R) < 1.5 * STEP  # where the pixel is split
if img is not None:
    t.check_close("under a translucent sphere S is eq. 11 with the limb "
                  "function along L, min(1, 1.5 - g)",
                  sun_of(img)[~edge], expected_sphere[~edge], 2e-5)

# A sheet of constant T = 1/4 at 2000 m: TR = 1/2 everywhere, and the
# shadows multiply.
half = plane(dict(CONSTANT, t1=0, d=0.5))
r, img = ce.render(t, scene(half), "sheet.exr", "--type", "float")
t.check("renders the ground under a sheet", r.rc == 0, r)
if img is not None:
    t.check_close("under a sheet of TR = 1/2 S is 1/2",
                  sun_of(img), np.full((H, W), 0.5), 2e-5)
r, img = ce.render(t, scene(sphere(0, 0.5, 0.5), half), "both.exr",
                   "--type", "float")
if img is not None:
    t.check_close("under both, S is the product of their translucencies",
                  sun_of(img)[~edge], 0.5 * expected_sphere[~edge], 2e-5)
# A sheet below the ground shadows nothing.
r, img = ce.render(t, scene(plane(dict(CONSTANT, t1=0, d=0.5), -10)),
                   "below.exr", "--type", "float")
if img is not None:
    t.check_close("a sheet below the ground casts no shadow",
                  img.channel("ground.R"), np.full((H, W), LIT), 1e-6)

# A textured sheet against gardner_spec: TR at P + (A / Lz)·L with the
# ground pixel's footprint, a = (STEP, 0), b = (0, -STEP).
A = 2500.0
keys = {"fx": 1.5e-3, "fy": 1.1e-3, "seed": 3, "t1": 0.3, "d": 0.3}
r, img = ce.render(t, scene(plane(keys, A)), "textured.exr", "--type",
                   "float")
t.check("renders the ground under a textured sheet", r.rc == 0, r)
if img is not None:
    model = spec.Model(keys)
    QX, QY = X + A / L[2] * L[0], Y + A / L[2] * L[1]
    fp = (STEP, STEP, (STEP, 0.0), (0.0, -STEP))
    T = model.T(QX, QY, *fp)
    TR = model.TR(T, model.p["t1"], *fp)
    got = sun_of(img)
    t.check("the textured sheet's shadow varies (S from %.3f to %.3f)"
            % (got.min(), got.max()), got.max() - got.min() > 0.3)
    t.check_close("under a textured sheet S is eq. 9 of gardner_spec's T "
                  "where the sun ray crosses it, over the ground's "
                  "footprint", got, TR, 1e-4)

# Off, and the refusals.
r, img = ce.render(t, scene(sphere(-2, -2, 1), half,
                            ground={"cloud_shadows": False}),
                   "off.exr", "--type", "float")
t.check("renders with cloud_shadows false", r.rc == 0, r)
if img is not None:
    t.check_close("cloud_shadows false: the ground is eq. 8 unshadowed",
                  img.channel("ground.R"), np.full((H, W), LIT), 1e-6)
r, _ = ce.render(t, scene(ground={"cloud_shadows": "yes"}), "bad.exr")
t.check("cloud_shadows \"yes\" is refused, naming the key",
        r.rc != 0 and 'layers[0].cloud_shadows: expected true or false, '
        'got "yes"' in r.err, r)
t.check("and no output is written", not os.path.exists(t.path("bad.exr")))
bad = plane(dict(CONSTANT, t1=0, d=0.5))
bad["cloud_shadows"] = True
r, _ = ce.render(t, scene(bad), "bad_plane.exr")
t.check("cloud_shadows on a plane layer is refused as an unknown key",
        r.rc != 0 and "layers[1]" in r.err and "cloud_shadows" in r.err, r)

t.finish()
