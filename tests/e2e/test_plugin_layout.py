# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: image layout of the plug-in (gardner_input.cpp, model.md §3, 8).

* tiles and scanlines give the same bits, for tile sizes that do not
  divide the image (100x70 in 32x32 and 48x20 tiles), through oiiotool
  and through the bindings (read_image and one read_tile per tile);
* `mip=1`: level m is generated at max(1, W>>m) x max(1, H>>m) with the
  top level's window (model.md §8: "each level is generated, not filtered"),
  i.e. equal bit for bit to a direct render of that size and window;
  log2(max side) + 1 levels; iinfo -a -v lists them; oiiotool -a writes
  them all; maketx makes a .tx of a preset file;
* threads never change a pixel: oiiotool --threads 1 vs 2, and the
  bindings with the global threads attribute 1 vs the default (the 2.4
  bindings have no ImageInput.threads());
* `tileable=1` wraps seamlessly (shifting the window by one pixel shifts
  the image by one column or row, the last one wrapping to the first) and
  rounds fx, fy so that fx*|x1-x0|/2 is a whole number;
* a 65536x65536 virtual MIP texture (32 GiB of float pixels) opens, and a
  tile of level 0 and of level 8 can be read in a process whose peak RSS
  stays below 300 MB, with the values of a direct render of that tile's
  window at the same footprint.
