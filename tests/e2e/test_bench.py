# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: gardner-bench prints every row docs/benchmarks.md names
(plane bulk, the plug-in read on 1 and 2 threads, plain, packet, sky view,
compositor on 1 and 2 threads and per sample, libnoise, the scene reader
at two sizes with the ratio of their times per ellipsoid), each with a
positive time; a scene that cannot be read is refused (exit 2, naming
it) before anything is timed, and so is a bad --res.  Speed itself is
measured by the benchmark, not asserted here.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("bench")
BENCH = os.path.join(ce.BUILD_DIR, "tools", "gardner-bench", "gardner-bench")

r = e2e.run([BENCH, "--res", "32x16", "--repeat", "1"])
t.check("a small run exits 0", r.rc == 0, r)
rows = {}
for line in r.out.splitlines():
    f = line.split()
    if len(f) == 5:
        try:
            rows[f[0]] = [float(x) for x in f[1:]]
        except ValueError:
            pass
expected = ["bulk", "bulk-sse2", "plugin1", "plugin2", "plain", "sky",
            "skyplain", "composite1", "composite2", "compositeplain",
            "libnoise"]
for name in expected:
    t.check("row %s is printed with a positive time" % name,
            name in rows and rows[name][1] > 0, r)
t.check("a packet row names its instruction set",
        any(k.startswith("packet-") for k in rows), r)
t.check("the bulk row is the unit of the ratios",
        "bulk" in rows and rows["bulk"][3] == 1.0, r)
reads = sorted((int(k.split("-")[1]), v) for k, v in rows.items()
               if k.startswith("scene_read-"))
t.check("two scene_read rows, the second scene 4 times the first",
        len(reads) == 2 and reads[1][0] == 4 * reads[0][0], r)
if len(reads) == 2:
    (n0, small), (n1, large) = reads
    t.check("scene_read: ns per ellipsoid is the time over the count",
            abs(small[1] - small[0] * 1e6 / n0) <= 0.01 * small[1] + 0.01, r)
    t.check("scene_read: the smaller is the unit, the larger's ratio is its "
            "time per ellipsoid over the smaller's",
            small[3] == 1.0
            and abs(large[3] - large[1] / small[1]) <= 0.01 * large[3], r)

r = e2e.run([BENCH, "--res", "2048x2048", "--scene", t.path("none.json")])
t.check("an unreadable --scene: exit 2 naming it, before any case runs",
        r.rc == 2 and "--scene: " + t.path("none.json") in r.err
        and "bulk" not in r.out, r)

r = e2e.run([BENCH, "--res", "0x5"])
t.check("a bad --res: exit 2 with the key table's range, nothing timed",
        r.rc == 2 and "gardner-bench: --res: '0x5' is out of range; expected "
        "WxH with W and H integers from 1 to 65536" in r.err
        and "bulk" not in r.out, r)

r = e2e.run([BENCH, "--help"])
t.check("--help lists --scene and --isa",
        r.rc == 0 and "--scene" in r.out and "--isa" in r.out, r)
t.finish()
