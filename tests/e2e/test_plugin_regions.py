# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: a region read in bands, in tiles and at once gives the same
bits (gardner_input.cpp, which renders from column and row tables made once
per MIP level in blocks of 256 columns or rows and shared by every read);
and the default tiling rule (docs/plugin.md: a level above 4096x4096
pixels is served in 64x64 tiles unless the name gives `tile`).

* 600x520 (three column blocks, three row blocks): read_image at once
  equals read_scanlines in bands of 7 rows (not dividing a block), a
  region from read_scanlines of rows 250-270 (across a row-block edge),
  and the same texture with tile=64x64 and tile=48x20 read one tile at a
  time and as one read_tiles() of a region across block edges;
* the same with mip=1 at level 1 (300x260), whose tables are its own;
* 4096x4096 stays scanlines, 4097x4096 and 65536x65536 get 64x64 tiles,
  65536x65536:tile=none stays scanlines, and tile=32x16 is kept;
* a default-tiled 8192x8192 texture's tile at (4096, 4032) has the bits of
  rows 4032-4095, columns 4096-4159 of the same texture named tile=none.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402

import numpy as np  # noqa: E402

t = e2e.Test("plugin_regions")
oiio = e2e.oiio

BASE = "gardner:res=600x520:seed=11:terms=auto"


def opened(name):
    inp = oiio.ImageInput.open(name)
    if inp is None:
        raise RuntimeError("cannot open %r: %s" % (name, oiio.geterror()))
    return inp


def hwc(pixels, h, w, c):
    return np.asarray(pixels, dtype=np.float32).reshape(h, w, c)


def read_bands(name, m, band):
    inp = opened(name)
    try:
        inp.seek_subimage(0, m)
        s = inp.spec()
        rows = []
        for y in range(0, s.height, band):
            y1 = min(s.height, y + band)
            rows.append(hwc(inp.read_scanlines(0, m, y, y1, 0, 0,
                                               s.nchannels, "float"),
                            y1 - y, s.width, s.nchannels))
        return np.concatenate(rows, axis=0)
    finally:
        inp.close()


def read_rows(name, m, y0, y1):
    inp = opened(name)
    try:
        inp.seek_subimage(0, m)
        s = inp.spec()
        return hwc(inp.read_scanlines(0, m, y0, y1, 0, 0, s.nchannels,
                                      "float"), y1 - y0, s.width,
                   s.nchannels)
    finally:
        inp.close()


def read_tiles_region(name, m, x0, x1, y0, y1):
    inp = opened(name)
    try:
        inp.seek_subimage(0, m)
        s = inp.spec()
        return hwc(inp.read_tiles(0, m, x0, x1, y0, y1, 0, 1, 0,
                                  s.nchannels, "float"), y1 - y0, x1 - x0,
                   s.nchannels)
    finally:
        inp.close()


def tile_size(name):
    inp = opened(name)
    try:
        s = inp.spec()
        return (s.tile_width, s.tile_height)
    finally:
        inp.close()


for mip, m in (("", 0), (":mip=1", 1)):
    name = BASE + mip
    whole = t.guard("read_image %s level %d" % (name, m), ph.read_level,
                    name, m)
    if whole is None:
        continue
    H, W = whole.shape[:2]
    bands = t.guard("bands of 7 rows", read_bands, name, m, 7)
    ph.check_bits(t, "%s level %d: bands of 7 rows equal the read at once"
                  % (name, m), bands, whole)
    y1 = min(H, 270)  # across the row-block edge at 256
    part = t.guard("rows 250-%d" % y1, read_rows, name, m, 250, y1)
    ph.check_bits(t, "%s level %d: rows 250-%d equal those of the read at "
                  "once" % (name, m, y1), part, whole[250:y1])
    for tile in ("64x64", "48x20"):
        tiled = name + ":tile=" + tile
        got = t.guard("read_tile %s" % tiled, ph.read_by_tiles, tiled, m)
        if got is not None:
            ph.check_bits(t, "%s level %d: tile by tile equals the "
                          "scanline read at once" % (tiled, m), got[0],
                          whole)
    # A tile-aligned region of 64x64 tiles across column and row block
    # edges (256), clipped by the image edge at level 1.
    tiled = name + ":tile=64x64"
    x1, y1 = min(W, 320), min(H, 320)
    region = t.guard("read_tiles %s" % tiled, read_tiles_region, tiled, m,
                     192, 320, 192, 320)
    if region is not None:
        ph.check_bits(t, "%s level %d: read_tiles of x 192-320, y 192-320 "
                      "equals the read at once" % (tiled, m),
                      region[:y1 - 192, :x1 - 192], whole[192:y1, 192:x1])

for name, expected in (("gardner:res=4096x4096", (0, 0)),
                       ("gardner:res=4097x4096", (64, 64)),
                       ("gardner:res=65536x65536", (64, 64)),
                       ("gardner:res=65536x65536:tile=none", (0, 0)),
                       ("gardner:res=65536x65536:tile=32x16", (32, 16))):
    got = t.guard("open %s" % name, tile_size, name)
    t.check("%s: tiles %dx%d (default tiling above 4096x4096 pixels)"
            % (name, expected[0], expected[1]), got == expected, got)

DEFAULT = "gardner:res=8192x8192:seed=2"
tile = t.guard("read_tiles %s" % DEFAULT, read_tiles_region, DEFAULT, 0,
               4096, 4160, 4032, 4096)
rows = t.guard("read_scanlines tile=none", read_rows,
               DEFAULT + ":tile=none", 0, 4032, 4096)
if tile is not None and rows is not None:
    ph.check_bits(t, "%s: the default 64x64 tile at (4096, 4032) has the "
                  "bits of the scanline image" % DEFAULT, tile,
                  rows[:, 4096:4160])

t.finish()
