# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: sequences with gardner-composite --frames.

* `--frames 1-12 --fps 24 -o f.#.exr` writes f.0001.exr ... f.0012.exr
  (oiiotool's wildcards: # four digits, @ one, %0Nd), each frame at time
  frame/fps: frame 6 equals a single render with --time 0.25, bit for bit;
* no popping: the mean absolute change between consecutive frames stays
  within a small multiple of its average, no frame standing out, and the
  sky does move;
* clusters drift with the wind: a cumulus cluster at time t equals the
  same cluster moved by wind*t with its texture offset by as much;
* keyframed values: a camera heading keyed 0 -> 10 degrees over a second
  gives, at 0.5 s, the scene with heading 5 (linear) and at 0.25 s with
  smooth interpolation heading 10*u^2(3-2u);
* errors: several frames without a wildcard; a keyframed value that goes
  out of range late in the range stops the run before any frame is
  written.
"""

import copy
import glob
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_sequence")

W, H = 96, 54
SCENE = {
    "camera": {"position": [0, 0, 2], "heading": 0, "pitch": 12,
               "vfov": 60, "resolution": [W, H]},
    "sun": {"azimuth": 200, "elevation": 40},
    "layers": [
        {"name": "sky", "preset": "stratocumulus", "altitude": 1500,
         "wind": [40, 10, 0], "evolve": 0.3},
        {"name": "cu", "preset": "cumulus", "position": [0, 6000],
         "altitude": 900, "footprint": 1800, "height": 1100, "count": 10,
         "seed": 4, "wind": [30, 0, 0], "evolve": 0.1},
    ],
}
scene_path = ce.write_scene(t, "seq.json", SCENE)


def pixels(path):
    img = t.guard("read %s" % os.path.basename(path), e2e.read_image, path)
    return None if img is None else ce.rgba(img)


# 1. A sequence and its file names.
r = ce.composite(scene_path, "-q", "--frames", "1-12", "--fps", "24",
                 "--type", "float", "-o", t.path("f.#.exr"))
t.check("--frames 1-12 -o f.#.exr exits 0", r.rc == 0, r)
names = sorted(os.path.basename(p) for p in glob.glob(t.path("f.*.exr")))
t.check("it writes f.0001.exr .. f.0012.exr (# is four digits)",
        names == ["f.%04d.exr" % k for k in range(1, 13)], names)
img6 = t.guard("read f.0006.exr", e2e.read_image, t.path("f.0006.exr"))
if img6 is not None:
    a = img6.spec["attribs"]
    t.check("frame 6 records composite:frame 6 and composite:time 0.25",
            a.get("composite:frame") == 6 and a.get("composite:time")
            == "0.25", a)

r = ce.composite(scene_path, "-q", "--time", "0.25", "--type", "float",
                 "-o", t.path("t025.exr"))
t.check("--time 0.25 exits 0", r.rc == 0, r)
f6, t025 = pixels(t.path("f.0006.exr")), pixels(t.path("t025.exr"))
if f6 is not None and t025 is not None:
    t.check("frame 6 at 24 fps is time 0.25 s, bit for bit",
            np.array_equal(f6, t025))

for pattern, expected in (("p.%03d.exr", "p.003.exr"),
                          ("p.@@.exr", "p.03.exr")):
    r = ce.composite(scene_path, "-q", "--frames", "3", "--res", "16x9",
                     "-o", t.path(pattern))
    t.check("-o %s for frame 3 writes %s" % (pattern, expected),
            r.rc == 0 and os.path.isfile(t.path(expected)), r)
r = ce.composite(scene_path, "-q", "--frames", "3", "--framepadding", "2",
                 "--res", "16x9", "-o", t.path("q.#.exr"))
t.check("--framepadding 2 makes # two digits",
        r.rc == 0 and os.path.isfile(t.path("q.03.exr")), r)

# 2. No popping: consecutive frames change by about the same amount.
frames = [pixels(t.path("f.%04d.exr" % k)) for k in range(1, 13)]
if all(f is not None for f in frames):
    d = np.array([np.mean(np.abs(frames[k + 1][..., :3] - frames[k][..., :3]))
                  for k in range(len(frames) - 1)])
    mean = float(np.mean(d))
    print("frame-to-frame mean absolute change: %s (average %.3g)"
          % (" ".join("%.3g" % v for v in d), mean))
    t.check("the sky moves (average change > 1e-4)", mean > 1e-4, d)
    t.check("no frame stands out: every change within 1.5x the average "
            "and above 0.5x", np.all(d <= 1.5 * mean)
            and np.all(d >= 0.5 * mean), d)

# 3. Clusters drift with the wind, their texture with them.
time = 2.0
drift = [30 * time, 0, 0]
moving = copy.deepcopy(SCENE)
moving["layers"] = [copy.deepcopy(SCENE["layers"][1])]
moving["layers"][0]["evolve"] = 0
still = copy.deepcopy(moving)
still["layers"][0]["wind"] = [0, 0, 0]
still["layers"][0]["position"] = [0 + drift[0], 6000]
still["layers"][0]["offset"] = drift
r1, a = ce.render(t, moving, "moving.exr", "--type", "float", "--time",
                  str(time))
r2, b = ce.render(t, still, "still.exr", "--type", "float")
t.check("moving and still clusters render", r1.rc == 0 and r2.rc == 0,
        "%s\n%s" % (r1, r2))
if a is not None and b is not None:
    pa, pb = ce.rgba(a), ce.rgba(b)
    t.check("the cluster is in view", float(np.max(pa[..., 3])) > 0.5)
    t.check_close("a cluster at time 2 with wind 30,0,0 equals it moved by "
                  "60 with its texture offset by 60", pa, pb, 1e-4)

# 4. Keyframes.
keyed = copy.deepcopy(SCENE)
keyed["camera"]["heading"] = {"keyframes": [[0, 0], [1, 10]]}
for heading, when, interp in ((5.0, 0.5, None),
                              (10 * 0.25 ** 2 * (3 - 2 * 0.25), 0.25,
                               "smooth")):
    k = copy.deepcopy(keyed)
    if interp:
        k["camera"]["heading"]["interpolation"] = interp
    plain = copy.deepcopy(SCENE)
    plain["camera"]["heading"] = heading
    r1, a = ce.render(t, k, "key.exr", "--type", "float", "--time",
                      str(when))
    r2, b = ce.render(t, plain, "plain.exr", "--type", "float", "--time",
                      str(when))
    if a is not None and b is not None:
        t.check("heading keyed 0->10 over 1 s (%s) at %g s equals heading "
                "%g" % (interp or "linear", when, heading),
                np.array_equal(ce.rgba(a), ce.rgba(b)))
    else:
        t.check("keyframed renders exit 0", False, "%s\n%s" % (r1, r2))

# 5. Errors.
r = ce.composite(scene_path, "-q", "--frames", "1-3", "-o", t.path("x.exr"))
t.check("several frames and -o without a wildcard: exit 2, says so",
        r.rc == 2 and "-o %s: with several --frames every output needs a "
        "frame-number wildcard" % t.path("x.exr") in r.err, r)
r = ce.composite(scene_path, "-q", "--frames", "1-5x0", "-o",
                 t.path("x.#.exr"))
t.check("--frames 1-5x0: exit 2, names the syntax",
        r.rc == 2 and "--frames: '1-5x0' in '1-5x0': expected frames as "
        "oiiotool's --frames gives them" in r.err, r)

# 6. oiiotool's whole --frames syntax: reversed ranges, y steps, negative
# frames; each frame is the same image as that frame rendered alone.
r = ce.composite(scene_path, "-q", "--frames", "4-1y3,-2", "--res", "16x9",
                 "--type", "float", "-o", t.path("r.#.exr"))
names = sorted(os.path.basename(p) for p in glob.glob(t.path("r.*.exr")))
t.check("--frames 4-1y3,-2 (frames 3, 2, -2) writes r.0002, r.0003 and "
        "r.-002 (OpenImageIO's %04d of -2)",
        r.rc == 0 and names == ["r.-002.exr", "r.0002.exr", "r.0003.exr"],
        (r, names))
r = ce.composite(scene_path, "-q", "--time", str(-2 / 24), "--res", "16x9",
                 "--type", "float", "-o", t.path("m2.exr"))
a, b = pixels(t.path("r.-002.exr")), pixels(t.path("m2.exr"))
t.check("frame -2 is time -2/24 s, bit for bit",
        a is not None and b is not None and np.array_equal(a, b))
img = t.guard("read r.0002.exr", e2e.read_image, t.path("r.0002.exr"))
if img is not None:
    fps = img.spec["attribs"].get("framesPerSecond")
    t.check("a sequence's EXR has framesPerSecond 24/1", fps is not None
            and list(fps) == [24, 1], fps)
r = ce.composite(scene_path, "-q", "--frames", "1-2", "--fps", "23.976",
                 "--res", "16x9", "-o", t.path("n.#.exr"))
img = t.guard("read n.0001.exr", e2e.read_image, t.path("n.0001.exr"))
if img is not None:
    fps = img.spec["attribs"].get("framesPerSecond")
    t.check("--fps 23.976: framesPerSecond 2997/125", fps is not None
            and list(fps) == [2997, 125], fps)

# A #### name: a one-line warning (oiiotool's 16 digits, not Nuke's 4),
# and the file named as oiiotool names it.
r = ce.composite(scene_path, "-q", "--frames", "1-2", "--res", "16x9",
                 "-o", t.path("w.####.exr"))
warn = [line for line in r.err.splitlines() if "warning" in line]
t.check("-o w.####.exr: exit 0, one warning line naming 16 digits",
        r.rc == 0 and len(warn) == 1 and warn[0] == "gardner-composite: "
        "warning: -o %s: '####' is 16 digits in oiiotool's convention (4 per "
        "#), which this follows, not 4 as in Nuke's; for 4 digits write "
        "'@@@@' or give --framepadding 4" % t.path("w.####.exr")
        and os.path.isfile(t.path("w.%016d.exr" % 2)), r)
r = ce.composite(scene_path, "-q", "--frames", "1-2", "--res", "16x9",
                 "--framepadding", "4", "-o", t.path("w.####.exr"))
t.check("... and none with --framepadding 4 (w.0002.exr)",
        r.rc == 0 and "warning" not in r.err
        and os.path.isfile(t.path("w.0002.exr")), r)
late = copy.deepcopy(SCENE)
late["camera"]["vfov"] = {"keyframes": [[0, 60], [1, 200]]}
lpath = ce.write_scene(t, "late.json", late)
r = ce.composite(lpath, "-q", "--frames", "1-24", "--res", "16x9",
                 "-o", t.path("late.#.exr"))
t.check("a keyframed vfov that passes 180 at frame 21: exit 1 naming the "
        "frame and the key", r.rc == 1 and "late.json at frame 21: "
        "camera.vfov: 182.5 is out of range; expected a number of degrees in (0, 180)" in r.err, r)
t.check("... and no frame of the sequence is written",
        glob.glob(t.path("late.*.exr")) == [],
        glob.glob(t.path("late.*")))

t.finish()
