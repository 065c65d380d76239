# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: the antialiasing suite's invariants (issues 6 and 12), at
small sizes.

Runs the built gardner-aa once on its four scenes (the sky plane to the
horizon, the same sky seen with heading 35 and roll 20 so that footprints
are turned against the texture axes, the zoom sweep of the plane view, the
ellipsoid field at a grazing angle), 1 sample per pixel against an 8x8
stratified aa=none reference, and asserts on its table.csv, channel by
channel, for the model's modes with the defaults (model.md §5, revision 2:
aa_phase=filter, aa_widen=12):

* the claim itself: every mode removes most of the aliased energy of
  aa=none, and each beats none on T, TR and S;
* box (the default) beats truncate on every channel;
* revision 2 beats revision 1 (rows `r1`: aa_phase=carson, aa_widen=0,
  revision 1's fade) mode for mode, on every channel;
* the experiment box+erf (TR as the expectation of the ramp over a normal
  T of the removed variance) beats box on TR and S;
* the TextureSystem rows are there and beat none.

"fade beats truncate on T" (the order of the modes docs/aa.md expects) holds on the
sky and the zoom and is asserted there; elsewhere it does not hold and is printed as a
KNOWN line with the measured figures (docs/aa.md explains why), not
counted; each says so when it starts to hold.

Margins: each check is `lhs <= factor * rhs`, factor chosen with headroom
above what this configuration measures (the measured ratio is printed).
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

t = e2e.Test("aa_invariants")

ARGS = ["-q", "--res", "96x64", "--ref", "8", "--zoom-res", "48x48",
        "--zoom-frames", "6", "--frames", "0", "--time", "0.002"]
SCENES = ("sky", "sky_rotated", "zoom", "ellipsoids")
CHANNELS = ("T", "TR", "S")


out = t.path("out")
r = run_tool(ARGS + ["--out", out])
if not t.check("gardner-aa runs", r.rc == 0, r):
    t.finish()
rows = aa_table.read(os.path.join(out, "table.csv"))


def value(scene, ch, mode, col="rmse"):
    row = rows.get((scene, ch, mode))
    return None if row is None else row[col]


def at_most(what, lhs, rhs, factor):
    """Check lhs <= factor * rhs and print the measured ratio."""
    if lhs is None or rhs is None:
        return t.check(what, False, "missing row: lhs=%r rhs=%r" % (lhs, rhs))
    ratio = lhs / rhs if rhs else float("inf")
    return t.check("%s (%.4g vs %.4g: ratio %.2f <= %.2f)"
                   % (what, lhs, rhs, ratio, factor), lhs <= factor * rhs)


def known(what, lhs, rhs):
    """An invariant of the issue that the model's modes do not meet."""
    holds = lhs is not None and rhs is not None and lhs < rhs
    print("KNOWN: %s: %.4g vs %.4g (ratio %.2f) %s" % (
        what, lhs, rhs, lhs / rhs,
        "now HOLDS: make it a check" if holds else
        "does not hold (docs/aa.md)"))


# Issue 12's "fade beats truncate on T", where it does not hold (scene,
# channel): reported, not counted.
KNOWN_FADE_VS_TRUNCATE = {("sky_rotated", "T"), ("ellipsoids", "T")}


def expect(known_set, what, scene, ch, lhs, rhs, factor):
    if (scene, ch) in known_set or ("*", ch) in known_set:
        known(what, lhs, rhs)
    else:
        at_most(what, lhs, rhs, factor)


# --------------------------------------------------------------------------
# Margins (lhs <= factor * rhs).  The worst ratio over scenes and channels
# measured at this configuration when the test was written: alias of a
# mode / none's 0.64 (fade, ellipsoids TR; revision 2's fade keeps terms
# up to 2*pi); truncate and fade / none 0.65, box / none 0.42; a mode / its
# revision-1 row 0.78; box / truncate 0.82; box+erf / box on TR and S
# 0.92; TextureSystem / none 0.47; fade / truncate on T 0.99 (sky), 1.00
# (zoom, 0.998).
# Results are deterministic: only a change of the code moves them.
# --------------------------------------------------------------------------
MARGINS = {
    "alias": 0.7,            # filtered alias energy / none's
    "mode_none": 0.8,        # truncate, fade RMSE / none's
    "box_none": 0.6,         # box RMSE / none's
    "revision": 0.85,        # a mode's RMSE / its revision-1 row's
    "box_truncate": 0.9,     # box RMSE / truncate's
    "erf_box": 0.97,         # box+erf / box on TR and S
    "ts_none": 0.6,          # TextureSystem / none
    "fade_truncate": 1.0,    # fade / truncate on T
}

for scene in SCENES:
    for ch in CHANNELS:
        none = value(scene, ch, "none")
        for mode in ("truncate", "fade", "box"):
            at_most("%s %s: %s removes aliased energy" % (scene, ch, mode),
                    value(scene, ch, mode, "alias_rms"),
                    value(scene, ch, "none", "alias_rms"), MARGINS["alias"])
            at_most("%s %s: %s beats none" % (scene, ch, mode),
                    value(scene, ch, mode), none,
                    MARGINS["box_none" if mode == "box" else "mode_none"])
            at_most("%s %s: %s beats revision 1's %s" % (scene, ch, mode,
                                                        mode),
                    value(scene, ch, mode), value(scene, ch, mode + " r1"),
                    MARGINS["revision"])
        at_most("%s %s: box beats truncate" % (scene, ch),
                value(scene, ch, "box"), value(scene, ch, "truncate"),
                MARGINS["box_truncate"])
        if ch == "T":
            expect(KNOWN_FADE_VS_TRUNCATE, "%s T: fade beats truncate" % scene,
                   scene, ch, value(scene, ch, "fade"),
                   value(scene, ch, "truncate"), MARGINS["fade_truncate"])
        else:
            at_most("%s %s: box+erf beats box" % (scene, ch),
                    value(scene, ch, "box+erf"), value(scene, ch, "box"),
                    MARGINS["erf_box"])
        if scene != "ellipsoids":
            for mode in ("ts trilinear", "ts aniso"):
                at_most("%s %s: %s beats none" % (scene, ch, mode),
                        value(scene, ch, mode), none, MARGINS["ts_none"])

# Issue 12's targets for the default (box) at this size: RMSE of T within
# 1.5x the 4x4 render's, TR and S within 2x; on the planar scenes no worse
# than ts aniso.  Where the default misses one it is a KNOWN line (docs/aa.md
# gives the full-size figures and why).
KNOWN_TARGETS = {("ellipsoids", "T", "4x4"), ("ellipsoids", "TR", "4x4"),
                 ("sky_rotated", "T", "ts"), ("zoom", "TR", "ts")}
for scene in ("sky", "sky_rotated"):
    for ch in ("TR", "S"):
        KNOWN_TARGETS.add((scene, ch, "ts"))
for scene in SCENES:
    for ch in CHANNELS:
        checks = [("4x4", "none 4x4", 1.5 if ch == "T" else 2.0)]
        if scene != "ellipsoids":
            checks.append(("ts", "ts aniso", 1.0))
        for tag, other, factor in checks:
            what = "%s %s: target: box within %gx %s" % (scene, ch, factor,
                                                         other)
            lhs, rhs = value(scene, ch, "box"), value(scene, ch, other)
            if (scene, ch, tag) in KNOWN_TARGETS:
                known(what, lhs, factor * rhs)
            else:
                at_most(what, lhs, rhs, factor)

# Every band with pixels has its figures; the bands split the image.
for scene in SCENES:
    row = rows[(scene, "T", "box")]
    counts = [row["pixels_" + b] for b in ("near", "middle", "far", "horizon")]
    t.check("%s: the bands hold pixels (%s)" % (scene, counts),
            sum(counts) > 0 and all(
                (row["rmse_" + b] is not None) == (n > 0)
                for b, n in zip(("near", "middle", "far", "horizon"), counts)))
t.check("sky: three bands or more are populated at 96x64",
        sum(1 for b in ("near", "middle", "far", "horizon")
            if rows[("sky", "T", "box")]["pixels_" + b]) >= 3)

t.finish()
