#!/usr/bin/env python3
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0
"""Time gardner-composite's setup (reading and checking the scene, building
the renderer) against the number of ellipsoids in the scene file: it should
grow linearly, so the time per 1e5 ellipsoids stays flat up to a million.

Each scene is one `ellipsoids` layer of N small ellipsoids (deterministic:
the same file every run), rendered at 8x8 pixels so that the render itself
is negligible; the run is timed with /usr/bin/time (wall seconds, peak
resident memory) and its own summary line (-v) gives the setup time.

    tools/gardner-bench/scene_setup.py [--composite PATH] [--keep DIR] [N ...]

N defaults to 100000 200000 400000 1000000.  PATH defaults to
build/tools/gardner-composite/gardner-composite.  Prints one Markdown row
per N:

    | ellipsoids | scene MB | setup s | s per 1e5 | wall s | peak MB |
"""

import argparse
import os
import random
import re
import subprocess
import sys
import tempfile

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))


def write_scene(path, n):
    """N ellipsoids on a grid ahead of the camera, a few with overrides."""
    rng = random.Random(1985)
    with open(path, "w") as f:
        f.write('{"camera": {"position": [0, 0, 0], "look_at": [0, 1000, 0],'
                ' "vfov": 60, "resolution": [8, 8]},\n'
                ' "layers": [{"name": "puffs", "type": "ellipsoids",'
                ' "ellipsoids": [\n')
        side = int(n ** 0.5) + 1
        for k in range(n):
            x = (k % side - side / 2) * 3.0
            z = (k // side - side / 2) * 3.0
            y = 1000 + rng.uniform(-50, 50)
            extra = ', "gain": 0.6' if k % 10 == 0 else ""
            f.write('%s{"center": [%.1f, %.1f, %.1f], "radii": [1.2, 1.0, '
                    '0.8], "rotation": [0, 0, %.1f]%s}\n'
                    % ("," if k else "", x, y, z, rng.uniform(-30, 30), extra))
        f.write("]}]}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--composite", default=os.path.join(
        SOURCE, "build", "tools", "gardner-composite", "gardner-composite"))
    ap.add_argument("--keep", help="write the scenes into DIR and keep them")
    ap.add_argument("counts", nargs="*", type=int,
                    default=[100000, 200000, 400000, 1000000])
    a = ap.parse_args()
    work = a.keep or tempfile.mkdtemp(prefix="gardner-setup-")
    os.makedirs(work, exist_ok=True)
    print("| ellipsoids | scene MB | setup s | s per 1e5 | wall s | peak MB |")
    print("| ---: | ---: | ---: | ---: | ---: | ---: |")
    for n in a.counts:
        scene = os.path.join(work, "setup_%d.json" % n)
        if not os.path.isfile(scene):
            write_scene(scene, n)
        out = os.path.join(work, "setup_%d.exr" % n)
        r = subprocess.run(
            ["/usr/bin/time", "-f", "TIME %e %M", a.composite, scene, "-v",
             "--threads", "1", "-o", out],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
            universal_newlines=True)
        m = re.search(r"setup ([0-9.]+) s", r.stderr)
        t = re.search(r"TIME ([0-9.]+) ([0-9]+)", r.stderr)
        if r.returncode != 0 or not m or not t:
            sys.exit("gardner-composite failed on %d ellipsoids:\n%s"
                     % (n, r.stderr))
        setup = float(m.group(1))
        print("| %d | %.1f | %.2f | %.3f | %.2f | %.0f |"
              % (n, os.path.getsize(scene) / 1e6, setup, setup / (n / 1e5),
                 float(t.group(1)), int(t.group(2)) / 1024))
        sys.stdout.flush()
        if not a.keep:
            os.remove(scene)
        if os.path.exists(out):
            os.remove(out)


if __name__ == "__main__":
    main()
