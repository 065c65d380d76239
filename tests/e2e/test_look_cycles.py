# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: Cycles, the multiple-scattering reference of docs/look.md.
The whole path at a tiny size (32x18, 16 samples, 4 volume bounces, UV
spheres of 16 segments): gardner-povray exports the default scene's cumulus
group, Blender's Cycles renders it through tools/gardner-povray/cycles.py,
and measure.py --reference cycles compares it with gardner-composite's
render of the same scene and camera.  Cycles' silhouette (luminance above
1e-3 of its 99th percentile) matches gardner's ellipsoid outline (alpha >
0.5, every ellipsoid opaque) at IoU >= 0.9 (0.97 measured: the faceted
spheres and the noise at the one-pixel rims), so the camera (position,
orientation, vertical field of view, clip_end) and the union of the
ellipsoids' matrices are right; the sun-facing half is the brighter;
cycles.py's refusals name the option.  Exits 77 (skipped) where blender is
not installed (tools/quickstart.sh installs it).
"""

import json
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

if shutil.which("blender") is None:
    print("test_look_cycles: skipped: blender is not installed (Debian "
          "package blender, in tools/quickstart.sh's packages)")
    sys.exit(77)

t = e2e.Test("look_cycles")
EXPORT = os.path.join(ce.BUILD_DIR, "tools", "gardner-povray",
                      "gardner-povray")
HERE = os.path.join(e2e.SOURCE_DIR, "tools", "gardner-povray")
MEASURE = os.path.join(HERE, "measure.py")
CYCLES = os.path.join(HERE, "cycles.py")
IOU_BOUND = 0.9

t.check("gardner-povray is built", os.path.isfile(EXPORT))
if os.path.isfile(EXPORT):
    out = t.path("m.json")
    r = e2e.run([sys.executable, MEASURE, "default", "--layer", "cumulus",
                 "--reference", "cycles", "--res", "32x18", "--samples",
                 "16", "--bounces", "4", "--segments", "16", "--build",
                 ce.BUILD_DIR, "--work", t.path("work"), "--json", out],
                timeout=300)
    t.check("measure.py --reference cycles runs", r.rc == 0, r)
    if r.rc == 0:
        m = json.load(open(out))
        t.check("the reference is named cycles", m["reference"] == "cycles")
        t.check("Cycles' silhouette matches gardner's outline at IoU >= %g "
                "(%.4f)" % (IOU_BOUND, m["iou"]), m["iou"] >= IOU_BOUND)
        t.check("Cycles' sun-facing half is the brighter (%.3f)"
                % m["ratio_ref"], m["ratio_ref"] > 1)
        img = e2e.read_image(t.path("work", "cycles.exr"))
        t.check("Cycles wrote a 32x18 float EXR of R, G, B",
                img.pixels.shape == (18, 32, 3)
                and img.channels == ["R", "G", "B"]
                and img.spec["format"] == "float", img.spec)

    # cycles.py's refusals, each naming what is wrong; nothing written.
    pov = t.path("work", "cycles.pov")
    bad = t.path("bad.pov")
    with open(bad, "w") as f:
        f.write("// not gardner-povray's\n")
    for args, words in (
            ([pov, t.path("x.exr")], "expected SCENE.pov OUT.exr --res WxH"),
            ([pov, t.path("x.exr"), "--res", "32x0"],
             "--res: '32x0'; expected WxH"),
            ([pov, t.path("x.exr"), "--res", "32x18", "--samples", "0"],
             "--samples: '0'; expected an integer >= 1"),
            ([pov, t.path("x.exr"), "--res", "64x18"],
             "--res 64x18: the .pov's camera has aspect 1.778"),
            ([bad, t.path("x.exr"), "--res", "32x18"],
             "not a scene gardner-povray wrote")):
        saved = os.environ.pop("LD_PRELOAD", None)  # blender is not ours
        try:
            r = e2e.run(["blender", "-b", "--factory-startup", "--python",
                         CYCLES, "--"] + args, timeout=120)
        finally:
            if saved is not None:
                os.environ["LD_PRELOAD"] = saved
        t.check("cycles.py refuses %s: '%s'" % (" ".join(args[2:]), words),
                r.rc != 0 and ("cycles.py: " + words) in r.err + r.out
                and not os.path.exists(t.path("x.exr")), r)
t.finish()
