# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: gardner-aa as a tool (issues 6 and 12).

* Outputs: table.txt (with the targets), table.csv, profile.csv and, per
  setup (the sweep skies too), the reference, every render and its
  difference image, with the documented channels; each difference image is
  render - reference.
* It measures what users get: its sky renders equal the plug-in's
  `view=sky` T and TR bit for bit in every aa mode, with the defaults
  (revision 3), as revision 1 (aa_phase=carson:aa_ramp=widen:aa_widen=0,
  fade at half the cutoff) and as revision 2's box
  (aa_phase=filter:aa_ramp=widen), and its shaded result equals the
  plug-in's R (color 1, premultiplied); a sweep sky is the plug-in's sky
  at the sweep's seed, heading, roll and pitch.
* Its own evaluators agree with the library's: with aa_cutoff so large
  that fade keeps every term, fade and fade r1 equal none.
* Determinism: two runs on 1 and 2 threads write the same pixels and the
  same table (all but the timing column).
* --help lists every option and exits 0; --version prints the project's
  version (CMakeLists.txt's) and exits 0.
* Errors: bad options and keys exit 2 with a message naming the option
  and what is expected; a failing run, or one stopped by SIGTERM, leaves
  the output folder as it was (no partial outputs, no staging folder).
* plot.py draws its two PNGs from the output folder.
"""

import csv
import json
import os
import re
import signal
import subprocess
import sys
import time

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import gardner_e2e as e2e  # noqa: E402
from aa_e2e import TOOL, run_tool, tool_env  # noqa: E402

import numpy as np  # noqa: E402

t = e2e.Test("aa_tool")

PLOT = os.path.join(e2e.SOURCE_DIR, "tools", "gardner-aa", "plot.py")
SMALL = ["-q", "--res", "48x32", "--sweep-res", "32x16", "--ref", "4",
         "--zoom-res", "24x24", "--zoom-frames", "3", "--frames", "3",
         "--frame-res", "24x16", "--frame-ref", "2", "--time", "0"]
MODES = ["none", "truncate", "fade", "box", "truncate r1", "fade r1",
         "box r1", "box r2", "box+erf", "none 4x4"]
SWEEP = tuple("sweep%d" % k for k in range(1, 7))
SCENES = ("sky", "sky_rotated", "zoom", "ellipsoids") + SWEEP
TS_MODES = ["ts trilinear", "ts aniso"]



def stem(mode):
    return mode.replace(" ", "_").replace("+", "_")


def channels(path):
    """{name: (H, W) array}, by name: OpenEXR stores channels sorted."""
    img = e2e.read_image(path)
    return {n: img.pixels[:, :, k] for k, n in enumerate(img.channels)}


def listing(folder):
    return sorted(os.listdir(folder)) if os.path.isdir(folder) else None


def snapshot(folder):
    return {f: e2e.file_bytes(os.path.join(folder, f))
            for f in listing(folder) or []}


# --------------------------------------------------------------------------
# One run: its outputs
# --------------------------------------------------------------------------
out1 = t.path("run1")
r = run_tool(SMALL + ["--threads", "1", "--out", out1, "seed=3"])
if not t.check("a small run succeeds", r.rc == 0, r):
    t.finish()
files = listing(out1)
expected = {"table.txt", "table.csv", "profile.csv"}
for scene in SCENES:
    expected.add("%s_reference.exr" % scene)
    for m in MODES + (TS_MODES if scene != "ellipsoids" else []):
        expected.add("%s_%s.exr" % (scene, stem(m)))
        expected.add("%s_%s_diff.exr" % (scene, stem(m)))
t.check("every output is written, nothing else (%d files)" % len(files),
        set(files) == expected,
        "missing %s, extra %s" % (sorted(expected - set(files)),
                                  sorted(set(files) - expected)))
table_txt = open(os.path.join(out1, "table.txt")).read()
t.check("table.txt has the table and the targets",
        "Targets (issue 22, docs/aa.md)" in table_txt
        and "rmse/4x4" in table_txt and "rmse/ts aniso" in table_txt
        and "ns/px" in table_txt, table_txt[:2000])
t.check("the targets hold every sweep sky to the sky's limits, with its "
        "flicker", all(re.search(r"^%s +T +rmse/ts aniso [0-9.]+ \((met|MISSED),"
                                 r" <= 0\.5\)  flicker/4x4" % s, table_txt,
                                 re.M) for s in SWEEP), table_txt[-4000:])
t.check("the header lists the sweep's draws",
        all(re.search(r"^%s: 32x16, the sky at seed [0-9]+, heading" % s,
                      table_txt, re.M) for s in SWEEP), table_txt[:3000])
t.check("the table goes to stdout too", r.out == table_txt,
        "stdout and table.txt differ")
with open(os.path.join(out1, "table.csv"), newline="") as f:
    csv_rows = list(csv.DictReader(f))
header = list(csv_rows[0].keys())
t.check("table.csv has the documented columns",
        header[:6] == ["setup", "channel", "mode", "spp", "rmse", "max"]
        and "alias_rms" in header and "flicker" in header
        and "pop" in header and "ns_per_pixel" in header, header)
planar = len(SCENES) - 1  # every setup but the ellipsoids has ts rows
t.check("table.csv: one row per setup, channel and render, and one per "
        "reference", len(csv_rows) == len(SCENES) + 3 * (
            planar * (len(MODES) + 2) + len(MODES)), len(csv_rows))
prof = open(os.path.join(out1, "profile.csv")).read().splitlines()
t.check("profile.csv has rows for the plot",
        prof[0] == "setup,mode,channel,quantity,lo,hi,pixels,rmse"
        and len(prof) > 50, prof[:3])

ref = channels(os.path.join(out1, "sky_reference.exr"))
t.check("the reference holds T, TR, S, nu, distance and measured",
        sorted(ref) == ["S", "T", "TR", "distance", "measured", "nu"],
        sorted(ref))
ok = True
for m in MODES + TS_MODES:
    img = channels(os.path.join(out1, "sky_%s.exr" % stem(m)))
    diff = channels(os.path.join(out1, "sky_%s_diff.exr" % stem(m)))
    for c in ("T", "TR", "S"):
        if e2e.max_abs(diff[c], img[c] - ref[c]) > 1e-6:
            ok = False
t.check("every difference image is render - reference", ok)
zoom = channels(os.path.join(out1, "zoom_fade.exr"))
t.check("the zoom frames are stacked top to bottom (24 x 3*24)",
        zoom["T"].shape == (72, 24), zoom["T"].shape)

# --------------------------------------------------------------------------
# What the plug-in serves
# --------------------------------------------------------------------------
# The model's rows take the defaults (revision 3); the r1 rows are revision
# 1's keys, box r2 revision 2's (model.md §5.6).  gardner-aa renders through
# the scene renderer's packets, the plug-in's sky view through its own
# loop; both call the library's evaluators and filtered_translucency(), so
# the values agree bit for bit (SPEC 5.7 would allow 1e-5).
PLUGIN_KEYS = {"none": "aa=none", "truncate": "aa=truncate", "fade": "aa=fade",
               "box": "aa=box",
               "truncate r1": "aa=truncate:aa_phase=carson:aa_ramp=widen:"
                              "aa_widen=0",
               "fade r1": "aa=fade:aa_cutoff=0.5:aa_phase=carson:"
                          "aa_ramp=widen:aa_widen=0",
               "box r1": "aa=box:aa_phase=carson:aa_ramp=widen:aa_widen=0",
               "box r2": "aa=box:aa_phase=filter:aa_ramp=widen"}


def same_as_plugin(setup, mode, res, camera, keys):
    """The setup's render of `mode` against the plug-in's view=sky."""
    mine = channels(os.path.join(out1, "%s_%s.exr" % (setup, stem(mode))))
    name = ("gardner:res=%s:view=sky:altitude=2:fov=40:%s:%s:channels=T,TR,R,A"
            % (res, camera, keys))
    img = t.guard("read %s" % name, e2e.read_image, name)
    if img is None:
        return
    t.check("%s %s: T and TR equal the plug-in's view=sky bit for bit"
            % (setup, mode), np.array_equal(mine["T"], img.channel("T"))
            and np.array_equal(mine["TR"], img.channel("TR")),
            "max |dT| %g, |dTR| %g" % (
                e2e.max_abs(mine["T"], img.channel("T")),
                e2e.max_abs(mine["TR"], img.channel("TR"))))
    t.check_close("%s %s: S equals the plug-in's R" % (setup, mode),
                  mine["S"], img.channel("R"), 1e-6)


for mode, keys in PLUGIN_KEYS.items():
    same_as_plugin("sky", mode, "48x32", "pitch=10:seed=3", keys)
# A sweep sky is the plug-in's sky at the sweep's seed and camera, which
# --print-scene gives exactly (the header rounds the angles).
for setup in ("sweep1", "sweep4"):
    r = run_tool(SMALL + ["--print-scene", setup])
    if not t.check("--print-scene %s prints its scene" % setup, r.rc == 0, r):
        continue
    scene = json.loads(r.out)
    cam, layer = scene["camera"], scene["layers"][0]
    t.check("%s: the scene is the sweep's size, 32x16" % setup,
            cam["resolution"] == [32, 16], cam)
    camera = "heading=%r:roll=%r:pitch=%r:seed=%d" % (
        cam["heading"], cam["roll"], cam["pitch"], layer["seed"])
    for mode in ("box", "box r2"):
        same_as_plugin(setup, mode, "32x16", camera, PLUGIN_KEYS[mode])


# --------------------------------------------------------------------------
# Determinism and threads
# --------------------------------------------------------------------------
out2 = t.path("run2")
r2 = run_tool(SMALL + ["--threads", "2", "--out", out2, "seed=3"])
t.check("the second run succeeds", r2.rc == 0, r2)
same = True
for f in files:
    if f.endswith(".exr"):
        a = e2e.read_image(os.path.join(out1, f)).pixels
        b = e2e.read_image(os.path.join(out2, f)).pixels
        if not np.array_equal(a, b):
            same = False
            print("      differs: %s" % f)
t.check("1 and 2 threads write the same pixels", same)


def without_time(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    col = rows[0].index("ns_per_pixel")
    return [r[:col] + r[col + 1:] for r in rows]


t.check("... and the same table, but for the timings",
        without_time(os.path.join(out1, "table.csv"))
        == without_time(os.path.join(out2, "table.csv")))

# --------------------------------------------------------------------------
# The tool's evaluators against the library's
# --------------------------------------------------------------------------
out3 = t.path("run3")
r3 = run_tool(SMALL + ["--setups", "sky,ellipsoids", "--no-texture-system",
                       "--out", out3, "aa_cutoff=1e9", "seed=5"])
t.check("a run with aa_cutoff=1e9 succeeds", r3.rc == 0, r3)
# On the ellipsoids aa_ramp=expect takes the limb function's change across
# the pixel into s² even where no term is filtered (SPEC 5.6), so revision
# 1's TR (eq. 11 itself) differs from none's there; T stays equal.
for scene in ("sky", "ellipsoids"):
    base = channels(os.path.join(out3, "%s_none.exr" % scene))
    for m in ("fade", "fade r1"):
        other = channels(os.path.join(out3, "%s_%s.exr" % (scene, stem(m))))
        same = ("T",) if (scene, m) == ("ellipsoids", "fade r1") \
            else ("T", "TR", "S")
        t.check("%s, every term kept: %s equals none on %s"
                % (scene, m, ", ".join(same)),
                all(e2e.max_abs(other[c], base[c]) <= 1e-6 for c in same),
                {c: e2e.max_abs(other[c], base[c]) for c in base})
other = channels(os.path.join(out3, "ellipsoids_fade_r1.exr"))
t.check("ellipsoids, every term kept: none's TR has the limb term, "
        "revision 1's not", e2e.max_abs(other["TR"], base["TR"]) > 1e-3,
        e2e.max_abs(other["TR"], base["TR"]))

# The --sidebands experiment is the series itself where the footprint
# filters nothing: with low base frequencies, at the pixels whose footprint
# is under 1e-5 base periods, its Jacobi-Anger sum equals eq. 6/7 (none),
# up to the sidebands it leaves out past |n| = 8 (J_9(pi/2) = 2e-7 for the
# sky's phase; J_9(pi) = 1.3e-4 for eq. 7's zphase, whence 2e-5 there).
out4 = t.path("run4")
r4 = run_tool(SMALL + ["--setups", "sky,ellipsoids", "--no-texture-system",
                       "--no-revision-1", "--no-erf", "--sidebands",
                       "--frames", "0", "--out", out4, "fx=1e-5", "fy=1e-5",
                       "seed=5"])
t.check("a run with --sidebands succeeds", r4.rc == 0, r4)
for scene, tol in (("sky", 1e-6), ("ellipsoids", 2e-5)):
    ref = channels(os.path.join(out4, "%s_reference.exr" % scene))
    base = channels(os.path.join(out4, "%s_none.exr" % scene))
    other = channels(os.path.join(out4, "%s_box_sb.exr" % scene))
    near = (ref["measured"] > 0.5) & (ref["nu"] < 1e-5)
    t.check("%s, nothing filtered: box+sb equals none to %g (%d pixels, T "
            "spans %.3g)" % (scene, tol, near.sum(),
                             float(np.ptp(base["T"][near]))
                             if near.any() else 0),
            near.sum() > 50 and float(np.ptp(base["T"][near])) > 3e-4
            and e2e.max_abs(other["T"][near], base["T"][near]) <= tol,
            e2e.max_abs(other["T"][near], base["T"][near])
            if near.any() else "no pixel")

# --------------------------------------------------------------------------
# --help and --version
# --------------------------------------------------------------------------
OPTIONS = ["--setups", "--res", "--sweep-res", "--zoom-res", "--zoom-frames",
           "--ref", "--frames", "--frame-res", "--frame-ref",
           "--no-revision-1", "--no-revision-2", "--no-erf", "--sidebands",
           "--no-texture-system", "--bake-max", "--time", "--threads",
           "--out", "--print-scene", "--quiet", "-q", "-h", "--help",
           "--version"]
for flag in ("--help", "-h"):
    r = run_tool([flag])
    missing = [o for o in OPTIONS if o + " " not in r.out]
    t.check("%s exits 0 and lists every option" % flag,
            r.rc == 0 and not missing and r.err == "", (missing, r))
with open(os.path.join(e2e.SOURCE_DIR, "CMakeLists.txt")) as f:
    version = re.search(r"project\(gardner VERSION ([0-9.]+)", f.read()).group(1)
r = run_tool(["--version"])
t.check("--version prints the project's version, %s" % version,
        r.rc == 0 and r.out == version + "\n", r)

# --------------------------------------------------------------------------
# Errors: message, exit code, no partial outputs
# --------------------------------------------------------------------------
before = snapshot(out1)
BAD = [
    (["--res", "0x5"], "option '--res'", "expected WxH"),
    (["--ref", "6"], "option '--ref'", "a multiple of 4"),
    (["--setups", "sky,moon"], "option '--setups'",
     "sky, sky_rotated, zoom, ellipsoids, sweep1, sweep2, sweep3, sweep4, "
     "sweep5, sweep6"),
    (["--bogus"], "unknown option '--bogus'", ""),
    (["--out"], "--out needs a value", ""),
    (["gain=1.5"], "key 'gain'", "expected a number in (0, 1)"),
    (["seeds=3"], "unknown key 'seeds'",
     "did you mean 'seed'? Expected one of the model keys"),
    (["aa=box"], "key 'aa'", "every row sets its own mode"),
    (["pitch=100"], "key 'pitch'", "a number of degrees in [-90, 90]"),
]
saved_asan = os.environ.get("ASAN_OPTIONS")
os.environ.update({k: v for k, v in tool_env().items()
                   if k == "ASAN_OPTIONS"})
results = e2e.run_many([[TOOL] + SMALL + ["--out", out1] + args
                        for args, _, _ in BAD])
if saved_asan is None:
    os.environ.pop("ASAN_OPTIONS", None)
else:
    os.environ["ASAN_OPTIONS"] = saved_asan
for (args, needle, expected_text), r in zip(BAD, results):
    label = " ".join(args)
    t.check("%s: exits 2 and says %r %r" % (label, needle, expected_text),
            r.rc == 2 and needle in r.err and expected_text in r.err, r)
r = run_tool(SMALL + ["--out", out1, "pitch=-30"])
t.check("a camera that sees no plane: exits 1 and says so",
        r.rc == 1 and "sees no plane" in r.err, r)
t.check("after every failure the output folder is as it was",
        snapshot(out1) == before, listing(out1))
fresh = t.path("never")
r = run_tool(SMALL + ["--out", fresh, "pitch=-30"])
t.check("a failing run creates no output folder",
        r.rc == 1 and not os.path.exists(fresh), listing(fresh))

# Stopped half way: nothing new, nothing staged.
p = subprocess.Popen([TOOL, "-q", "--res", "256x128", "--ref", "16",
                      "--out", out1], stdout=subprocess.DEVNULL,
                     stderr=subprocess.PIPE, env=tool_env())
time.sleep(1.5)
p.send_signal(signal.SIGTERM)
p.wait(timeout=60)
t.check("SIGTERM stops the run", p.returncode != 0, p.returncode)
t.check("... and leaves the output folder as it was",
        snapshot(out1) == before, listing(out1))

# --------------------------------------------------------------------------
# The plot
# --------------------------------------------------------------------------
r = e2e.run([sys.executable, PLOT, out1, "--dest", t.dir, "--prefix", "x_"])
t.check("plot.py runs", r.rc == 0, r)
for name in ("x_error_vs_distance.png", "x_horizon.png", "x_readme.png"):
    path = t.path(name)
    ok = os.path.isfile(path) and e2e.file_bytes(path)[:8] == b"\x89PNG\r\n\x1a\n"
    t.check("plot.py writes %s" % name, ok)
r = e2e.run([sys.executable, PLOT, t.path("nothing-here")])
t.check("plot.py on a folder without results fails with a message",
        r.rc != 0 and "plot.py:" in r.err, r)

t.finish()
