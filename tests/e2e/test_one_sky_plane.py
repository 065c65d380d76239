# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0
"""One sky plane in the project: the plug-in's `view=sky` and
gardner-composite's plane layer find the plane, its footprint and its
translucency by the same functions (lib/gardner/sky_view.h,
filtered_translucency() in shading.h), so the same camera and model keys
give the same pixels through either program.  Compared: the plug-in's TR
against 1 - the composite's `sky.A` (over a transparent background, no
haze), and its I against `sky.R` (premultiplied, white sun and colour),
for every `aa_ramp`, from below the plane and from above it."""

import json

import composite_e2e
import gardner_e2e as e2e

t = e2e.Test("one_sky_plane")
W, H = 64, 40
MODEL = {"seed": 5, "t1": 0.3, "d": 0.4, "terms": 8, "fx": 0.3, "fy": 0.25}
SUN = [0.3, -0.5, 0.8]

VIEWS = [
    # label, camera height, heading, pitch, roll, fov, altitude, aa_ramp
    ("from the ground", 0, 30, 12, 5, 50, 10, "expect"),
    ("banked, wide", 2, -70, 35, -20, 90, 10, "widen"),
    ("eq. 9 as it is", 0, 120, 5, 0, 40, 6, "none"),
    ("from above, looking down", 20, 10, -30, 0, 60, 10, "expect"),
]

for k, (label, height, heading, pitch, roll, fov, altitude,
        ramp) in enumerate(VIEWS):
    keys = dict(MODEL, aa_ramp=ramp)
    name = ("gardner:view=sky:res=%dx%d:camera_height=%g:heading=%g:"
            "pitch=%g:roll=%g:fov=%g:altitude=%g:sun=%s:channels=TR,I:%s"
            % (W, H, height, heading, pitch, roll, fov, altitude,
               ",".join("%g" % c for c in SUN),
               ":".join("%s=%s" % kv for kv in keys.items())))
    plugin = t.path("plugin-%d.exr" % k)
    r = e2e.oiiotool(name, "-d", "float", "-o", plugin)
    if not t.check("%s: oiiotool reads %s" % (label, name), r.rc == 0, r):
        continue
    layer = dict(keys, name="sky", type="plane", altitude=altitude)
    scene = {
        "camera": {"position": [0, 0, height], "heading": heading,
                   "pitch": pitch, "roll": roll, "vfov": fov,
                   "resolution": [W, H]},
        "sun": {"direction": SUN, "color": [1, 1, 1], "intensity": 1},
        "background": {"color": [0, 0, 0, 0]},
        "layers": [layer],
    }
    path = t.path("scene-%d.json" % k)
    with open(path, "w") as f:
        json.dump(scene, f)
    exr = t.path("composite-%d.exr" % k)
    r = composite_e2e.composite(path, "--type", "float", "-q", "-o", exr)
    if not t.check("%s: gardner-composite renders the same camera" % label,
                   r.rc == 0, r):
        continue
    p, c = e2e.read_image(plugin), e2e.read_image(exr)
    TR, A = p.channel("TR"), c.channel("sky.A")
    t.check("%s: the view holds clouds and clear sky" % label,
            (A > 0.05).mean() > 0.05 and (A < 0.01).mean() > 0.05,
            "A > 0.05 in %.3f, A < 0.01 in %.3f"
            % ((A > 0.05).mean(), (A < 0.01).mean()))
    t.check_close("%s: the plug-in's TR is 1 - the composite's sky.A" % label,
                  1 - TR, A, 1e-5)
    t.check_close("%s: the plug-in's I·(1 - TR) is the composite's sky.R"
                  % label, p.channel("I") * (1 - TR), c.channel("sky.R"),
                  1e-5)

t.finish()