"""

import hashlib
import math
import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402

import numpy as np  # noqa: E402

t = e2e.Test("plugin_layout")

# --------------------------------------------------------------------------
# Tool runs, started together (each tool costs ~0.3 s of CPU to start).
# --------------------------------------------------------------------------

SCAN = "gardner:res=100x70:seed=3"
T32 = SCAN + ":tile=32x32"
T48 = SCAN + ":tile=48x20"
MIP = "gardner:res=128x96:seed=3:mip=1:tile=32x32"
BIG = "gardner:res=512x512:seed=3:tile=64x64:mip=1"
BIG_SCAN = "gardner:res=512x512:seed=3"  # one 256K-pixel read: split rows
TILEABLE = "gardner:res=64x48:seed=3:fx=1.3:tileable=1"

with open(t.path("cumulus.gardner"), "w") as f:
    f.write("# maketx needs a file on disk\nres = 256x128\ntile = 64x64\n"
            "seed = 3\n")

runs = {
    "layout": [e2e.OIIOTOOL, SCAN, "-d", "float", "-o", t.path("scan.exr"),
               T32, "-d", "float", "-o", t.path("t32.exr"),
               T48, "-d", "float", "-o", t.path("t48.exr")],
    "iinfo_mip": [e2e.IINFO, "-a", "-v", MIP],
    "all_levels": [e2e.OIIOTOOL, "-a", MIP, "-d", "float", "-o",
                   t.path("mip.exr")],
    "maketx": [e2e.tool("maketx"), t.path("cumulus.gardner"), "-o",
               t.path("cumulus.tx")],
    "threads1": [e2e.OIIOTOOL, "--threads", "1", BIG, "-d", "float", "-o",
                 t.path("th1.exr"), BIG_SCAN, "-d", "float", "-o",
                 t.path("sc1.exr")],
    "threads2": [e2e.OIIOTOOL, "--threads", "2", BIG, "-d", "float", "-o",
                 t.path("th2.exr"), BIG_SCAN, "-d", "float", "-o",
                 t.path("sc2.exr")],
    "iinfo_tileable": [e2e.IINFO, "-v", TILEABLE],
}
keys = list(runs)
results = dict(zip(keys, e2e.run_many([runs[k] for k in keys], cwd=t.dir)))
for k in keys:
    shown = " ".join(os.path.basename(a) if a.startswith("/") else a
                     for a in runs[k])
    t.check("%s exits 0" % shown, results[k].rc == 0, results[k])


def read_file(path):
    if not t.check("%s was written" % os.path.basename(path),
                   os.path.isfile(path)):
        return None
    img = t.guard("read %s" % path, e2e.read_image, path)
    return None if img is None else img.pixels


# --------------------------------------------------------------------------
# 1. Tiles equal scanlines
# --------------------------------------------------------------------------

scan = t.guard("bindings read %s" % SCAN, ph.read_level, SCAN)
t.check("%s is 100x70, 2 channels" % SCAN,
        scan is not None and scan.shape == (70, 100, 2))
for name, (tw, th) in ((T32, (32, 32)), (T48, (48, 20))):
    info = t.guard("describe %s" % name, ph.describe, name)
    t.check("%s: spec says tiles %dx%d" % (name, tw, th),
            info and (info["tile_width"], info["tile_height"]) == (tw, th),
            info and (info["tile_width"], info["tile_height"]))
    whole = t.guard("read_image %s" % name, ph.read_level, name)
    ph.check_bits(t, "bindings read_image of %s equals the scanline image"
                  % name, whole, scan)
    got = t.guard("read_tile %s" % name, ph.read_by_tiles, name)
    if got is not None:
        tiled, padding = got
        ph.check_bits(t, "bindings read_tile, tile by tile, of %s equals the "
                      "scanline image" % name, tiled, scan)

tool = {tag: read_file(t.path(tag + ".exr")) for tag in ("scan", "t32", "t48")}
ph.check_bits(t, "oiiotool: scanline image equals the bindings' read",
              tool["scan"], scan)
for tag in ("t32", "t48"):
    ph.check_bits(t, "oiiotool: %s image equals the scanline image" % tag,
                  tool[tag], tool["scan"])

# --------------------------------------------------------------------------
# 2. MIP levels: generated at their own size over the same window
# --------------------------------------------------------------------------

W, H = 128, 96
info = t.guard("describe %s" % MIP, ph.describe, MIP)
nlev = int(math.log2(max(W, H))) + 1
sizes = [(max(1, W >> m), max(1, H >> m)) for m in range(nlev)]
window = None
if info:
    t.check("%s has log2(%d)+1 = %d MIP levels" % (MIP, max(W, H), nlev),
            info["levels"] == nlev, "got %d" % info["levels"])
    t.check("%s: level m is max(1,W>>m) x max(1,H>>m)" % MIP,
            info["level_sizes"] == sizes, info["level_sizes"])
    t.check("%s: textureformat and wrapmodes are set" % MIP,
            info["attribs"].get("textureformat") == "Plain Texture"
            and info["attribs"].get("wrapmodes") == "black,black",
            info["attribs"])
    window = info["attribs"].get("gardner:window")
    t.check("%s: gardner:window is the default 0,0,W/H,1" % MIP,
            window is not None
            and list(window) == [0, 0, W / H, 1],  # a double[4]
            window)
levels = t.guard("read every level of %s" % MIP, ph.read_levels, MIP) or []
for m, (w, h) in enumerate(sizes):
    direct_name = "gardner:res=%dx%d:seed=3:window=%s" % (
        w, h, ph.window_text((0, 0, W / H, 1)))
    direct = t.guard("read %s" % direct_name, ph.read_level, direct_name)
    ph.check_bits(t, "level %d (%dx%d) equals %s" % (m, w, h, direct_name),
                  levels[m] if m < len(levels) else None, direct)
    if m == 1 and m < len(levels):
        # Generated, not filtered: a 2x2 box of level 0 is not level 1.
        box = levels[0].reshape(h, 2, w, 2, 2).mean(axis=(1, 3))
        t.check("level 1 is not a 2x2 box filter of level 0 (max diff %.3g)"
                % e2e.max_abs(box, levels[1]),
                e2e.max_abs(box, levels[1]) > 1e-3)

r = results["iinfo_mip"]
m = re.search(r"MIP-map levels:\s*(.*)", r.out)
listed = m.group(1).split() if m else []
t.check("iinfo -a -v %s lists every level %s" % (MIP, sizes),
        listed == ["%dx%d" % s for s in sizes], r.out)

mip_exr = t.path("mip.exr")
if t.check("oiiotool -a %s -o mip.exr wrote mip.exr" % MIP,
           os.path.isfile(mip_exr)):
    r = e2e.iinfo("-v", mip_exr)
    m = re.search(r"MIP-map levels:\s*(.*)", r.out)
    t.check("iinfo -v mip.exr shows the %d MIP levels" % nlev,
            m is not None and m.group(1).split()
            == ["%dx%d" % s for s in sizes], r.out)
    written = t.guard("read mip.exr levels", ph.read_levels, mip_exr) or []
    t.check("mip.exr holds %d levels" % nlev, len(written) == nlev,
            len(written))
    for k in range(min(len(written), len(levels))):
        ph.check_bits(t, "mip.exr level %d equals the plug-in's level %d"
                      % (k, k), written[k], levels[k])

tx = t.path("cumulus.tx")
if t.check("maketx cumulus.gardner -o cumulus.tx wrote cumulus.tx",
           os.path.isfile(tx), results["maketx"]):
    txinfo = t.guard("describe cumulus.tx", ph.describe, tx)
    tx_sizes = [(max(1, 256 >> k), max(1, 128 >> k)) for k in range(9)]
    t.check("cumulus.tx has the 9 MIP levels 256x128 .. 1x1",
            txinfo and txinfo["level_sizes"] == tx_sizes,
            txinfo and txinfo["level_sizes"])
    t.check("cumulus.tx is tiled 64x64",
            txinfo and (txinfo["tile_width"], txinfo["tile_height"])
            == (64, 64))
    tx0 = t.guard("read cumulus.tx level 0", ph.read_level, tx)
    src = t.guard("read cumulus.gardner", ph.read_level,
                  t.path("cumulus.gardner"))
    ph.check_bits(t, "cumulus.tx level 0 equals the preset's pixels", tx0,
                  src)

# --------------------------------------------------------------------------
# 3. Thread counts
# --------------------------------------------------------------------------

for tag1, tag2, name in (("th1", "th2", BIG), ("sc1", "sc2", BIG_SCAN)):
    p1, p2 = t.path(tag1 + ".exr"), t.path(tag2 + ".exr")
    a = t.guard("read %s" % p1, ph.read_levels, p1) if os.path.isfile(p1) \
        else None
    b = t.guard("read %s" % p2, ph.read_levels, p2) if os.path.isfile(p2) \
        else None
    t.check("oiiotool --threads 1 and 2 of %s wrote the same number of "
            "levels (%s)" % (name, a and len(a)),
            a is not None and b is not None and len(a) == len(b))
    for k in range(min(len(a or []), len(b or []))):
        ph.check_bits(t, "%s level %d: oiiotool --threads 1 and --threads 2 "
                      "give the same bits" % (name, k), a[k], b[k])

# The bindings: one child with the global threads attribute at 1, one at the
# default (0: every core), each hashing every level it reads.
HASH_CHILD = """
import hashlib
import plugin_helpers as ph
ph.oiio.attribute("threads", int(sys.argv[1]))
for name in sys.argv[2:]:
    h = hashlib.sha1()
    for level in ph.read_levels(name):
        h.update(level.tobytes())
    print("HASH", name, h.hexdigest())
