# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0
"""gardner-aa measures the renderer users run: each of its setups is a
scene (`gardner-aa --print-scene SETUP`) that gardner-composite renders to
the same pixels as gardner-aa's 1-spp row at the model's keys (`box`):
the composite's R is the setup's S (eq. 8 premultiplied, over black) and
its A is 1 - TR.  A different camera, ordering, compositing or material
in either program shows here.

The model's keys are revision 3's defaults (aa_phase=sidebands,
aa_ramp=expect), whose s² on the ellipsoids holds the limb function's
change per pixel step (SPEC 5.6): gardner-aa's shader hook gets g, g_u and
g_v from the renderer, so its ellipsoids equal the composite's; without
g_u, g_v they would differ by some 0.3 in A.  The ellipsoids are checked
at revision 2's keys too (the box r2 row's), a sweep sky at its own seed
and camera."""

import json

import aa_e2e
import composite_e2e
import gardner_e2e as e2e

t = e2e.Test("aa_measures_the_renderer")
W, H = 48, 24

SIZE = ["--res", "%dx%d" % (W, H), "--sweep-res", "%dx%d" % (W, H)]
REVISION_2 = ["aa_phase=filter", "aa_ramp=widen"]

for setup, keys in (("sky", []), ("sky_rotated", []), ("ellipsoids", []),
                    ("ellipsoids", REVISION_2), ("sweep2", [])):
    label = setup + (" (revision 2's keys)" if keys else "")
    stem = setup + ("-r2" if keys else "")
    r = aa_e2e.run_tool(["--print-scene", setup] + SIZE + keys)
    if not t.check("%s: --print-scene prints a scene" % label,
                   r.rc == 0 and r.out.lstrip().startswith("{"), r):
        continue
    scene = json.loads(r.out)
    layer = scene["layers"][0]
    t.check("%s: the scene is %dx%d with one layer" % (label, W, H),
            scene["camera"]["resolution"] == [W, H]
            and len(scene["layers"]) == 1, r.out[:400])
    want = ("filter", "widen") if keys else ("sidebands", "expect")
    t.check("%s: its layer has aa_phase=%s, aa_ramp=%s" % ((label,) + want),
            (layer.get("aa_phase"), layer.get("aa_ramp")) == want,
            (layer.get("aa_phase"), layer.get("aa_ramp")))
    path = t.path(stem + ".json")
    with open(path, "w") as f:
        f.write(r.out)
    exr = t.path(stem + ".exr")
    r = composite_e2e.composite(path, "--type", "float", "-o", exr)
    if not t.check("%s: gardner-composite renders the scene" % label,
                   r.rc == 0, r):
        continue

    out = t.path("aa-" + stem)
    r = aa_e2e.run_tool(["--setups", setup] + SIZE
                        + ["--ref", "4", "--frames", "0",
                           "--no-texture-system", "--no-revision-1",
                           "--no-revision-2", "--no-erf", "--time", "0", "-q",
                           "--out", out] + keys)
    if not t.check("%s: gardner-aa measures it" % label, r.rc == 0, r):
        continue
    comp = e2e.read_image(exr)
    row = e2e.read_image("%s/%s_box.exr" % (out, setup))
    S, TR = row.channel("S"), row.channel("TR")
    t.check("%s: the setup shows clouds (S > 0 in 5%% of the pixels)" % label,
            (S > 0).mean() > 0.05, "S > 0 in %.3f" % (S > 0).mean())
    t.check_close("%s: gardner-composite's R is gardner-aa's S" % label,
                  comp.channel("R"), S, 1e-6)
    t.check_close("%s: gardner-composite's A is 1 - gardner-aa's TR" % label,
                  comp.channel("A"), 1 - TR, 1e-6)

# The setup names are checked like any option's value.
r = aa_e2e.run_tool(["--print-scene", "zoom"])
t.check("--print-scene zoom is a usage error naming the choices",
        r.rc == 2 and "--print-scene" in r.err
        and "sky, sky_rotated, ellipsoids or sweep1 .. sweep6" in r.err, r)

t.finish()
