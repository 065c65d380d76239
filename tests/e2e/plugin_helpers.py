# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Helpers shared by the test_plugin_*.py end-to-end tests, on top of
gardner_e2e (which finds the tools and the plug-in and must be imported
first: it sets OIIO_LIBRARY_PATH before OpenImageIO is imported).

* reading one MIP level, every level, or one tile through the bindings;
* the spec of a name (size, tiles, levels, metadata) without its pixels,
  and a typed attribute compared with its key's text;
* bit-for-bit comparison with a useful failure detail;
* the plug-in's "gardner: ..." messages in a tool's stderr;
* a child process of the bindings (for per-process settings, memory use
  and stderr capture) and a batch "open these names" child;
* a check for a name that must fail: non-zero exit, message texts, and no
  output file.
"""

import json
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import gardner_e2e as e2e  # noqa: E402

import numpy as np  # noqa: E402

oiio = e2e.oiio
PYTHON = sys.executable


# --------------------------------------------------------------------------
# Reading through the bindings
# --------------------------------------------------------------------------

def _open(name):
    inp = oiio.ImageInput.open(name)
    if inp is None:
        raise RuntimeError("cannot open %r: %s" % (name, oiio.geterror()))
    return inp


def spec_info(inp):
    """The fields of the current ImageSpec the tests need, copied."""
    s = inp.spec()
    return {
        "width": s.width, "height": s.height, "nchannels": s.nchannels,
        "tile_width": s.tile_width, "tile_height": s.tile_height,
        "format": str(s.format), "channels": list(s.channelnames),
        "alpha_channel": s.alpha_channel,
        "attribs": {a.name: a.value for a in s.extra_attribs},
    }


def same_value(text, value):
    """True when `value`, a typed `gardner:KEY` attribute as the bindings
    give it, is what the key's text (as ImageDescription writes it) reads
    as: an int, a float, a tuple of floats for comma-separated numbers, or
    else the text itself.  Numbers compare exactly: both sides are the
    same double (the text is its shortest round-trip form)."""
    if text is None or value is None:
        return text is None and value is None
    try:
        if isinstance(value, str):
            return value == text
        if isinstance(value, tuple):
            return (tuple(float(c) for c in text.split(","))
                    == tuple(float(v) for v in value))
        if isinstance(value, int):
            return int(text) == value
        return float(text) == value
    except ValueError:
        return False


def level_count(inp):
    n = 0
    while inp.seek_subimage(0, n):
        n += 1
    inp.seek_subimage(0, 0)
    return n


def describe(name):
    """The top level's spec_info plus 'levels' (MIP level count) and
    'level_sizes' [(w, h), ...], without reading pixels."""
    inp = _open(name)
    try:
        info = spec_info(inp)
        sizes = []
        m = 0
        while inp.seek_subimage(0, m):
            s = inp.spec()
            sizes.append((s.width, s.height))
            m += 1
        info["levels"] = len(sizes)
        info["level_sizes"] = sizes
        return info
    finally:
        inp.close()


def _as_hwc(pixels, name, what):
    if pixels is None:
        raise RuntimeError("cannot read %s of %r: %s"
                           % (what, name, oiio.geterror()))
    a = np.asarray(pixels)
    if a.ndim == 2:
        a = a[:, :, np.newaxis]
    return a


def read_level(name, miplevel=0, fmt="float"):
    """Pixels (H, W, C) of MIP level `miplevel` read with
    seek_subimage(0, m) and read_image(0, m, 0, nchannels, fmt)."""
    inp = _open(name)
    try:
        if not inp.seek_subimage(0, miplevel):
            raise RuntimeError("%r has no MIP level %d" % (name, miplevel))
        n = inp.spec().nchannels
        return _as_hwc(inp.read_image(0, miplevel, 0, n, fmt), name,
                       "level %d" % miplevel)
    finally:
        inp.close()


def read_levels(name, fmt="float"):
    """Every MIP level's pixels, level 0 first."""
    inp = _open(name)
    try:
        out = []
        m = 0
        while inp.seek_subimage(0, m):
            n = inp.spec().nchannels
            out.append(_as_hwc(inp.read_image(0, m, 0, n, fmt), name,
                               "level %d" % m))
            m += 1
        return out
    finally:
        inp.close()


def read_by_tiles(name, miplevel=0, fmt="float"):
    """Level `miplevel` assembled from read_tile() calls, one per tile.

    Returns (image (H, W, C), edge_padding) where edge_padding lists the
    parts of edge tiles that lie outside the image (as read_tile returns
    whole tiles)."""
    inp = _open(name)
    try:
        if not inp.seek_subimage(0, miplevel):
            raise RuntimeError("%r has no MIP level %d" % (name, miplevel))
        s = inp.spec()
        tw, th = s.tile_width, s.tile_height
        if not tw:
            raise RuntimeError("%r is not tiled" % name)
        img = None
        padding = []
        for y in range(0, s.height, th):
            for x in range(0, s.width, tw):
                tile = _as_hwc(inp.read_tile(x, y, 0, fmt), name,
                               "tile %d,%d" % (x, y))
                if img is None:
                    img = np.zeros((s.height, s.width, tile.shape[2]),
                                   dtype=tile.dtype)
                w = min(tw, s.width - x)
                h = min(th, s.height - y)
                img[y:y + h, x:x + w] = tile[:h, :w]
                if w < tile.shape[1]:
                    padding.append(tile[:, w:])
                if h < tile.shape[0]:
                    padding.append(tile[h:, :])
        return img, padding
    finally:
        inp.close()