"""


def child_hashes(threads):
    r = ph.run_child(HASH_CHILD, str(threads), BIG, BIG_SCAN)
    t.check("bindings child with threads=%d ran" % threads, r.rc == 0, r)
    return dict(l.split()[1:3] for l in r.out.splitlines()
                if l.startswith("HASH "))


h1, h0 = child_hashes(1), child_hashes(0)
for name in (BIG, BIG_SCAN):
    here = hashlib.sha1()
    for level in t.guard("read %s" % name, ph.read_levels, name) or []:
        here.update(level.tobytes())
    t.check("bindings %s: threads 1 and the default give the same bits"
            % name, h1.get(name) and h1.get(name) == h0.get(name),
            "%s vs %s" % (h1.get(name), h0.get(name)))
    t.check("bindings %s: this process's read gives the same bits" % name,
            h0.get(name) == here.hexdigest())

# --------------------------------------------------------------------------
# 4. tileable=1
# --------------------------------------------------------------------------

TW, TH = 64, 48
span_x, span_y = TW / TH, 1.0
dx, dy = span_x / TW, span_y / TH
attrs = e2e.iinfo_attributes(results["iinfo_tileable"].out)
try:
    fx, fy = float(attrs["gardner:fx"]), float(attrs["gardner:fy"])
except (KeyError, ValueError):
    fx = fy = float("nan")
t.check("iinfo -v %s: gardner:fx changed from 1.3 (got %r)"
        % (TILEABLE, attrs.get("gardner:fx")), fx == fx and fx != 1.3)
for what, f, span, side in (("fx", fx, span_x, "|x1-x0|"),
                            ("fy", fy, span_y, "|y1-y0|")):
    n = f * span / 2
    t.check("tileable %s=%r: %s*%s/2 = %r is a whole number >= 1"
            % (what, f, what, side, n),
            n == n and n >= 1 - 1e-12 and abs(n - round(n)) < 1e-9)
t.check("tileable rounds to the nearest whole number of cycles: fx = 1.5 "
        "for fx=1.3 over a 4/3 wide window", abs(fx - 1.5) < 1e-12, fx)

orig = t.guard("read %s" % TILEABLE, ph.read_level, TILEABLE)
shift_x = t.guard("read shifted x", ph.read_level, TILEABLE + ":window=%s"
                  % ph.window_text((dx, 0, span_x + dx, span_y)))
shift_y = t.guard("read shifted y", ph.read_level, TILEABLE + ":window=%s"
                  % ph.window_text((0, dy, span_x, span_y + dy)))
if orig is not None and shift_x is not None and shift_y is not None:
    t.check_close("tileable: window shifted one pixel right: columns "
                  "0..W-2 equal the original's 1..W-1",
                  shift_x[:, :-1], orig[:, 1:], 1e-5)
    t.check_close("tileable: the shifted image's last column equals the "
                  "original's column 0 (wraps)", shift_x[:, -1], orig[:, 0],
                  1e-5)
    t.check_close("tileable: window shifted one pixel down: rows 0..H-2 "
                  "equal the original's 1..H-1", shift_y[:-1], orig[1:], 1e-5)
    t.check_close("tileable: the shifted image's last row equals the "
                  "original's row 0 (wraps)", shift_y[-1], orig[0], 1e-5)
    # Control: without tileable the texture does not wrap.
    plain = "gardner:res=64x48:seed=3:fx=1.3"
    p0 = t.guard("read %s" % plain, ph.read_level, plain)
    p1 = t.guard("read shifted", ph.read_level, plain + ":window=%s"
                 % ph.window_text((dx, 0, span_x + dx, span_y)))
    t.check("control: without tileable the last column does not wrap "
            "(max diff %.3g)" % e2e.max_abs(p1[:, -1], p0[:, 0]),
            e2e.max_abs(p1[:, -1], p0[:, 0]) > 1e-3)
t.check("tileable=1 with mip=1 sets wrapmodes periodic,periodic",
        (t.guard("describe", ph.describe, TILEABLE + ":mip=1") or {})
        .get("attribs", {}).get("wrapmodes") == "periodic,periodic")

# --------------------------------------------------------------------------
# 5. A huge virtual texture
# --------------------------------------------------------------------------

N = 65536
HUGE = "gardner:res=%dx%d:tile=64x64:mip=1:seed=3" % (N, N)
WORKER = """
import resource
import numpy as np
import plugin_helpers as ph
inp = ph.oiio.ImageInput.open(sys.argv[1])
assert inp is not None, ph.oiio.geterror()
s = inp.spec()
print("SIZE", s.width, s.height, s.tile_width, s.tile_height)
print("LEVELS", ph.level_count(inp))
tile0 = np.asarray(inp.read_tile(32768, 32768, 0, "float"))
assert inp.seek_subimage(0, 8)
print("LEVEL8", inp.spec().width, inp.spec().height)
tile8 = np.asarray(inp.read_tile(128, 128, 0, "float"))
inp.close()
np.save(sys.argv[2], tile0)
np.save(sys.argv[3], tile8)
print("SELF_MAXRSS_KB", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""
# The worker runs under a fresh wrapper, whose RUSAGE_CHILDREN then is the
# worker's peak RSS alone (this process has run other children).
WRAPPER = """
import resource, subprocess
p = subprocess.run(sys.argv[1:], stdout=subprocess.PIPE,
                   stderr=subprocess.STDOUT)
print(p.stdout.decode(), end="")
print("RC", p.returncode)
print("CHILD_MAXRSS_KB", resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
"""
prelude = ("import sys\nsys.dont_write_bytecode = True\nsys.path.insert(0, %r)\n"
           % ph.HERE)
r = ph.run_child(WRAPPER, ph.PYTHON, "-c", prelude + WORKER, HUGE,
                 t.path("tile0.npy"), t.path("tile8.npy"))
out = r.out
rc = re.search(r"^RC (-?\d+)", out, re.M)
t.check("huge texture worker ran (%s)" % HUGE,
        r.rc == 0 and rc and rc.group(1) == "0", r)
t.check("%s opens at %dx%d with 64x64 tiles" % (HUGE, N, N),
        "SIZE %d %d 64 64" % (N, N) in out, out)
t.check("%s has log2(65536)+1 = 17 levels" % HUGE, "LEVELS 17" in out, out)
t.check("%s level 8 is 256x256" % HUGE, "LEVEL8 256 256" in out, out)
rss = re.search(r"CHILD_MAXRSS_KB (\d+)", out)
rss_mb = int(rss.group(1)) / 1024 if rss else float("inf")
t.check("huge texture: peak RSS of the reading process %.0f MB < 300 MB "
        "(the full level 0 would be 32 GiB)" % rss_mb, rss_mb < 300, out)
for tag, lvl_side, x0 in (("tile0", N, 32768), ("tile8", N >> 8, 128)):
    p = t.path(tag + ".npy")
    tile = np.load(p) if os.path.isfile(p) else None
    # The tile's own window, at the huge level's footprint: 64 pixels of
    # 1/lvl_side each (default window 0,0,1,1 of a square image).
    win = (x0 / lvl_side, x0 / lvl_side, (x0 + 64) / lvl_side,
           (x0 + 64) / lvl_side)
    name = "gardner:res=64x64:seed=3:window=%s" % ph.window_text(win)
    direct = t.guard("read %s" % name, ph.read_level, name)
    ph.check_bits(t, "huge %s at (%d,%d) of the %dx%d level equals %s"
                  % (tag, x0, x0, lvl_side, lvl_side, name), tile, direct)

t.finish()
