# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0
"""gardner-aa measures the renderer users run: each of its setups is a
scene (`gardner-aa --print-scene SETUP`) that gardner-composite renders to
the same pixels as gardner-aa's 1-spp row at the model's keys (`box`):
the composite's R is the setup's S (eq. 8 premultiplied, over black) and
its A is 1 - TR.  A different camera, ordering, compositing or material
in either program shows here."""

import json

import aa_e2e
import composite_e2e
import gardner_e2e as e2e

t = e2e.Test("aa_measures_the_renderer")
W, H = 48, 24

for setup in ("sky", "sky_rotated", "ellipsoids"):
    r = aa_e2e.run_tool(["--print-scene", setup, "--res", "%dx%d" % (W, H)])
    if not t.check("%s: --print-scene prints a scene" % setup,
                   r.rc == 0 and r.out.lstrip().startswith("{"), r):
        continue
    scene = json.loads(r.out)
    t.check("%s: the scene is %dx%d with one layer" % (setup, W, H),
            scene["camera"]["resolution"] == [W, H]
            and len(scene["layers"]) == 1, r.out[:400])
    path = t.path(setup + ".json")
    with open(path, "w") as f:
        f.write(r.out)
    exr = t.path(setup + ".exr")
    r = composite_e2e.composite(path, "--type", "float", "-o", exr)
    if not t.check("%s: gardner-composite renders the scene" % setup,
                   r.rc == 0, r):
        continue

    out = t.path("aa-" + setup)
    r = aa_e2e.run_tool(["--setups", setup, "--res", "%dx%d" % (W, H),
                         "--ref", "4", "--frames", "0",
                         "--no-texture-system", "--no-revision-1",
                         "--time", "0", "-q", "--out", out])
    if not t.check("%s: gardner-aa measures it" % setup, r.rc == 0, r):
        continue
    comp = e2e.read_image(exr)
    row = e2e.read_image("%s/%s_box.exr" % (out, setup))
    S, TR = row.channel("S"), row.channel("TR")
    t.check("%s: the setup shows clouds (S > 0 in 5%% of the pixels)" % setup,
            (S > 0).mean() > 0.05, "S > 0 in %.3f" % (S > 0).mean())
    t.check_close("%s: gardner-composite's R is gardner-aa's S" % setup,
                  comp.channel("R"), S, 1e-6)
    t.check_close("%s: gardner-composite's A is 1 - gardner-aa's TR" % setup,
                  comp.channel("A"), 1 - TR, 1e-6)

# The setup names are checked like any option's value.
r = aa_e2e.run_tool(["--print-scene", "zoom"])
t.check("--print-scene zoom is a usage error naming the choices",
        r.rc == 2 and "--print-scene" in r.err
        and "sky, sky_rotated or ellipsoids" in r.err, r)

t.finish()
