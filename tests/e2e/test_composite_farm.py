# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: parts of a frame for render farms.

* `--tile I/4` for I = 1..4 writes four OpenEXRs whose data windows tile
  the frame (2x2 grid, edges at floor(W*c/cols)); stitched with
  `oiiotool --paste` they equal the whole frame bit for bit, in every
  channel (composite, layers, Z), at an odd frame size;
* `--region X0,Y0,X1,Y1` is the same pixels as that window of the whole
  frame;
* docs/farm.md's assembly recipe, run as written: the assembled frame has
  the whole-frame render's channel types (half, Z float) and pixels;
* errors: a region outside the frame, a display output for a part, a tile
  index out of range: usage errors (exit 2), no file written;
* progress off a terminal with -v: a line for every tenth, each once.
"""

import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_farm")

W, H = 101, 57
RES = "%dx%d" % (W, H)


def run(*args):
    return ce.composite("--default-scene", "-q", "--res", RES, "--type",
                        "float", *args)


r = run("-o", t.path("full.exr"))
t.check("the whole frame renders", r.rc == 0, r)
full = t.guard("read full.exr", e2e.read_image, t.path("full.exr"))

tiles = [t.path("tile.%d.exr" % i) for i in range(1, 5)]
results = e2e.run_many([[ce.COMPOSITE, "--default-scene", "-q", "--res", RES,
                         "--type", "float", "--tile", "%d/4" % i, "-o", p]
                        for i, p in enumerate(tiles, 1)], jobs=2)
t.check("--tile 1/4 .. 4/4 exit 0", all(r.rc == 0 for r in results),
        results)

# The 2x2 grid: columns at floor(W*c/2), rows at floor(H*r/2).
xs, ys = [0, W // 2, W], [0, H // 2, H]
expect = [(xs[c], ys[r], xs[c + 1], ys[r + 1]) for r in range(2)
          for c in range(2)]
for i, p in enumerate(tiles):
    if not os.path.isfile(p):
        continue
    out = e2e.iinfo("-v", p).out
    info = e2e.iinfo_attributes(out)
    x0, y0, x1, y1 = expect[i]
    size = re.search(r":\s+(\d+) x\s+(\d+),", out)
    t.check("tile %d/4 holds its data window %d,%d-%d,%d of the %dx%d frame"
            % (i + 1, x0, y0, x1, y1, W, H),
            size is not None
            and (int(size.group(1)), int(size.group(2))) == (x1 - x0, y1 - y0)
            and info.get("pixel data origin", "x=0, y=0") == "x=%d, y=%d" % (x0, y0)
            and info.get("full/display size") == "%d x %d" % (W, H), out)

stitched = t.path("stitched.exr")
r = e2e.oiiotool(tiles[3], tiles[2], tiles[1], tiles[0],
                 "--paste:mergeroi=1", "-", "--paste:mergeroi=1", "-",
                 "--paste:mergeroi=1", "-", "-o", stitched)
t.check("oiiotool --paste stitches the four tiles", r.rc == 0, r)
st = t.guard("read stitched.exr", e2e.read_image, stitched)
if full is not None and st is not None:
    t.check("the stitched tiles have the frame's channels",
            st.channels == full.channels, (st.channels, full.channels))
    t.check("the stitched tiles equal the whole frame bit for bit, every "
            "channel", st.pixels.shape == full.pixels.shape
            and np.array_equal(st.pixels, full.pixels))
    r = e2e.idiff("-a", stitched, t.path("full.exr"))
    t.check("idiff agrees: PASS", r.rc == 0 and "PASS" in r.out, r)

# docs/farm.md's recipe, run as written (bash -e) in a folder whose build/
# and tools/ are this build's and this source tree's: the assembled frame
# has the whole-frame render's channel types (half, Z float) and pixels.
farm_md = open(os.path.join(e2e.SOURCE_DIR, "docs", "farm.md"),
               encoding="utf-8").read()
recipe = next((b for b in re.findall(r"^```sh\n(.*?)^```", farm_md,
                                     re.S | re.M)
               if "--paste" in b and "--tile" in b), "")
scene = re.search(r"(tools/scenes/\S+\.json)", recipe)
res = re.search(r"--res (\d+x\d+)", recipe)
if t.check("docs/farm.md has the recipe that assembles tiles",
           recipe and scene and res, recipe):
    doc = t.path("doc")
    os.makedirs(doc)
    os.symlink(os.path.realpath(ce.BUILD_DIR), os.path.join(doc, "build"))
    os.symlink(os.path.join(e2e.SOURCE_DIR, "tools"),
               os.path.join(doc, "tools"))
    r = e2e.run(["bash", "-e", "-o", "pipefail", "-c", recipe], cwd=doc,
                timeout=600)
    t.check("the recipe runs as written", r.rc == 0, r)
    whole = os.path.join(doc, "whole.exr")
    r = ce.composite(os.path.join(e2e.SOURCE_DIR, scene.group(1)), "--res",
                     res.group(1), "-q", "-o", whole)
    t.check("the whole frame of the recipe's scene renders", r.rc == 0, r)
    frame = os.path.join(doc, "frame.exr")

    def channel_types(path):
        out = e2e.iinfo("-v", path).out
        head = re.search(r"(\d+ channel, \S+) openexr", out)
        chans = re.search(r"channel list: (.*)", out)
        return (head.group(1) if head else None,
                chans.group(1) if chans else None)

    got, want = channel_types(frame), channel_types(whole)
    t.check("the assembled frame has the whole frame's channel types "
            "(%s)" % (want[0],), got == want and want[0] is not None
            and "half" in want[0] and "Z (float)" in (want[1] or ""),
            (got, want))
    r = e2e.idiff("-fail", "0", "-warn", "0", frame, whole)
    t.check("... and its pixels (idiff -fail 0: PASS)",
            r.rc == 0 and "PASS" in r.out, r)

r = run("--region", "10,5,60,40", "-o", t.path("region.exr"))
t.check("--region 10,5,60,40 exits 0", r.rc == 0, r)
reg = t.guard("read region.exr", e2e.read_image, t.path("region.exr"))
if full is not None and reg is not None:
    t.check("the region equals that window of the whole frame",
            np.array_equal(reg.pixels, full.pixels[5:40, 10:60]))

for args, what, message in (
        (["--region", "0,0,102,10"], "a region past the frame's right edge",
         "--region: '0,0,102,10'; expected X0,Y0,X1,Y1, whole pixels with "
         "0 <= X0 < X1 <= 101 and 0 <= Y0 < Y1 <= 57"),
        (["--tile", "5/4"], "tile 5 of 4",
         "--tile: '5/4'; expected I/N with N in 1..65536 and I in 1..N"),
        (["--tile", "2/4", "-o", t.path("bad.png")], "a PNG of a tile",
         "-o %s: a part of a frame (--region, --tile) is written only as "
         "OpenEXR" % t.path("bad.png"))):
    r = run(*args, "-o", t.path("bad.exr")) if "-o" not in args else \
        run(*args)
    t.check("%s: a usage error (exit 2), the message names it" % what,
            r.rc == 2 and message in r.err, r)
    t.check("%s: no file written" % what,
            not os.path.exists(t.path("bad.exr"))
            and not os.path.exists(t.path("bad.png")))

# Progress in a farm's log: stderr is not a terminal here, so -v gives plain
# lines (a line for each tenth, each once, with the time left, no carriage return) and the
# summary; --progress none keeps the summary only; -q neither.

line_form = re.compile(r"gardner-composite: ( [1-9]0%, \d+\.\d s, about "
                       r"\d+\.\d s left|100%, \d+\.\d s)$")
r = ce.composite("--default-scene", "-v", "--res", "320x180", "-o",
                 t.path("log.exr"))
progress = [ln for ln in r.err.splitlines() if "%" in ln]
t.check("-v off a terminal: progress lines, each 'gardner-composite: "
        "NN%, T s, about L s left', the last '100%, T s'",
        r.rc == 0 and "\r" not in r.err and progress
        and all(line_form.match(ln) for ln in progress)
        and progress[-1].startswith("gardner-composite: 100%, "), r)
pct = [int(ln.split()[1].rstrip("%,")) for ln in progress]
t.check("... every tenth, each once, in order (%s)" % pct,
        pct == list(range(10, 101, 10)))
t.check("... and the summary line after them",
        r.err.splitlines()[-1].startswith("gardner-composite: 320x180, "), r)
r = ce.composite("--default-scene", "-v", "--progress", "none", "--res",
                 "64x36", "-o", t.path("log.exr"))
t.check("--progress none -v: the summary only",
        r.rc == 0 and len(r.err.splitlines()) == 1
        and "%" not in r.err, r)
r = ce.composite("--default-scene", "-q", "--progress", "lines", "--frames",
                 "2", "--res", "64x36", "-o", t.path("log.#.exr"))
t.check("--progress lines (even with -q): lines labelled with the frame",
        r.rc == 0 and r.err.splitlines()
        and r.err.splitlines()[-1].startswith(
            "gardner-composite: frame 2: 100%, "), r)
r = ce.composite("--default-scene", "-q", "--res", "64x36", "-o",
                 t.path("log.exr"))
t.check("-q: nothing on stderr", r.rc == 0 and r.err == "", r)

t.finish()
