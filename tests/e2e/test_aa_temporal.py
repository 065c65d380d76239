# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: flicker (issue 6), at small sizes.

Runs the built gardner-aa with the sky and ellipsoid cameras moving forward
along their view direction over 8 frames (1% of the deck's height per
frame: under a pixel per frame) against an 8x8 stratified aa=none reference
per frame, and asserts on table.csv, per scene and channel:

* series truncation removes most of the flicker of aa=none (flicker: mean
  |frame-to-frame change - the reference's|), and so does TextureSystem;
* box flickers less than truncate, by the margin recorded below;
* fade flickers less than truncate on the ellipsoids, whose footprints
  change as the camera closes in, and fade "pops" less (the error's second
  difference in time: a jump shows there, a gradual fade does not);
* one sample per pixel of box flickers less than 4x4 aa=none samples;
* the reference itself changes from frame to frame (the camera moves).

The issue's "fade below truncate" does not hold on the sky plane, where a
camera moving parallel to the plane keeps every pixel's footprint, so
truncation never switches a term on or off: printed as KNOWN, not counted.
"""

import os
import subprocess
import sys

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import gardner_e2e as e2e  # noqa: E402
from aa_e2e import TOOL, run_tool, tool_env  # noqa: E402

sys.path.insert(0, os.path.join(e2e.SOURCE_DIR, "tools", "gardner-aa"))
import aa_table  # noqa: E402

t = e2e.Test("aa_temporal")

ARGS = ["-q", "--scenes", "sky,ellipsoids", "--res", "48x32", "--ref", "4",
        "--frames", "8", "--frame-res", "96x64", "--frame-ref", "8",
        "--time", "0.002", "step=0.01"]
CHANNELS = ("T", "TR", "S")

# The worst ratio over scenes and channels measured when the test was
# written: a mode's flicker / none's 0.25 (TextureSystem included),
# box/truncate 0.88, fade/truncate on the ellipsoids 0.98, fade's pop /
# truncate's 0.97, box at 1 spp / none at 4x4 0.75.  Deterministic.
MARGINS = {
    "none": 0.5,          # a filtered mode's flicker / none's
    "box_truncate": 0.95,
    "fade_truncate": 1.0,  # ellipsoids only (KNOWN on the sky)
    "fade_pop": 1.0,
    "box_4x4": 0.8,
}


out = t.path("out")
r = run_tool(ARGS + ["--out", out])
if not t.check("gardner-aa runs", r.rc == 0, r):
    t.finish()
rows = aa_table.read(os.path.join(out, "table.csv"))


def value(scene, ch, mode, col="flicker"):
    row = rows.get((scene, ch, mode))
    return None if row is None else row[col]


def at_most(what, lhs, rhs, factor):
    if lhs is None or rhs is None:
        return t.check(what, False, "missing: lhs=%r rhs=%r" % (lhs, rhs))
    return t.check("%s (%.4g vs %.4g: ratio %.2f <= %.2f)"
                   % (what, lhs, rhs, lhs / rhs, factor), lhs <= factor * rhs)


for scene in ("sky", "ellipsoids"):
    for ch in CHANNELS:
        none = value(scene, ch, "none")
        ref_change = value(scene, ch, "none", "reference_frame_change")
        t.check("%s %s: the reference changes between frames (%.4g)"
                % (scene, ch, ref_change or 0), (ref_change or 0) > 1e-4)
        modes = ["truncate", "fade", "box"]
        if scene == "sky":
            modes += ["ts trilinear", "ts aniso"]
        for mode in modes:
            at_most("%s %s: %s removes flicker" % (scene, ch, mode),
                    value(scene, ch, mode), none, MARGINS["none"])
        at_most("%s %s: box flickers less than truncate" % (scene, ch),
                value(scene, ch, "box"), value(scene, ch, "truncate"),
                MARGINS["box_truncate"])
        fade, trunc = value(scene, ch, "fade"), value(scene, ch, "truncate")
        if scene == "ellipsoids":
            at_most("%s %s: fade flickers less than truncate" % (scene, ch),
                    fade, trunc, MARGINS["fade_truncate"])
        else:
            print("KNOWN: %s %s: fade flickers less than truncate: %.4g vs "
                  "%.4g (ratio %.2f) %s" % (
                      scene, ch, fade, trunc, fade / trunc,
                      "holds here" if fade < trunc else
                      "does not hold (docs/aa.md)"))
        at_most("%s %s: fade pops less than truncate" % (scene, ch),
                value(scene, ch, "fade", "pop"),
                value(scene, ch, "truncate", "pop"), MARGINS["fade_pop"])
        at_most("%s %s: box at 1 spp flickers less than none at 4x4"
                % (scene, ch), value(scene, ch, "box"),
                value(scene, ch, "none 4x4"), MARGINS["box_4x4"])
        # The target, measured and reported (docs/aa.md): fade's
        # flicker at most 1/3 of truncate's.
        print("TARGET: %s %s: fade/truncate flicker %.2f (target <= 0.33)"
              % (scene, ch, fade / trunc))

t.finish()
