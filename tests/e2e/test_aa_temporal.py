# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: flicker (issues 6, 12 and 22), at small sizes.

Runs the built gardner-aa with the sky, rotated sky and ellipsoid cameras
moving forward along their view direction over 8 frames (1% of the deck's
height per frame: under a pixel per frame) against an 8x8 stratified
aa=none reference per frame, then the six sweep skies the same way at a
smaller frame size, and asserts on table.csv, per setup and channel, for
the model's modes with the defaults (model.md §5 revision 3):

* the filtered modes remove most of the flicker of aa=none (flicker: mean
  |frame-to-frame change - the reference's|), and so does TextureSystem;
* box flickers less than truncate, by the margin recorded below, and less
  than revision 2's box (box r2);
* issue 22's target for the default (box): its flicker at most 0.8x the
  4x4 aa=none render's, on every animated setup and channel; and issue
  12's, its "pop" (the error's second difference in time: a jump shows
  there, a gradual change does not) at most truncate's;
* the reference itself changes from frame to frame (the camera moves).

fade against truncate (flicker and pop) is printed as KNOWN lines, not
counted: revision 3's fade is level with truncate on TR and S.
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

ARGS = ["-q", "--setups", "sky,sky_rotated,ellipsoids", "--res", "48x32",
        "--ref", "4", "--frames", "8", "--frame-res", "96x64", "--frame-ref",
        "8", "--time", "0.002", "step=0.01"]
SWEEP = tuple("sweep%d" % k for k in range(1, 7))
SWEEP_ARGS = ["-q", "--setups", ",".join(SWEEP), "--sweep-res", "32x16",
              "--ref", "4", "--frames", "8", "--frame-res", "64x32",
              "--frame-ref", "8", "--time", "0.002", "step=0.01"]
SCENES = ("sky", "sky_rotated", "ellipsoids") + SWEEP
CHANNELS = ("T", "TR", "S")

# The worst ratio over setups and channels measured when the test was
# written: a mode's flicker / none's 0.25 (TextureSystem included),
# box/truncate 0.87 (sweep5 TR), box/box r2 0.93, box at 1 spp / none at
# 4x4 0.53, box's pop / truncate's 0.98 (sweep5 TR; 0.92 on the suite's
# setups).  Deterministic.
MARGINS = {
    "none": 0.5,          # a filtered mode's flicker / none's
    "box_truncate": 0.9,
    "box_r2": 0.97,       # box (revision 3) / box r2 (revision 2)
    "box_4x4": 0.8,       # issue 22's target
    "box_pop": 1.0,       # issue 12's target
}


rows = {}
for name, args in (("out", ARGS), ("sweep", SWEEP_ARGS)):
    out = t.path(name)
    r = run_tool(args + ["--out", out])
    if not t.check("gardner-aa runs (%s)" % " ".join(args[2:4]), r.rc == 0,
                   r):
        t.finish()
    rows.update(aa_table.read(os.path.join(out, "table.csv")))


def value(scene, ch, mode, col="flicker"):
    row = rows.get((scene, ch, mode))
    return None if row is None else row[col]


def at_most(what, lhs, rhs, factor):
    if lhs is None or rhs is None:
        return t.check(what, False, "missing: lhs=%r rhs=%r" % (lhs, rhs))
    return t.check("%s (%.4g vs %.4g: ratio %.2f <= %.2f)"
                   % (what, lhs, rhs, lhs / rhs, factor), lhs <= factor * rhs)


def known(what, lhs, rhs):
    print("KNOWN: %s: %.4g vs %.4g (ratio %.2f) %s" % (
        what, lhs, rhs, lhs / rhs,
        "holds here" if lhs < rhs else "does not hold (docs/aa.md)"))


for scene in SCENES:
    for ch in CHANNELS:
        none = value(scene, ch, "none")
        ref_change = value(scene, ch, "none", "reference_frame_change")
        t.check("%s %s: the reference changes between frames (%.4g)"
                % (scene, ch, ref_change or 0), (ref_change or 0) > 1e-4)
        modes = ["truncate", "fade", "box"]
        if scene != "ellipsoids":
            modes += ["ts trilinear", "ts aniso"]
        for mode in modes:
            at_most("%s %s: %s removes flicker" % (scene, ch, mode),
                    value(scene, ch, mode), none, MARGINS["none"])
        at_most("%s %s: box flickers less than truncate" % (scene, ch),
                value(scene, ch, "box"), value(scene, ch, "truncate"),
                MARGINS["box_truncate"])
        at_most("%s %s: box (revision 3) flickers less than box r2"
                % (scene, ch), value(scene, ch, "box"),
                value(scene, ch, "box r2"), MARGINS["box_r2"])
        at_most("%s %s: target: box at 1 spp flickers at most 0.8x none at "
                "4x4" % (scene, ch), value(scene, ch, "box"),
                value(scene, ch, "none 4x4"), MARGINS["box_4x4"])
        at_most("%s %s: target: box pops less than truncate" % (scene, ch),
                value(scene, ch, "box", "pop"),
                value(scene, ch, "truncate", "pop"), MARGINS["box_pop"])
        known("%s %s: fade flickers less than truncate" % (scene, ch),
              value(scene, ch, "fade"), value(scene, ch, "truncate"))
        known("%s %s: fade pops less than truncate" % (scene, ch),
              value(scene, ch, "fade", "pop"),
              value(scene, ch, "truncate", "pop"))

t.finish()
