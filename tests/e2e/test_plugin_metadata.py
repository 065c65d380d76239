# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: the conventions a pipeline expects of the plug-in's
metadata, its texture sharing and its exported symbols.

* Typed metadata: every `gardner:KEY` has the type its key's values have,
  through the bindings (ImageSpec.extra_attribs) and through `iinfo -v`
  (strings quoted, numbers not): a number is a double, terms, mip and
  tileable ints, seed a uint64 (seeds are 64-bit: seed=-1 reads
  18446744073709551615), three numbers a double vector (a colour for
  color and sun_color), the window a double[4]; words (and `auto`,
  `unset`, `none`, `WxH`) stay strings.  Each value is exactly what the
  key's text in ImageDescription reads as, and what the name gave.  A key
  not in the table below fails, so a new key gets its type decided here.
* Sharing: the `gardner:` and the REST name of one tiled, MIP-mapped
  texture (one oiio:SHA-1) are one set of tiles in an ImageCache
  (deduplicate, on by default): reading both creates the tiles of one
  (stat:tiles_created, stat:bytes_read) and the statistics say
  "DUPLICATES"; a texture that differs (seed) does not share, and nor do
  untiled names, whose oiio:SHA-1 ImageCache ignores (it trusts one only
  with tiles, a textureformat and a Software of "OpenImageIO ...").
* Two channels: `oiiotool gardner:res=64x32 -o x.png` writes grey + alpha
  with alpha = TR (docs/plugin.md); `channels=rgba` writes R,G,B,A with
  alpha = A = 1 - TR.
* The module exports OpenImageIO's four entry points and no `gardner::`
  symbol (its static libraries, gardner and gardner_name, stay inside).
