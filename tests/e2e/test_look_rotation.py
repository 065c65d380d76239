# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: `texture_rotation` (docs/look.md) by a round trip.  Turning
the texture by 90 degrees about Z and the camera by the same 90 degrees
about the same axis gives the image of neither turned (a plane layer turns
about the origin, an ellipsoid about its centre, here both on the axis),
and a quarter turn of the texture alone is not the same image.  A cluster's
"random" rotations are drawn from the shape seed: the same every run, the
outline unchanged, the texture changed; a plane refuses three angles.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("look_rotation")
N = 40


def scene(rot, up, kind):
    if kind == "plane":
        layer = {"name": "l", "type": "plane", "altitude": 500,
                 "fx": 0.013, "fy": 0.021, "seed": 5, "t1": 0.2}
    else:
        layer = {"name": "l", "type": "ellipsoids", "fx": 0.013,
                 "fy": 0.021, "seed": 5,
                 "ellipsoids": [{"center": [0, 0, 500],
                                 "radii": [40, 40, 40]}]}
    if rot is not None:
        layer["texture_rotation"] = rot
    return {"camera": {"position": [0, 0, 1000], "look_at": [0, 0, 0],
                       "up": up, "orthographic": True, "view_height": 100,
                       "resolution": [N, N]},
            "sun": {"direction": [0, 0, 1]},
            "background": {"color": [0, 0, 0, 0]},
            "layers": [layer]}


for kind, rot in (("plane", 90), ("ellipsoids", [0, 0, 90])):
    r0, a = ce.render(t, scene(None, [0, 1, 0], kind), kind + "0.exr",
                      "--type", "float")
    r1, b = ce.render(t, scene(rot, [-1, 0, 0], kind), kind + "1.exr",
                      "--type", "float")
    r2, c = ce.render(t, scene(rot, [0, 1, 0], kind), kind + "2.exr",
                      "--type", "float")
    t.check("%s: all three render" % kind, r0.rc == r1.rc == r2.rc == 0,
            (r0, r1, r2))
    if a is None or b is None or c is None:
        continue
    A, B, C = ce.rgba(a, "l"), ce.rgba(b, "l"), ce.rgba(c, "l")
    t.check("%s: the image has texture (opacity spread %.3f)"
            % (kind, np.ptp(A[..., 3])), np.ptp(A[..., 3]) > 0.2)
    t.check_close("%s: texture and camera turned by 90 degrees together "
                  "give the unturned image" % kind, B, A, 1e-5)
    t.check("%s: the texture turned alone changes the image (max diff "
            "%.3f)" % (kind, np.abs(C - A).max()), np.abs(C - A).max() > 0.1)


def cluster(rot):
    layer = {"name": "c", "preset": "cumulus", "position": [0, 3000],
             "shape_seed": 9}
    if rot is not None:
        layer["texture_rotation"] = rot
    return {"camera": {"position": [0, 0, 500], "look_at": [0, 3000, 1800],
                       "vfov": 60, "resolution": [64, 36]},
            "background": {"color": [0, 0, 0, 0]}, "layers": [layer]}


r0, a = ce.render(t, cluster(None), "c0.exr", "--type", "float")
r1, b = ce.render(t, cluster("random"), "c1.exr", "--type", "float")
r2, c = ce.render(t, cluster("random"), "c2.exr", "--type", "float")
t.check("clusters render", r0.rc == r1.rc == r2.rc == 0, (r0, r1, r2))
if a is not None and b is not None and c is not None:
    t.check("random rotations are the same every run",
            np.array_equal(b.pixels, c.pixels))
    t.check("random rotations change the texture",
            np.abs(ce.rgba(a, "c") - ce.rgba(b, "c")).max() > 0.05)

s = scene([1, 2, 3], [0, 1, 0], "plane")
r, _ = ce.render(t, s, "bad.exr")
t.check("a plane refuses three angles, naming the key",
        r.rc != 0 and "layers[0].texture_rotation" in r.err
        and "degrees about Z" in r.err, r)
s = scene("random", [0, 1, 0], "ellipsoids")
r, _ = ce.render(t, s, "bad2.exr")
t.check("a listed ellipsoid layer refuses \"random\"",
        r.rc != 0 and "layers[0].texture_rotation" in r.err, r)
t.finish()
