# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: the antialiasing suite's invariants (issues 6, 12 and 22),
at small sizes.

Runs the built gardner-aa once on its setups (the sky plane to the
horizon, the same sky seen with heading 35 and roll 20 so that footprints
are turned against the texture axes, the zoom sweep of the plane view, the
ellipsoid field at a grazing angle, and the six sweep skies: the sky at
fixed draws of seed, heading, roll and pitch), 1 sample per pixel against
an 8x8 stratified aa=none reference, and asserts on its table.csv, channel
by channel, for the model's modes with the defaults (model.md §5,
revision 3: aa_phase=sidebands, aa_ramp=expect):

* the claim itself: every mode removes most of the aliased energy of
  aa=none, and each beats none on T, TR and S;
* box (the default) beats truncate, and fade beats truncate on T;
* revision 3 beats revision 2's box (row `box r2`: aa_phase=filter,
  aa_ramp=widen) on every channel, and revision 3's modes beat revision
  1's (rows `r1`: aa_phase=carson, aa_ramp=widen with aa_widen=0,
  revision 1's fade) mode for mode;
* the experiment box+erf (revision 2's box with TR the ramp's expectation
  over σ² alone) beats box r2 on TR and S;
* the TextureSystem rows are there and beat none;
* issue 22's targets for box where they hold at this size; the others are
  printed as KNOWN lines with their figures, not counted, and say so when
  they start to hold.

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

ARGS = ["-q", "--res", "96x64", "--sweep-res", "64x32", "--ref", "8",
        "--zoom-res", "48x48", "--zoom-frames", "6", "--frames", "0",
        "--time", "0.002"]
SWEEP = tuple("sweep%d" % k for k in range(1, 7))
SCENES = ("sky", "sky_rotated", "zoom", "ellipsoids") + SWEEP
SKIES = ("sky", "sky_rotated") + SWEEP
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


# --------------------------------------------------------------------------
# Margins (lhs <= factor * rhs).  The worst ratio over setups and channels
# measured at this configuration when the test was written: alias of a
# mode / none's 0.42 (fade, ellipsoids TR); truncate and fade / none 0.48,
# box / none 0.30; a mode / its revision-1 row 0.70 (truncate, sky_rotated
# T); box / truncate 0.64; box / box r2 0.96 (zoom T; 0.40-0.73 elsewhere);
# box+erf / box r2 on TR and S 0.92; TextureSystem / none 0.47; fade /
# truncate on T 0.99 (zoom), 0.96 (ellipsoids), 0.80-0.89 on the skies.
# Results are deterministic: only a change of the code moves them.
# --------------------------------------------------------------------------
MARGINS = {
    "alias": 0.5,            # filtered alias energy / none's
    "mode_none": 0.6,        # truncate, fade RMSE / none's
    "box_none": 0.4,         # box RMSE / none's
    "revision": 0.85,        # a mode's RMSE / its revision-1 row's
    "box_truncate": 0.75,    # box RMSE / truncate's
    "box_r2": 1.0,           # box (revision 3) / box r2 (revision 2)
    "erf_r2": 0.97,          # box+erf / box r2 on TR and S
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
        at_most("%s %s: box (revision 3) beats box r2 (revision 2)"
                % (scene, ch), value(scene, ch, "box"),
                value(scene, ch, "box r2"), MARGINS["box_r2"])
        if ch == "T":
            at_most("%s T: fade beats truncate" % scene,
                    value(scene, ch, "fade"), value(scene, ch, "truncate"),
                    MARGINS["fade_truncate"])
        else:
            at_most("%s %s: box+erf beats box r2" % (scene, ch),
                    value(scene, ch, "box+erf"), value(scene, ch, "box r2"),
                    MARGINS["erf_r2"])
        if scene != "ellipsoids":
            for mode in ("ts trilinear", "ts aniso"):
                at_most("%s %s: %s beats none" % (scene, ch, mode),
                        value(scene, ch, mode), none, MARGINS["ts_none"])

# Issue 22's targets for the default (box) at this size: on the skies (the
# sweep's too) RMSE within 0.5x ts aniso's on T and 0.9x on TR and S; on
# the zoom 0.6x on each; on the ellipsoids within 1.0x the 4x4 render's on
# T and 1.5x on TR and S.  Where box misses one here it is a KNOWN line
# (docs/aa.md gives the full-size figures): at 8x8 reference samples and a
# few thousand pixels, T on every sky is at 0.52-0.59x ts aniso, TR and S
# on sky and sky_rotated at 0.90-0.94x, sweep3's TR at 0.901x.
LIMITS = {"T": 0.5, "TR": 0.9, "S": 0.9}
KNOWN_TARGETS = {(s, "T") for s in SKIES} | {
    (s, ch) for s in ("sky", "sky_rotated") for ch in ("TR", "S")} | {
    ("sweep3", "TR")}
for scene in SCENES:
    for ch in CHANNELS:
        if scene == "ellipsoids":
            other, factor = "none 4x4", 1.0 if ch == "T" else 1.5
        else:
            other = "ts aniso"
            factor = 0.6 if scene == "zoom" else LIMITS[ch]
        what = "%s %s: target: box within %gx %s" % (scene, ch, factor, other)
        lhs, rhs = value(scene, ch, "box"), value(scene, ch, other)
        if (scene, ch) in KNOWN_TARGETS:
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
