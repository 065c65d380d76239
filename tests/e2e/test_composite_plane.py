# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: a sky-plane layer rendered by gardner-composite equals the
model (docs/model.md), computed independently in numpy: the texture of eq. 3-6 with the
footprint of model.md §5 (gardner_spec.py), eq. 8 shading with Lambert and Phong
from the sun, eq. 9 translucency of the filtered T (model.md §5.5),
premultiplied.

An orthographic camera looking straight at the plane samples it on a
regular grid whose pixel footprint is exactly the plane view's (model.md §8):
the ray differentials carried to the plane give dP/du = one pixel along x,
dP/dv one pixel along y.  Seen from below (N = (0,0,-1)) and from above
(N = (0,0,1), the image then runs the other way in y).
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import gardner_spec as spec  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_plane")

W, H = 96, 64
CX, CY = 0.3, 0.7
ALT = 50.0
TEX = {"seed": 5, "fx": 2.0, "fy": 3.0, "terms": 8, "phase": 1.2}
SHADE = {"ambient": 0.3, "texmix": 0.4, "specmix": 0.3, "shininess": 6}
COLOR = (0.9, 0.8, 0.7)
SUN_COLOR, SUN_INTENSITY = (1.0, 0.9, 0.8), 1.5
T1, D = 0.3, 0.3


def sun_dir(az, el):
    az, el = math.radians(az), math.radians(el)
    return np.array([math.sin(az) * math.cos(el), math.cos(az) * math.cos(el),
                     math.sin(el)])


def scene(camera, el, extra=None):
    layer = {"name": "sky", "type": "plane", "altitude": ALT,
             "t1": T1, "d": D, "color": list(COLOR)}
    layer.update(TEX)
    layer.update(extra or {})
    layer.update(SHADE)
    return {
        "camera": camera,
        "sun": {"azimuth": 70, "elevation": el, "color": list(SUN_COLOR),
                "intensity": SUN_INTENSITY},
        "background": {"color": [0, 0, 0, 0]},
        "layers": [layer],
    }


def expected(N, V, L, extra=None):
    """Premultiplied RGBA (H, W, 4) per model.md §3-9, rows as the plane view."""
    window = (CX - W / H / 2, CY - 0.5, CX + W / H / 2, CY + 0.5)
    params = dict(TEX, t1=T1, d=D, **(extra or {}))
    T, TR = spec.plane_image(W, H, params, window)
    Id = max(0.0, float(N @ L))                       # Lambert
    R = 2 * (N @ L) * N - L                           # L mirrored about N
    Is = max(0.0, float(R @ V)) ** SHADE["shininess"]  # Phong
    a, tm, s = SHADE["ambient"], SHADE["texmix"], SHADE["specmix"]
    I = (1 - a) * ((1 - tm) * ((1 - s) * Id + s * Is) + tm * T) + a  # eq. 8
    alpha = 1 - TR                                    # eq. 9
    rgb = [I * COLOR[k] * SUN_COLOR[k] * SUN_INTENSITY * alpha
           for k in range(3)]
    return np.stack(rgb + [alpha], axis=-1), Id, Is


for label, z, look, up, N, flip in (
        ("from below", 0.0, 1.0, [0, -1, 0], np.array([0.0, 0, -1]), False),
        ("from above", 100.0, -1.0, [0, 1, 0], np.array([0.0, 0, 1]), True)):
    for el in (40, -35):
        cam = {"position": [CX, CY, z], "look_at": [CX, CY, z + look],
               "up": up, "orthographic": True, "view_height": 1.0,
               "resolution": [W, H]}
        tag = "%s, sun elevation %d" % (label, el)
        r, img = ce.render(t, scene(cam, el), "plane_%d_%d.exr"
                           % (int(z), el + 90), "--type", "float")
        if not t.check("%s: render exits 0" % tag, r.rc == 0, r):
            continue
        V = -np.array([0.0, 0.0, look])  # towards the eye
        exp, Id, Is = expected(N, V, sun_dir(70, el))
        if flip:
            exp = exp[::-1]
        got = ce.rgba(img)
        t.check_close("%s: opacity is 1 - TR of eq. 9 on the model's texture"
                      % tag, got[..., 3], exp[..., 3], 1e-4)
        t.check_close("%s: colour is eq. 8 (Id=%.3f, Is=%.3f) x color x sun, "
                      "premultiplied" % (tag, Id, Is), got[..., :3],
                      exp[..., :3], 2e-4)
        t.check("%s: the texture is not flat (T varies)" % tag,
                float(np.std(exp[..., 3])) > 0.05)
        Z = img.channel("Z")
        solid = exp[..., 3] > 0.5
        t.check_close("%s: Z is the plane's distance where alpha > 0.5"
                      % tag, Z[solid], np.full(int(solid.sum()),
                                               abs(ALT - z)), 1e-3)

# aa_widen (model.md §5.5): eq. 9 widened by the variance the weights
# removed, as gardner_spec computes it; the default 12 against 0.  It acts
# under aa_ramp=widen only: revision 2's keys, and revision 1's phase.
cam = {"position": [CX, CY, 0.0], "look_at": [CX, CY, 1.0], "up": [0, -1, 0],
       "orthographic": True, "view_height": 1.0, "resolution": [W, H]}
for extra in ({"aa_widen": 12.0, "aa_phase": "filter", "aa_ramp": "widen"},
              {"aa_widen": 3.0, "aa": "box", "aa_phase": "carson",
               "aa_ramp": "widen"}):
    tag = ", ".join("%s=%s" % kv for kv in extra.items())
    r, img = ce.render(t, scene(cam, 40, extra), "widen.exr", "--type",
                       "float")
    if t.check("%s: render exits 0" % tag, r.rc == 0, r):
        exp, _, _ = expected(np.array([0.0, 0, -1]), np.array([0.0, 0, -1]),
                             sun_dir(70, 40), extra)
        plain, _, _ = expected(np.array([0.0, 0, -1]), np.array([0.0, 0, -1]),
                               sun_dir(70, 40), dict(extra, aa_widen=0.0))
        t.check_close("%s: opacity is 1 - TR of eq. 9 widened" % tag,
                      ce.rgba(img)[..., 3], exp[..., 3], 1e-4)
        t.check("%s: widening changes the opacity (max change %.3f)"
                % (tag, float(np.max(np.abs(exp[..., 3] - plain[..., 3])))),
                float(np.max(np.abs(exp[..., 3] - plain[..., 3]))) > 0.01)

t.finish()