def window_text(window):
    """x0,y0,x1,y1 with every double written exactly (repr)."""
    return ",".join(repr(float(v)) for v in window)


# --------------------------------------------------------------------------
# Comparisons
# --------------------------------------------------------------------------

def bits_detail(a, b):
    """'' when a and b are bit-identical arrays, otherwise why not."""
    if a is None or b is None:
        return "an image is missing"
    a = np.asarray(a)
    b = np.asarray(b)
    if a.shape != b.shape:
        return "shapes differ: %s vs %s" % (a.shape, b.shape)
    if a.dtype != b.dtype:
        return "types differ: %s vs %s" % (a.dtype, b.dtype)
    if a.tobytes() == b.tobytes():
        return ""
    diff = np.abs(a.astype(np.float64) - b.astype(np.float64))
    idx = np.unravel_index(int(np.argmax(diff)), diff.shape)
    return ("%d of %d values differ; max abs diff %.3g at %s (%r vs %r)"
            % (int(np.sum(a != b)), a.size, float(diff[idx]),
               tuple(int(v) for v in idx), a[idx], b[idx]))


def check_bits(t, label, a, b):
    detail = bits_detail(a, b)
    return t.check(label, detail == "", detail)


# --------------------------------------------------------------------------
# Messages and failing names
# --------------------------------------------------------------------------

def gardner_messages(err):
    """Lines of `err` holding the plug-in's 'gardner: ' message, whether
    echoed by the plug-in itself or relayed by the host."""
    return [l for l in err.splitlines() if "gardner: " in l]


def check_failure(t, label, result, texts, outfile=None):
    """A run that must fail: exit status, a 'gardner: ' line holding every
    one of `texts`, and no `outfile`."""
    t.check("%s: exits non-zero" % label, result.rc != 0, result)
    lines = gardner_messages(result.err)
    hits = [l for l in lines if all(x in l for x in texts)]
    t.check("%s: stderr has a 'gardner: ' message with %s"
            % (label, texts), hits,
            "stderr was:\n%s" % (result.err.strip() or "(empty)"))
    if outfile is not None:
        t.check("%s: writes no output file" % label,
                not os.path.exists(outfile))


def run_child(code, *args, cwd=None):
    """/usr/bin/python3 -c CODE ARGS..., with gardner_e2e importable (the
    code does `import gardner_e2e as e2e` itself)."""
    prelude = "import sys\nsys.dont_write_bytecode = True\n" \
              "sys.path.insert(0, %r)\n" % HERE
    return e2e.run([PYTHON, "-c", prelude + code] + list(args), cwd=cwd)


_OPEN_CHILD = """
import json
import gardner_e2e as e2e
out = []
for name in sys.argv[1:]:
    inp = e2e.oiio.ImageInput.open(name)
    err = e2e.oiio.geterror() if inp is None else ""
    out.append({"name": name, "opened": inp is not None, "error": err})
    if inp is not None:
        inp.close()
print("JSON " + json.dumps(out))
"""


def open_in_child(names, cwd=None):
    """Try ImageInput.open(name) for each name in one child process.

    Returns ({name: (opened, geterror text)}, Result)."""
    r = run_child(_OPEN_CHILD, *names, cwd=cwd)
    verdicts = {}
    for line in r.out.splitlines():
        if line.startswith("JSON "):
            for v in json.loads(line[5:]):
                verdicts[v["name"]] = (v["opened"], v["error"])
    return verdicts, r


def check_binding_failure(t, label, verdict, texts, stderr=None):
    """ImageInput.open refused the name and the plug-in's message holds
    `texts`: in geterror(), or, when `stderr` (the child's) is given, in one
    of its 'gardner: ' lines (for `gardner:` names OpenImageIO 2.4's
    try-all-readers path replaces the reader's error with its own)."""
    if verdict is None:
        return t.check("%s: bindings child reported on the name" % label,
                       False)
    opened, err = verdict
    t.check("%s: bindings ImageInput.open fails" % label, not opened)
    places = [err]
    where = "geterror()"
    if stderr is not None:
        places += gardner_messages(stderr)
        where = "geterror() or stderr"
    t.check("%s: bindings %s has %s" % (label, where, texts),
            any(all(x in p for x in texts) for p in places),
            "geterror: %r\nstderr: %s" % (err, stderr))
