# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: the edge measure of docs/look.md (tools/gallery/edges.py).
On synthetic masks whose thin pixels are known by construction: a filled
disc loses nothing to the 3×3 opening but its one-pixel corners; a
one-pixel line and a two-pixel band are removed whole, and counted as
threads when they are 20 pixels or longer; isolated specks are thin but
no thread; an empty layer gives no figure.  Then edges.py runs on a scene
and its figures agree with the same computation on the layer's alpha.
"""

import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

sys.path.insert(0, os.path.join(e2e.SOURCE_DIR, "tools", "gallery"))
import edges  # noqa: E402

t = e2e.Test("look_edges")

# A square 12 pixels wide: the opening keeps it whole.
a = np.zeros((40, 60), np.float32)
a[10:22, 10:22] = 1
thin, threads, n = edges.thin_fraction(a)
t.check("a 12-pixel square loses nothing", n == 144 and thin == 0
        and threads == 0, (thin, threads, n))

# The square and a one-pixel line 30 long, apart: the line alone is thin,
# and one thread.
a[30, 5:35] = 0.9
thin, threads, n = edges.thin_fraction(a)
t.check("a one-pixel line is removed whole",
        n == 174 and thin == 30 / 174.0 and threads == 30 / 174.0,
        (thin, threads, n))

# A two-pixel band 25 long touching the square's side: thin, one thread
# (the square's own pixels stay).
b = np.zeros((40, 60), np.float32)
b[10:22, 10:22] = 1
b[15:17, 22:47] = 1
thin, threads, n = edges.thin_fraction(b)
t.check("a two-pixel band beside a square is removed, the square kept",
        n == 144 + 50 and thin == 50 / 194.0 and threads == 50 / 194.0,
        (thin, threads, n))

# A three-pixel band stays (the opening keeps anything 3 pixels wide).
c = np.zeros((40, 60), np.float32)
c[15:18, 5:45] = 1
thin, threads, n = edges.thin_fraction(c)
t.check("a three-pixel band stays", thin == 0, (thin, threads, n))

# Specks: thin, but groups under 20 pixels are no thread.
d = np.zeros((40, 60), np.float32)
d[5, 5] = d[20, 30] = 1
d[30, 40:45] = 1
thin, threads, n = edges.thin_fraction(d)
t.check("specks are thin, no thread", n == 7 and thin == 1
        and threads == 0, (thin, threads, n))

# alpha exactly 0.5 is not opaque; nothing opaque gives NaN.
thin, threads, n = edges.thin_fraction(np.full((8, 8), 0.5))
t.check("nothing above 0.5: no figure", n == 0 and math.isnan(thin)
        and math.isnan(threads), (thin, threads, n))

# The script on a scene: one ellipsoid, figures as computed here.
scene = {"camera": {"position": [0, 0, 0], "pitch": 0, "vfov": 40,
                    "resolution": [96, 64]},
         "sun": {"azimuth": 200, "elevation": 30},
         "layers": [{"name": "cu", "type": "ellipsoids", "seed": 3,
                     "fx": 0.0011, "fy": 0.0011, "t1": -0.4, "t2": 0.9,
                     "ellipsoids": [{"center": [0, 4000, 0],
                                     "radii": [900, 700, 700]}]}]}
path = t.path("one.json")
with open(path, "w") as f:
    json.dump(scene, f)
out = t.path("edges.json")
r = e2e.run([sys.executable, os.path.join(e2e.SOURCE_DIR, "tools",
                                          "gallery", "edges.py"),
             path, "--build", ce.BUILD_DIR, "--json", out], timeout=120)
t.check("edges.py runs", r.rc == 0, r)
if r.rc == 0:
    with open(out) as f:
        rows = json.load(f)
    exr = t.path("one.exr")
    r2 = e2e.run([ce.COMPOSITE, path, "-q", "--type", "float", "-o", exr])
    t.check("the scene renders", r2.rc == 0, r2)
    if r2.rc == 0 and len(rows) == 1:
        img = e2e.read_image(exr)
        want = edges.thin_fraction(img.channel("cu.A"))
        got = rows[0]
        t.check("edges.py's figures are the layer's",
                got["layer"] == "cu" and got["opaque_pixels"] == want[2]
                and got["thin"] == want[0] and got["threads"] == want[1]
                and want[2] > 200, (got, want))
    else:
        t.check("one row, for the one layer of ellipsoids", len(rows) == 1,
                rows)
r = e2e.run([sys.executable, os.path.join(e2e.SOURCE_DIR, "tools",
                                          "gallery", "edges.py"),
             path, "--layer", "nope", "--build", ce.BUILD_DIR])
t.check("an unknown layer is named", r.rc != 0 and "'nope'" in r.err, r)
t.finish()
