# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: the forms of a `gardner:` name and determinism.

* ':' and ',' (before key=) separate pairs alike; the default window is
  0,0,W/H,1 (model.md §8);
* the same name gives bit-identical pixels on every run, with any thread
  count (model.md §3: "bit-identical images on every run, thread count and tile
  layout"), and for any scanline range or channel subset read;
* iinfo -v describes the image: channels T, TR and the gardner:* metadata.
"""

import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402  (checks numpy and the bindings)

import numpy as np  # noqa: E402
import gardner_spec as spec  # noqa: E402

t = e2e.Test("oiiotool_forms")


def render_many(names_tags, extra=()):
    """One oiiotool run: [extra] A -d float -o a.exr B ...; tag -> pixels."""
    args = list(extra)
    for name, tag in names_tags:
        args += [name, "-d", "float", "-o", t.path(tag + ".exr")]
    r = e2e.oiiotool(*args)
    t.check("oiiotool %s(%d gardner: inputs) exits 0"
            % (" ".join(extra) + " " if extra else "", len(names_tags)),
            r.rc == 0, r)
    out = {}
    for name, tag in names_tags:
        p = t.path(tag + ".exr")
        if t.check("oiiotool wrote %s.exr (%s)" % (tag, name),
                   os.path.isfile(p)):
            img = t.guard("read %s.exr" % tag, e2e.read_image, p)
            if img is not None:
                out[tag] = img
    return out


def same(label, a, b):
    """Bit-identical pixel arrays."""
    if a is None or b is None:
        return t.check(label, False, "an image is missing")
    ok = (a.pixels.shape == b.pixels.shape
          and a.pixels.dtype == b.pixels.dtype
          and a.pixels.tobytes() == b.pixels.tobytes())
    return t.check(label, ok, "shapes %s %s, max abs diff %g"
                   % (a.pixels.shape, b.pixels.shape,
                      e2e.max_abs(a.pixels, b.pixels)))


# --------------------------------------------------------------------------
# 1. Separator forms and the default window.
# --------------------------------------------------------------------------

FORMS = [
    ("colon", "gardner:res=64x32:seed=3"),
    ("comma", "gardner:res=64x32,seed=3"),
    ("order", "gardner:seed=3:res=64x32"),
    ("window", "gardner:res=64x32:seed=3:window=0,0,2,1"),
    ("window_comma", "gardner:res=64x32,window=0,0,2,1,seed=3"),
    ("window_first", "gardner:window=0,0,2,1,res=64x32:seed=3"),
    ("empty_pairs", "gardner:res=64x32::seed=3:"),
    ("window_float", "gardner:res=64x32:seed=3:window=0.0,0e0,2.000,1"),
    ("seed_neg", "gardner:res=64x32:seed=-1"),
    ("seed_u64", "gardner:res=64x32:seed=18446744073709551615"),
    ("default_window", "gardner:res=64x32"),
    ("explicit_window", "gardner:res=64x32:window=0,0,2,1"),
    ("vec_comma", "gardner:res=64x32,offset=0.5,-1,0,seed=3,wind=1,2,3"),
    ("vec_colon", "gardner:res=64x32:offset=0.5,-1,0:seed=3:wind=1,2,3"),
]
imgs = render_many([(name, tag) for tag, name in FORMS])
names = dict(FORMS)
for a, b in (("colon", "comma"), ("colon", "order"), ("colon", "window"),
             ("colon", "window_comma"), ("colon", "window_first"),
             ("colon", "empty_pairs"), ("colon", "window_float"),
             ("seed_neg", "seed_u64"), ("default_window", "explicit_window"),
             ("vec_comma", "vec_colon")):
    same("%s and %s give identical pixels" % (names[a], names[b]),
         imgs.get(a), imgs.get(b))

# Not identical by accident: the forms agree with the model, and differ
# where the parameters differ.
for tag in ("colon", "default_window", "seed_neg", "vec_colon"):
    if tag in imgs:
        T, TR = spec.image_for_name(names[tag])
        t.check_close("%s: T equals the model" % names[tag],
                      imgs[tag].channel("T"), T, 1e-4)
        t.check_close("%s: TR equals the model" % names[tag],
                      imgs[tag].channel("TR"), TR, 1e-4)
if "colon" in imgs and "default_window" in imgs:
    t.check("control: seed=3 and seed=0 images differ",
            e2e.max_abs(imgs["colon"].pixels,
                        imgs["default_window"].pixels) > 1e-3)

# The ',' form read directly through the bindings.
d = t.guard("bindings open %s" % names["comma"], e2e.read_image,
            names["comma"])
if d is not None:
    same("bindings %s equals oiiotool %s" % (names["comma"], names["colon"]),
         d, imgs.get("colon"))

# --------------------------------------------------------------------------
# 2. Determinism: runs, thread counts, scanline ranges, channel subsets.
# --------------------------------------------------------------------------

BIG = "gardner:res=512x512:seed=3:terms=auto"
BIG2 = "gardner:res=512x384:seed=77:window=-3,-1,5,4:aa=box"
runs = {}
runs["a"] = render_many([(BIG, "big_a"), (BIG2, "big2_a")])
runs["b"] = render_many([(BIG, "big_b"), (BIG2, "big2_b")])
runs["t1"] = render_many([(BIG, "big_t1"), (BIG2, "big2_t1")],
                         extra=("--threads", "1"))
runs["t2"] = render_many([(BIG, "big_t2"), (BIG2, "big2_t2")],
                         extra=("--threads", "2"))
for key, label in (("b", "a second run"), ("t1", "--threads 1"),
                   ("t2", "--threads 2")):
    for stem, name in (("big", BIG), ("big2", BIG2)):
        same("%s: %s gives pixels bit-identical to the first run"
             % (name, label),
             runs["a"].get(stem + "_a"), runs[key].get(stem + "_" + key))
if "big_t1" in runs["t1"] and "big_t2" in runs["t2"]:
    same("%s: --threads 1 and --threads 2 are bit-identical" % BIG,
         runs["t1"]["big_t1"], runs["t2"]["big_t2"])

# idiff agrees (it exits 0 only when the images match).
r = e2e.idiff("-fail", "0", "-warn", "0", t.path("big_t1.exr"),
              t.path("big_t2.exr"))
t.check("idiff -fail 0 big_t1.exr big_t2.exr exits 0", r.rc == 0, r)
# ... and it can fail: seed 3 against seed 77's image is no match.
r = e2e.idiff(t.path("big_t1.exr"), t.path("big2_t1.exr"))
t.check("control: idiff of two different images exits non-zero",
        r.rc != 0, r)

if "big_a" in runs["a"]:
    T, TR = spec.image_for_name(BIG)
    t.check_close("%s: T equals the model" % BIG,
                  runs["a"]["big_a"].channel("T"), T, 1e-4)
    t.check_close("%s: TR equals the model" % BIG,
                  runs["a"]["big_a"].channel("TR"), TR, 1e-4)

# Through the bindings: whole image with 1 and with 2 threads, scanline
# ranges and single channels read on their own, all the same bits.
full = None
try:
    e2e.oiio.attribute("threads", 1)
    one = e2e.read_image(BIG)
    e2e.oiio.attribute("threads", 2)
    two = e2e.read_image(BIG)
    e2e.oiio.attribute("threads", 0)
    full = e2e.read_image(BIG)
    same("bindings, threads=1 vs threads=2: bit-identical", one, two)
    same("bindings, threads=0 vs threads=1: bit-identical", full, one)
    same("bindings vs oiiotool file: bit-identical", full,
         runs["a"].get("big_a"))
except Exception as exc:
    t.check("bindings read %s with 1 and 2 threads" % BIG, False, repr(exc))

if full is not None:
    inp = e2e.oiio.ImageInput.open(BIG)
    if t.check("bindings open %s for partial reads" % BIG, inp is not None):
        try:
            for yb, ye in ((0, 1), (7, 8), (100, 300), (300, 512), (0, 512)):
                part = inp.read_scanlines(0, 0, yb, ye, 0, 0, 2, "float")
                part = np.asarray(part, dtype=np.float32).reshape(
                    ye - yb, 512, 2)
                t.check("read_scanlines(%d, %d) equals rows %d-%d of the "
                        "whole image" % (yb, ye, yb, ye),
                        part.tobytes() == full.pixels[yb:ye].tobytes(),
                        "max abs diff %g" % e2e.max_abs(part,
                                                        full.pixels[yb:ye]))
            for cb, ce, cname in ((0, 1, "T"), (1, 2, "TR")):
                part = inp.read_scanlines(0, 0, 50, 250, 0, cb, ce, "float")
                part = np.asarray(part, dtype=np.float32).reshape(200, 512)
                t.check("channel %s alone (rows 50-250) equals the whole "
                        "image's" % cname,
                        part.tobytes()
                        == np.ascontiguousarray(
                            full.pixels[50:250, :, cb]).tobytes())
            line = inp.read_scanline(333, 0, "float")
            line = np.asarray(line, dtype=np.float32).reshape(512, 2)
            t.check("read_scanline(333) equals row 333",
                    line.tobytes() == full.pixels[333].tobytes())
        except Exception as exc:
            t.check("partial reads of %s" % BIG, False, repr(exc))
        finally:
            inp.close()

# --------------------------------------------------------------------------
# 3. iinfo -v describes the image.
# --------------------------------------------------------------------------

for name, expect in (
        ("gardner:res=64x32:seed=3",
         {"gardner:seed": "3", "gardner:window": "0, 0, 2, 1",
          "gardner:terms": "6", "gardner:aa": "box", "gardner:gain": "0.707",
          "gardner:aa_phase": "sidebands", "gardner:aa_ramp": "expect",
          "gardner:aa_widen": "12",
          "gardner:t0": "auto", "gardner:coverage": "unset",
          "gardner:resolved_t1": "0.25"}),
        ("gardner:res=64x32,seed=3,terms=auto,aa=fade,window=-1,2,3,4.5",
         {"gardner:seed": "3", "gardner:window": "-1, 2, 3, 4.5",
          "gardner:terms": "auto", "gardner:aa": "fade"}),
        ("gardner:res=40x30:seed=-1:t1=0.375:fx=2.5",
         {"gardner:seed": "18446744073709551615", "gardner:fx": "2.5",
          # The key as given and the threshold in force, side by side.
          "gardner:t1": "0.375", "gardner:resolved_t1": "0.375"})):
    r = e2e.iinfo("-v", name)
    if not t.check("iinfo -v %s exits 0" % name, r.rc == 0, r):
        continue
    # First line: "NAME :   64 x   32, 2 channel, float gardner".
    first = r.out.splitlines()[0] if r.out else ""
    m = re.match(r"\s*:\s*(\d+)\s*x\s*(\d+),\s*2 channel, float\b",
                 first[len(name):] if first.startswith(name) else "")
    w, h = spec.parse_name(name)[:2]
    t.check("iinfo -v %s: %d x %d, 2 channel, float" % (name, w, h),
            m is not None and (int(m.group(1)), int(m.group(2))) == (w, h),
            first)
    attrs = e2e.iinfo_attributes(r.out)
    t.check("iinfo -v %s: channel list: T, TR" % name,
            attrs.get("channel list") == "T, TR",
            "got %r" % attrs.get("channel list"))
    for k, v in expect.items():
        got = attrs.get(k)
        if k == "gardner:window" and got is not None:
            # A float[4] ("0, 0, 2, 1") or a string ("0,0,2,1"): compare
            # the numbers.
            try:
                ok = ([float(c) for c in got.split(",")]
                      == [float(c) for c in v.split(",")])
            except ValueError:
                ok = False
        else:
            ok = got == v
        t.check("iinfo -v %s: %s = %s" % (name, k, v), ok, "got %r" % got)

t.finish()
