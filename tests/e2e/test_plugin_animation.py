# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: animating the plug-in's texture from oiiotool (model.md §4).

oiiotool renders a sequence from one `gardner:` name: `--frames 1-12` with
`time={FRAME_NUMBER/24}` in the name (oiiotool's expression substitution)
and `-o t.#.exr`.  Checked:

* each frame's `time` is FRAME_NUMBER/24 (the ImageDescription's keys; to
  oiiotool's six significant digits), and
  its T equals the independent numpy model (gardner_spec) at that time, with
  wind and evolve: (x, y) = (X, Y) - offset - wind*time;
* no popping: the mean absolute change of T between consecutive frames
  stays within 1.5x of its average and above 0.5x, for a texture that
  both drifts and evolves.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402,F401  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402
import gardner_spec as spec  # noqa: E402

import numpy as np  # noqa: E402

t = e2e.Test("plugin_animation")

BASE = "gardner:res=64x48:window=0,0,4,3:wind=0.05,0.02,0:evolve=0.8"
r = e2e.oiiotool("--frames", "1-12", BASE + ":time={FRAME_NUMBER/24}",
                 "-d", "float", "-o", t.path("t.#.exr"))
t.check("oiiotool --frames 1-12 renders the sequence", r.rc == 0, r)

frames = []
for k in range(1, 13):
    path = t.path("t.%04d.exr" % k)
    img = t.guard("read frame %d" % k, e2e.read_image, path)
    if img is None:
        break
    desc = img.spec["attribs"].get("ImageDescription", "")
    keys = dict(kv.split("=", 1) for kv in desc.split(": ", 1)[-1].split()
                if "=" in kv)
    # oiiotool prints the expression's value with six significant digits.
    when = float(keys.get("time", "nan"))
    t.check_close("frame %d: time is %d/24 s" % (k, k), when, k / 24.0,
                  5e-6 * k / 24.0)
    frames.append(img.channel("T"))
    if k in (1, 7, 12):
        name = BASE + ":time=%r" % when
        expected = t.guard("numpy model for frame %d" % k, spec.image_for_name,
                           name)
        if expected is not None:
            T = expected[0] if isinstance(expected, tuple) else expected
            t.check_close("frame %d: T equals the numpy model at t=%g"
                          % (k, k / 24.0), img.channel("T"), T, 1e-4)

if len(frames) == 12:
    d = np.array([np.mean(np.abs(frames[k + 1] - frames[k]))
                  for k in range(11)])
    mean = float(np.mean(d))
    print("frame-to-frame mean |dT|: %s (average %.3g)"
          % (" ".join("%.3g" % v for v in d), mean))
    t.check("the texture changes (average |dT| > 1e-3)", mean > 1e-3, d)
    t.check("no frame stands out: every change within [0.5, 1.5] x the "
            "average", np.all(d <= 1.5 * mean) and np.all(d >= 0.5 * mean), d)

t.finish()
