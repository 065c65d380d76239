#!/usr/bin/env python3
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0
"""Write bench500.json: the benchmark scene of the compositor's issue, a
1920x1080 view of one sky-plane layer and 500 ellipsoids (50 cumulus clouds
of 10 ellipsoids each) spread over a field 4-40 km ahead.  Deterministic:
the same file every run.

    tools/gardner-bench/make_bench.py [N_ELLIPSOIDS] > tools/scenes/bench500.json
"""

import json
import random
import sys

n = int(sys.argv[1]) if len(sys.argv) > 1 else 500
rng = random.Random(1985)
ellipsoids = []
per_cloud = 10
for c in range(n // per_cloud):
    # A cloud: a flat base and puffs stacked on it.
    y = rng.uniform(4000, 40000)
    x = rng.uniform(-0.75, 0.75) * y
    z = rng.uniform(1200, 2200)
    size = rng.uniform(0.6, 1.4)
    for k in range(per_cloud):
        if k == 0:
            r = [1500 * size, 900 * size, 350 * size]
            off = [0, 0, 0]
        else:
            s = size * rng.uniform(0.35, 0.7)
            r = [900 * s, 800 * s, 800 * s]
            off = [rng.uniform(-1000, 1000) * size,
                   rng.uniform(-400, 400) * size,
                   rng.uniform(100, 900) * size]
        ellipsoids.append({
            "center": [round(x + off[0], 1), round(y + off[1], 1),
                       round(z + off[2], 1)],
            "radii": [round(v, 1) for v in r],
            "rotation": [0, 0, round(rng.uniform(-30, 30), 1)],
        })

scene = {
    "camera": {"position": [0, 0, 2], "heading": 0, "pitch": 10, "vfov": 55,
               "resolution": [1920, 1080]},
    "sun": {"azimuth": 215, "elevation": 38, "color": [1.0, 0.97, 0.92],
            "intensity": 1.15},
    "background": {"gradient": {"zenith": [0.035, 0.1, 0.36],
                                "horizon": [0.42, 0.55, 0.76],
                                "exponent": 0.55}},
    "layers": [
        {"name": "cirrus", "type": "plane", "altitude": 7000,
         "terms": "auto", "fx": 0.00011, "fy": 0.00023, "seed": 7,
         "phase": 2.2, "t1": 0.3, "d": 0.35, "ambient": 0.7, "texmix": 0.5},
        {"name": "cumulus", "type": "ellipsoids", "terms": "auto",
         "fx": 0.0011, "fy": 0.0011, "seed": 3, "t1": 0.08, "t2": 0.42,
         "d": 0.22, "ambient": 0.45, "texmix": 0.45, "specmix": 0.1,
         "shininess": 4, "ellipsoids": ellipsoids},
    ],
}
text = json.dumps(scene, indent=1)
sys.stdout.write(text + "\n")
