# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: gardner-composite never crashes, never hangs and never
writes a silently wrong image, whatever the input.  A scene
nested 30000 deep, a device or a folder as the scene, a scene on standard
input or a FIFO, a background plate larger than the memory limit, output
names at the file system's length limit, the temporaries a killed run
leaves, a million-frame sequence, a display-referred working space, the
plug-in found twice through OIIO_LIBRARY_PATH, and the shipped sequence
scene tools/scenes/drift.json, whose frames move.
"""

import json
import math
import os
import signal
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_robust")

SMALL = {
    "camera": {"position": [0, 0, 0], "look_at": [0, 10, 2], "vfov": 40,
               "resolution": [32, 18]},
    "layers": [{"name": "sky", "type": "plane", "altitude": 100,
                "fx": 0.01, "fy": 0.01}],
}
out_dir = t.path("out")
os.makedirs(out_dir)


def timed(*args, timeout=60, env=None):
    """composite(); a run past `timeout` seconds is a failure, not a hang."""
    try:
        return ce.composite(*args, timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        return e2e.Result([str(a) for a in args], -999, "",
                          "timed out after %d s" % timeout)


def nothing_written(label):
    t.check("%s: nothing written" % label, os.listdir(out_dir) == [],
            os.listdir(out_dir))


# --- The scene file ------------------------------------------------------
# 30000 nested arrays in a comment crashed the recursive keyframe walk
# (exit 139 after 4.5 s and 1.1 GB); the input is in the fuzz corpus.
deep = os.path.join(e2e.SOURCE_DIR, "tests", "fuzz", "corpus", "scene",
                    "regression_deep_nesting.json")
start = time.time()
r = timed(deep, "-q", "-o", os.path.join(out_dir, "deep.exr"), timeout=30)
t.check("30000-deep nesting: exit 1 in under 10 s (%.1f s)"
        % (time.time() - start), r.rc == 1 and time.time() - start < 10, r)
t.check("... the path and the bound named",
        ": comment[0][0][0]" in r.err
        and "nested deeper than 64 arrays and objects" in r.err, r.err)
nothing_written("deep nesting")

# /dev/zero read forever (1.9 GB in 10 s); a folder read as "invalid JSON";
# a missing file gave no reason.
for label, path, needle in (
        ("/dev/zero", "/dev/zero",
         "/dev/zero: is not a regular file (a device or socket); expected a "
         "JSON scene file, a FIFO or - for standard input"),
        ("a folder", t.path(), t.path() + ": is a folder; expected a JSON "
         "scene file"),
        ("a missing file", t.path("missing.json"),
         "missing.json: cannot read the scene file: No such file or "
         "directory")):
    r = timed(path, "-q", "-o", os.path.join(out_dir, "x.exr"), timeout=20)
    t.check("scene %s: exit 1 with %r" % (label, needle),
            r.rc == 1 and needle in r.err, r)
nothing_written("bad scene files")
# A file over the 256 MiB limit is refused from its size, unread (sparse:
# it takes no disk).
big = t.path("big.json")
with open(big, "wb") as f:
    f.truncate(257 << 20)
r = timed(big, "-q", "-o", os.path.join(out_dir, "x.exr"), timeout=20)
t.check("a 257 MiB scene: exit 1, the limit named",
        r.rc == 1 and "bytes, more than the limit of 256 MiB" in r.err, r)

# Standard input and a FIFO are read (bounded as well).
text = json.dumps(SMALL)
p = subprocess.run([ce.COMPOSITE, "-", "-q", "-o", t.path("stdin.exr")],
                   input=text.encode(), stdout=subprocess.PIPE,
                   stderr=subprocess.PIPE, timeout=60)
t.check("scene - (standard input): renders", p.returncode == 0
        and os.path.isfile(t.path("stdin.exr")), p.stderr)
fifo = t.path("scene.fifo")
os.mkfifo(fifo)


def feed():
    with open(fifo, "w") as f:
        f.write(text)


writer = threading.Thread(target=feed)
writer.start()
r = timed(fifo, "-q", "-o", t.path("fifo.exr"))
writer.join(10)
t.check("a FIFO as the scene: renders", r.rc == 0
        and os.path.isfile(t.path("fifo.exr")), r)
if r.rc == 0 and p.returncode == 0:
    t.check("... the same pixels from stdin and the FIFO",
            np.array_equal(e2e.read_image(t.path("stdin.exr")).pixels,
                           e2e.read_image(t.path("fifo.exr")).pixels))

# --- A background plate larger than the memory limit ---------------------
# ImageBuf::read() crashed after its failed allocation (exit 139), for the
# plug-in's images and OpenImageIO's own null reader alike.
for label, image in (
        ("gardner: plate", "gardner:res=40000x40000:channels=rgba"),
        ("null-reader plate", "huge.null?RES=40000x40000&CHANNELS=4"
                              "&TYPE=float")):
    sc = dict(SMALL, background={"image": image,
                                 "colorspace": "Linear Rec.709 (sRGB)"})
    path = ce.write_scene(t, "plate.json", sc)
    r = timed(path, "-q", "--max-memory", "1G", "-o",
              os.path.join(out_dir, "plate.exr"))
    t.check("%s 40000x40000 under --max-memory 1G: exit 1, sized from its "
            "header" % label, r.rc == 1
            and "is 40000x40000 with 4 channel(s), 24414 MiB as float, more "
                "than the" in r.err
            and "raise the limit with --max-memory" in r.err, r)
nothing_written("huge plates")
sc = dict(SMALL, background={"image": "gardner:res=64x36:channels=rgba",
                             "colorspace": "Linear Rec.709 (sRGB)"})
r, img = ce.render(t, sc, "small_plate.exr")
t.check("a 64x36 plate still renders", r.rc == 0 and img is not None, r)

# --- Output names --------------------------------------------------------
# A valid 244-byte name failed after rendering: its temporary
# .NAME.tmp-PID-N passed the 255-byte limit.
good = ce.write_scene(t, "small.json", SMALL)
name244 = os.path.join(out_dir, "n" * 240 + ".exr")
r = timed(good, "-q", "-o", name244)
t.check("a 244-byte output name: renders", r.rc == 0
        and os.path.isfile(name244), r)
t.check("... and leaves only its output", os.listdir(out_dir)
        == [os.path.basename(name244)], os.listdir(out_dir))
for n in os.listdir(out_dir):
    os.remove(os.path.join(out_dir, n))
name256 = os.path.join(out_dir, "n" * 252 + ".exr")
r = timed(good, "-q", "-o", t.path("first.exr"), "-o", name256)
t.check("a 256-byte name: exit 1 before rendering, the limit named",
        r.rc == 1 and "-o " + name256 + ": the file name is 256 bytes, more "
        "than the folder's limit of 255" in r.err, r)
t.check("... no output written, not even the valid one",
        not os.path.exists(t.path("first.exr")))
nothing_written("long names")
for n in os.listdir(out_dir):
    os.remove(os.path.join(out_dir, n))

# The temporaries a SIGKILL'ed run leaves are removed by the next run of
# the same output, once their process is gone; a live process's, and
# another output's, are left alone.
with open("/proc/sys/kernel/pid_max") as f:
    dead = int(f.read()) + 1  # no process can have it
target = os.path.join(out_dir, "k.exr")
stale = os.path.join(out_dir, ".k.exr.tmp-%d-0" % dead)
alive = os.path.join(out_dir, ".k.exr.tmp-%d-0" % os.getpid())
other = os.path.join(out_dir, ".other.exr.tmp-%d-0" % dead)
for p_ in (stale, alive, other):
    with open(p_, "w") as f:
        f.write("partial")
r = timed(good, "-q", "-o", target)
t.check("stale temporaries: the run succeeds", r.rc == 0, r)
t.check("... its own temporary of a dead process is removed",
        not os.path.exists(stale))
t.check("... a live process's and another output's are kept",
        os.path.exists(alive) and os.path.exists(other))
for p_ in (alive, other, target):
    os.remove(p_)
# And a real one: SIGKILL while the EXR is written.  The default scene
# under revision 2's antialiasing keys (model.md §5.6): revision 3's
# sidebands on its ellipsoids took some 15 times as long, past the
# deadline below, and this is about the temporary, not the texture.
default = json.loads(e2e.run([ce.COMPOSITE, "--print-default-scene"]).out)
for layer in default["layers"]:
    layer.update({"aa_phase": "filter", "aa_ramp": "widen"})
args = [ce.COMPOSITE, ce.write_scene(t, "default_r2.json", default), "-q",
        "--res", "640x360", "--samples", "4", "-o", target]
proc = subprocess.Popen(args, stdout=subprocess.DEVNULL,
                        stderr=subprocess.DEVNULL)
left = []
deadline = time.time() + 60
def being_written():
    """The run's temporaries that hold data: the empty one the pre-render
    check creates and removes again is not yet the write."""
    found = []
    for n in os.listdir(out_dir):
        try:
            if n.startswith(".k.exr.tmp-") and os.path.getsize(
                    os.path.join(out_dir, n)) > 0:
                found.append(n)
        except OSError:
            pass  # removed between the listing and the look
    return found


while time.time() < deadline and proc.poll() is None:
    left = being_written()
    if left:
        proc.send_signal(signal.SIGKILL)
        break
    time.sleep(0.002)
proc.wait()
if left and proc.returncode == -signal.SIGKILL:
    t.check("SIGKILL while writing leaves its temporary (nothing can clean "
            "up)", any(n.startswith(".k.exr.tmp-")
                       for n in os.listdir(out_dir)), os.listdir(out_dir))
    r = timed(good, "-q", "-o", target)
    t.check("... the next run of the output removes it",
            r.rc == 0 and os.listdir(out_dir) == ["k.exr"],
            os.listdir(out_dir))
else:
    print("SKIP SIGKILL while writing: the temporary was not caught "
          "(rc %s)" % proc.returncode)
for n in os.listdir(out_dir):
    os.remove(os.path.join(out_dir, n))

# --- A million frames ----------------------------------------------------
# Every frame's scene was read before the first render: more than a minute
# of silence for --frames 0-999999.  Now the frames where keyframed values
# change, and the ends, are checked: a value that goes wrong at the end is
# found at once, before any file is written.
late = dict(SMALL)
late["layers"] = [dict(SMALL["layers"][0],
                       gain={"keyframes": [[41666, 0.5], [41667, -1]]})]
path = ce.write_scene(t, "late.json", late)
start = time.time()
r = timed(path, "-q", "--frames", "0-999999", "-o",
          os.path.join(out_dir, "f.#.exr"), timeout=60)
took = time.time() - start
t.check("--frames 0-999999 with a value wrong at the end: exit 1 in under "
        "10 s (%.1f s)" % took, r.rc == 1 and took < 10, r)
t.check("... the frame and the path named",
        "late.json at frame 999992: layers[0].gain:" in r.err, r.err)
nothing_written("a million frames")

# --- Colour --------------------------------------------------------------
for ws in ("sRGB - Display", "sRGB - Texture", "Raw"):
    r = timed(good, "-q", "--working-space", ws, "-o",
              os.path.join(out_dir, "ws.exr"))
    needle = ("a data space" if ws == "Raw" else
              "the working space must be scene-linear: one of "
              "'ACES2065-1', 'ACEScg', 'Linear Rec.709 (sRGB)'")
    t.check("--working-space %r: refused with %r" % (ws, needle),
            r.rc == 1 and "--working-space: '%s'" % ws in r.err
            and needle in r.err, r)
r = timed(good, "-q", "--working-space", "ACEScg", "-o",
          t.path("acescg.exr"))
t.check("--working-space ACEScg: renders", r.rc == 0, r)
nothing_written("working spaces")
sc = dict(SMALL, background={"color": [1e308, 1e308, 1e308]})
path = ce.write_scene(t, "inf.json", sc)
r = timed(path, "-q", "-o", os.path.join(out_dir, "inf.exr"))
t.check("a background of 1e308: refused (every pixel was inf)",
        r.rc == 1 and "background.color: expected [r, g, b] or [r, g, b, a]"
        " with r, g, b in [0, 65504]" in r.err, r)
nothing_written("an infinite background")

# A plate holding an inf (a float EXR): it would spread into every cloud
# pixel over it; refused, the pixel named.
import OpenImageIO as oiio  # noqa: E402
plate = np.full((18, 32, 4), 0.5, np.float32)
plate[7, 5, 1] = np.inf
spec = oiio.ImageSpec(32, 18, 4, oiio.FLOAT)
spec.channelnames = ("R", "G", "B", "A")
buf = oiio.ImageBuf(spec)
buf.set_pixels(oiio.ROI(), plate)
t.check("an EXR plate with an inf is written", buf.write(t.path("inf.exr")),
        buf.geterror())
sc = dict(SMALL, background={"image": "inf.exr",
                             "colorspace": "Linear Rec.709 (sRGB)"})
path = ce.write_scene(t, "inf_plate.json", sc)
r = timed(path, "-q", "-o", os.path.join(out_dir, "inf.exr"))
t.check("a plate with an inf: refused, the pixel named",
        r.rc == 1 and "inf.exr' at pixel (5, 7) of the frame is not finite "
        "in the working space" in r.err, r)
nothing_written("an infinite plate")

# evolve and time at 1e200: a clear error or a finite image, never NaN.
sc = dict(SMALL)
sc["layers"] = [dict(SMALL["layers"][0], evolve=1e200, time=1e200)]
r, img = ce.render(t, sc, "evolve.exr")
if r.rc == 0:
    t.check("evolve=1e200, time=1e200: every pixel finite",
            bool(np.isfinite(img.pixels).all()))
else:
    t.check("evolve=1e200, time=1e200: exit 1 naming the key",
            r.rc == 1 and ("evolve" in r.err or "time" in r.err), r)

# --- The plug-in's folder ------------------------------------------------
# With OIIO_LIBRARY_PATH at the build's plug-ins (as the README says), the
# program's own folder was added too: "gardner had multiple plugins" three
# times.  Without it, the plug-in next to the program is found.
sc = dict(SMALL, background={"image": "gardner:res=64x36",
                             "colorspace": "Linear Rec.709 (sRGB)"})
path = ce.write_scene(t, "plugin.json", sc)
for label, env in (("OIIO_LIBRARY_PATH set", {"OIIO_LIBRARY_PATH":
                                              e2e.PLUGIN_DIR}),
                   ("OIIO_LIBRARY_PATH unset", {"OIIO_LIBRARY_PATH": None})):
    r = timed(path, "-q", "-o", t.path("plugin.exr"), env=env)
    t.check("%s: a gardner: plate renders, nothing on stderr" % label,
            r.rc == 0 and r.err == "", r)

# --- tools/scenes/drift.json: its frames move ------------------------------
drift = os.path.join(ce.SCENES, "drift.json")
r = timed(drift, "-q", "--frames", "1,240", "--fps", "24", "-o",
          t.path("drift.#.exr"), timeout=300)
if t.check("drift.json --frames 1,240: renders", r.rc == 0, r):
    a = e2e.read_image(t.path("drift.0001.exr"))
    b = e2e.read_image(t.path("drift.0240.exr"))
    t.check("drift.json: 480x270", a.pixels.shape[:2] == (270, 480),
            a.pixels.shape)
    colour = [k for k, n in enumerate(a.channels) if n != "Z"]
    t.check("drift.json: both frames' colour channels finite",
            bool(np.isfinite(a.pixels[..., colour]).all()
                 and np.isfinite(b.pixels[..., colour]).all()))
    t.check("drift.json: Z finite or +inf (no cloud), never NaN",
            not np.isnan(a.channel("Z")).any()
            and not np.isnan(b.channel("Z")).any()
            and (a.channel("Z") > 0).all())
    ca, cb = ce.rgba(a, "cumulus"), ce.rgba(b, "cumulus")
    pa, pb = ce.rgba(a, "altocumulus"), ce.rgba(b, "altocumulus")
    t.check("drift.json: the cumulus is in view (alpha > 0.5 somewhere)",
            ca[..., 3].max() > 0.5, ca[..., 3].max())
    t.check("drift.json: both layers change between frames 1 and 240 "
            "(mean |difference| > 0.005)",
            np.abs(ca - cb).mean() > 0.005 and np.abs(pa - pb).mean() > 0.005,
            (np.abs(ca - cb).mean(), np.abs(pa - pb).mean()))

t.finish()