"""

import os
import re
import subprocess
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402

import numpy as np  # noqa: E402

oiio = e2e.oiio
t = e2e.Test("plugin_metadata")
os.chdir(t.dir)
# The REST names' preset files, empty: the names' keys are all their keys.
for base in ("dd.gardner", "sc.gardner"):
    with open(base, "w"):
        pass

# --------------------------------------------------------------------------
# 1. Typed metadata
# --------------------------------------------------------------------------

# The type of every key's attribute, as the bindings name it; a key that
# takes a word or a number has one type per form (the name's value).
DOUBLE_KEYS = {"camera_height", "heading", "pitch", "roll", "fov",
               "altitude", "fx", "fy", "lacunarity", "c1", "gain", "phase",
               "zphase", "time", "evolve", "aa_cutoff", "ambient", "texmix",
               "specmix", "shininess", "t1", "t2", "d", "aa_widen"}
TYPES = {k: "double" for k in DOUBLE_KEYS}
TYPES.update({
    "preset": "string", "res": "string", "view": "string",
    "channels": "string", "type": "string", "tile": "string",
    "aa": "string", "aa_phase": "string", "aa_ramp": "string",
    "mip": "int", "tileable": "int", "seed": "uint64",
    "window": "double[4]", "sun": "vectord", "offset": "vectord",
    "wind": "vectord", "sun_color": "colord", "color": "colord",
    # A number, or the word `auto` / `unset`:
    "terms": ("int", "string"), "t0": ("double", "string"),
    "coverage": ("double", "string"),
})

SKY = ("gardner:view=sky:res=64x32:seed=-1:terms=auto:t0=1.25:coverage=0.5"
       ":gain=0.6:sun=0,1,1:color=1,0.9,0.8:wind=1,2,3:tile=16x16"
       ":fov=55.5:channels=T,TR,A:mip=1")
PLANE = "gardner:res=64x32:seed=3:offset=0.5,-1,0:sun_color=1,1,0.5"


def typed_attributes(name):
    inp = oiio.ImageInput.open(name)
    if inp is None:
        raise RuntimeError("cannot open %r: %s" % (name, oiio.geterror()))
    try:
        s = inp.spec()
        return ({a.name: (str(a.type), a.value) for a in s.extra_attribs},
                s)
    finally:
        inp.close()


print("sky: %s\nplane: %s" % (SKY, PLANE))
for name, full in (("sky", SKY), ("plane", PLANE)):
    got = t.guard("open %s" % full, typed_attributes, full)
    attrs, spec = got if got else ({}, None)
    desc = attrs.get("ImageDescription", ("", ""))[1]
    t.check("%s: ImageDescription is text" % name,
            attrs.get("ImageDescription", ("",))[0] == "string", desc)
    pairs = dict(p.split("=", 1) for p in desc.split(": ", 1)[-1].split()
                 if "=" in p)
    t.check("%s: ImageDescription lists the keys" % name, len(pairs) > 30,
            desc)
    untyped = sorted(k for k in pairs if k not in TYPES)
    t.check("%s: every key has a decided attribute type (new keys: %s)"
            % (name, untyped), not untyped)
    wrong = {}
    differ = {}
    for key, text in pairs.items():
        typ, value = attrs.get("gardner:" + key, (None, None))
        want = TYPES.get(key)
        if want is not None and typ not in (want if isinstance(want, tuple)
                                            else (want,)):
            wrong[key] = (typ, want)
        if not ph.same_value(text, value):
            differ[key] = (text, value)
    t.check("%s: every gardner:KEY has its key's type" % name, not wrong,
            "(got, expected): %s" % wrong)
    t.check("%s: every gardner:KEY is exactly its ImageDescription text"
            % name, not differ, "(text, attribute): %s" % differ)
    typ, t1 = attrs.get("gardner:resolved_t1", (None, None))
    t.check("%s: gardner:resolved_t1 is a double threshold" % name,
            typ == "double" and isinstance(t1, float), (typ, t1))
    if spec is not None:
        t.check("%s: ImageSpec.getattribute('gardner:gain') is a number"
                % name, isinstance(spec.getattribute("gardner:gain"), float),
                repr(spec.getattribute("gardner:gain")))
        t.check("%s: get_float_attribute reads a double attribute" % name,
                abs(spec.get_float_attribute("gardner:ambient", -1) - 0.5)
                < 1e-7, spec.get_float_attribute("gardner:ambient", -1))

# The values, against the name's own text (not the description's).
sky = (t.guard("open sky", typed_attributes, SKY) or ({}, None))[0]
value = {k[len("gardner:"):]: v for k, (_, v) in sky.items()
         if k.startswith("gardner:")}
EXPECT = {
    "gain": 0.6, "fov": 55.5, "t0": 1.25, "coverage": 0.5,
    "seed": 2 ** 64 - 1, "terms": "auto", "mip": 1, "tileable": 0,
    "color": (1.0, 0.9, 0.8), "wind": (1.0, 2.0, 3.0),
    "window": (0.0, 0.0, 2.0, 1.0), "channels": "T,TR,A", "tile": "16x16",
    "res": "64x32", "view": "sky", "preset": "none", "pitch": 15.0,
}
for key, want in EXPECT.items():
    t.check("view=sky: gardner:%s is %r" % (key, want),
            value.get(key) == want and type(value.get(key)) is type(want),
            "got %r" % (value.get(key),))
r2 = 2 ** -0.5
t.check("view=sky: gardner:sun is sun=0,1,1 normalised, (0, 1/sqrt2, "
        "1/sqrt2)", value.get("sun") is not None
        and np.allclose(value["sun"], (0.0, r2, r2), rtol=0, atol=1e-15),
        value.get("sun"))
software = sky.get("Software", (None, ""))[1]
t.check("Software is 'OpenImageIO <version> : gardner <version>' (%r)"
        % software,
        re.fullmatch(r"OpenImageIO [0-9.]+ : gardner [0-9.]+", software))

# iinfo -v: numbers print unquoted, strings quoted.
r = e2e.iinfo("-v", SKY)
t.check("iinfo -v %s exits 0" % SKY, r.rc == 0, r)
lines = dict(re.findall(r"^\s+gardner:(\w+): (.*)$", r.out, re.M))
IINFO = {"gain": "0.6", "fov": "55.5", "seed": "18446744073709551615",
         "mip": "1", "color": "1, 0.9, 0.8", "wind": "1, 2, 3",
         "window": "0, 0, 2, 1", "sun": "0, 0.707107, 0.707107",
         "terms": '"auto"', "channels": '"T,TR,A"', "res": '"64x32"',
         "view": '"sky"', "t0": "1.25"}
for key, want in IINFO.items():
    t.check("iinfo -v shows gardner:%s: %s" % (key, want),
            lines.get(key) == want, "got %r" % lines.get(key))

# --------------------------------------------------------------------------
# 2. One texture, two names: one set of tiles
# --------------------------------------------------------------------------

N, TILE = 256, 64
KEYS = "res=%dx%d&tile=%dx%d&mip=1&seed=5" % (N, N, TILE, TILE)
COLON = "gardner:" + KEYS.replace("&", ":")
REST = "dd.gardner?" + KEYS
OTHER = COLON.replace("seed=5", "seed=6")
LEVEL0_TILES = (N // TILE) ** 2
LEVEL0_BYTES = N * N * 2 * 4  # T, TR as float


def read_in_one_cache(names):
    """Level 0 of each name through one private ImageCache: the pixels, the
    tiles created, the bytes read, the statistics text."""
    ic = oiio.ImageCache(False)
    try:
        pixels = [ic.get_pixels(n, 0, 0, 0, N, 0, N, 0, 1, oiio.FLOAT)
                  for n in names]
        return (pixels, ic.getattribute("stat:tiles_created"),
                ic.getattribute("stat:bytes_read"), ic.getstats(2))
    finally:
        oiio.ImageCache.destroy(ic)


def sha(name):
    info = t.guard("describe %s" % name, ph.describe, name)
    return info["attribs"].get("oiio:SHA-1") if info else None


t.check("%s and %s have one oiio:SHA-1" % (COLON, REST),
        sha(COLON) and sha(COLON) == sha(REST))
got = t.guard("ImageCache reads both names", read_in_one_cache,
              [COLON, REST])
if got:
    (a, b), tiles, nbytes, stats = got
    t.check("ImageCache: both names read",
            a is not None and b is not None, stats)
    ph.check_bits(t, "ImageCache: the two names give the same pixels", a, b)
    t.check("ImageCache: reading both names creates one texture's tiles "
            "(stat:tiles_created %r, expected %d)" % (tiles, LEVEL0_TILES),
            tiles == LEVEL0_TILES, stats)
    t.check("ImageCache: and reads one texture's bytes (stat:bytes_read "
            "%r, expected %d)" % (nbytes, LEVEL0_BYTES),
            nbytes == LEVEL0_BYTES, stats)
    t.check("ImageCache statistics: %s DUPLICATES %s" % (REST, COLON),
            re.search(re.escape(REST) + r"\s+DUPLICATES " + re.escape(COLON),
                      stats), stats)
got = t.guard("ImageCache reads two textures", read_in_one_cache,
              [COLON, OTHER])
if got:
    _, tiles, nbytes, stats = got
    t.check("control: two textures (seed 5, 6) share nothing "
            "(stat:tiles_created %r, expected %d)" % (tiles,
                                                      2 * LEVEL0_TILES),
            tiles == 2 * LEVEL0_TILES and "DUPLICATES" not in stats, stats)
# Untiled names: ImageCache erases oiio:SHA-1 from a spec without tiles
# (OpenImageIO 2.4, check_texture_metadata_sanity()), so they do not share.
SCAN = "gardner:res=%dx%d:seed=5" % (N, N)
got = t.guard("ImageCache reads two untiled names", read_in_one_cache,
              [SCAN, "sc.gardner?res=%dx%d&seed=5" % (N, N)])
if got:
    _, tiles, _, stats = got
    t.check("untiled names of one texture are read twice (as documented): "
            "2 whole-image tiles, no DUPLICATES",
            tiles == 2 and "DUPLICATES" not in stats, stats)

# --------------------------------------------------------------------------
# 3. Two channels in a file format with grey + alpha
# --------------------------------------------------------------------------

direct = t.guard("read gardner:res=64x32", ph.read_level, "gardner:res=64x32")
r = e2e.oiiotool("gardner:res=64x32", "-o", t.path("two.png"))
t.check("oiiotool gardner:res=64x32 -o two.png exits 0", r.rc == 0, r)
cfg = oiio.ImageSpec()
cfg.attribute("oiio:UnassociatedAlpha", 1)  # the stored values
inp = oiio.ImageInput.open(t.path("two.png"), cfg)
if t.check("two.png opens", inp is not None, oiio.geterror()):
    s = inp.spec()
    stored = inp.read_image(oiio.FLOAT)
    inp.close()
    t.check("two.png is grey + alpha (Y, A)",
            list(s.channelnames) == ["Y", "A"] and s.alpha_channel == 1,
            (list(s.channelnames), s.alpha_channel))
    if direct is not None and stored is not None:
        T, TR = direct[..., 0], direct[..., 1]
        t.check_close("two.png: its alpha is TR, the translucency (0 where "
                      "the clouds are thickest)", stored[..., 1], TR,
                      0.5 / 255 + 1e-6)
        seen = TR > 0.05
        t.check_close("two.png: its grey is T un-premultiplied by TR "
                      "(min(1, T/TR), where TR > 0.05)", stored[..., 0][seen],
                      np.minimum(1, T[seen] / TR[seen]), 0.01)
        t.check("two.png: TR reaches 0 (some pixels are transparent)",
                float(TR.min()) < 0.5 / 255, float(TR.min()))
r = e2e.oiiotool("gardner:res=64x32:channels=rgba", "-o", t.path("rgba.png"))
t.check("oiiotool gardner:res=64x32:channels=rgba -o rgba.png exits 0",
        r.rc == 0, r)
inp = oiio.ImageInput.open(t.path("rgba.png"))
if t.check("rgba.png opens", inp is not None, oiio.geterror()):
    s = inp.spec()
    rgba = inp.read_image(oiio.FLOAT)
    inp.close()
    t.check("rgba.png is R, G, B, A", list(s.channelnames)
            == ["R", "G", "B", "A"] and s.alpha_channel == 3,
            list(s.channelnames))
    if direct is not None and rgba is not None:
        t.check_close("rgba.png: its alpha is A = 1 - TR (eq. 11)",
                      rgba[..., 3], 1 - direct[..., 1], 0.5 / 255 + 1e-6)

# --------------------------------------------------------------------------
# 4. Exported symbols
# --------------------------------------------------------------------------

plugin = os.path.join(e2e.PLUGIN_DIR, "gardner.imageio.so")
nm = subprocess.run([e2e.tool("nm"), "-D", "-C", "--defined-only", plugin],
                    capture_output=True, text=True)
t.check("nm -D %s exits 0" % plugin, nm.returncode == 0, nm.stderr)
names = [line.split(None, 2)[-1] for line in nm.stdout.splitlines()
         if len(line.split(None, 2)) == 3]
ENTRY = {"gardner_imageio_version", "gardner_imageio_library_version",
         "gardner_input_imageio_create", "gardner_input_extensions"}
t.check("the plug-in exports OpenImageIO's entry points %s"
        % sorted(ENTRY), ENTRY <= set(names), names)
ours = [n for n in names if "gardner::" in n]
t.check("the plug-in exports no gardner:: symbol (%d found)" % len(ours),
        not ours, "\n".join(ours[:20]))

t.finish()
