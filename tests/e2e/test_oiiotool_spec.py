# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: oiiotool renders `gardner:` pseudo-files whose T and TR
channels equal the model's formulas (model.md §3, 5, 7, 8), computed
independently in float64 by gardner_spec.py.

Each image goes through the real oiiotool (`-d float -o x.exr`) and is read
back; the same name is also read directly through the Python bindings.
"""

import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402  (checks numpy and the bindings)

import numpy as np  # noqa: E402
import gardner_spec as spec  # noqa: E402

TOL = 1e-4  # the "done when": max abs error of T and TR

t = e2e.Test("oiiotool_spec")


def render(name, out):
    """oiiotool NAME -d float -o OUT; returns the Image or None."""
    r = e2e.oiiotool(name, "-d", "float", "-o", t.path(out))
    if not t.check("oiiotool %s -d float -o %s exits 0" % (name, out),
                   r.rc == 0 and os.path.isfile(t.path(out)), r):
        return None
    return t.guard("read %s" % out, e2e.read_image, t.path(out))


def render_many(names_tags):
    """One oiiotool run for several images (oiiotool starts slowly):
    oiiotool A -d float -o a.exr B -d float -o b.exr ...; returns a dict
    tag -> Image (missing when that output was not written)."""
    args = []
    for name, tag in names_tags:
        args += [name, "-d", "float", "-o", t.path(tag + ".exr")]
    r = e2e.oiiotool(*args)
    t.check("oiiotool with %d gardner: inputs exits 0" % len(names_tags),
            r.rc == 0, r)
    out = {}
    for name, tag in names_tags:
        if t.check("oiiotool wrote %s.exr for %s" % (tag, name),
                   os.path.isfile(t.path(tag + ".exr"))):
            img = t.guard("read %s.exr" % tag, e2e.read_image,
                          t.path(tag + ".exr"))
            if img is not None:
                out[tag] = img
    return out


def check_names(names_tags, direct=()):
    """check_name() for many names with one oiiotool run; `direct` lists
    the tags also read through the bindings."""
    imgs = render_many(names_tags)
    for name, tag in names_tags:
        img = imgs.get(tag)
        if img is not None:
            check_image("oiiotool %s" % name, img, name)
        if tag in direct:
            d = t.guard("bindings open %s" % name, e2e.read_image, name)
            if d is not None:
                check_image("bindings %s" % name, d, name)
                if img is not None:
                    t.check("bindings and oiiotool give the same pixels "
                            "for %s" % name,
                            np.array_equal(d.pixels, img.pixels))
    return imgs


def check_image(label, img, name, T1=None):
    """Channels, size and pixels of `img` against the model for `name`."""
    width, height, _, _ = spec.parse_name(name)
    t.check("%s: channels are T, TR" % label, img.channels == ["T", "TR"],
            "got %s" % img.channels)
    t.check("%s: %dx%d" % (label, width, height),
            img.pixels.shape == (height, width, 2),
            "got shape %s" % (img.pixels.shape,))
    T, TR = spec.image_for_name(name, T1=T1)
    t.check_close("%s: T equals eq. 3" % label, img.channel("T"), T, TOL)
    t.check_close("%s: TR equals eq. 9" % label, img.channel("TR"), TR, TOL)
    return T, TR


def check_name(name, tag, direct=True):
    """Render `name` with oiiotool and, optionally, read it directly."""
    img = render(name, tag + ".exr")
    if img is not None:
        check_image("oiiotool %s" % name, img, name)
    if direct:
        d = t.guard("bindings open %s" % name, e2e.read_image, name)
        if d is not None:
            check_image("bindings %s" % name, d, name)
            if img is not None:
                t.check("bindings and oiiotool give the same pixels for %s"
                        % name, np.array_equal(d.pixels, img.pixels),
                        "max abs diff %g" % e2e.max_abs(d.pixels, img.pixels))
    return img


# --------------------------------------------------------------------------
# 1. The "done when": seed 0, 256x128, every aa mode.
# --------------------------------------------------------------------------

check_name("gardner:res=256x128", "default")
for mode in ("none", "truncate", "fade", "box"):
    check_name("gardner:res=256x128:aa=%s" % mode, "aa_" + mode)

# The default mode is box (model.md §5.6): the default image is the box image.
a = t.guard("read default", e2e.read_image, t.path("default.exr"))
b = t.guard("read box", e2e.read_image, t.path("aa_box.exr"))
if a is not None and b is not None:
    t.check("default aa is box: identical pixels",
            np.array_equal(a.pixels, b.pixels))

# Controls: the modes really differ where the footprint truncates, so the
# per-mode checks above and below can tell a wrong weight from a right one.
# At 256x128 every term is below pi (none, truncate and fade agree); at
# powers of two a term's rate is pi or 2pi exactly, where truncate and
# revision 2's fade agree: 96x48 tells them apart.
for res, extra in (("256x128", ""), ("64x32", ""), ("256x128", ":terms=auto"),
                   ("96x48", "")):
    refs = {m: spec.image_for_name("gardner:res=%s%s:aa=%s" % (res, extra, m))
            [0] for m in ("none", "truncate", "fade", "box")}
    pairs = [("none", "box"), ("fade", "box"), ("truncate", "box")]
    if res != "256x128" or extra:
        pairs += [("none", "truncate"), ("none", "fade")]
    if res == "96x48":
        pairs += [("truncate", "fade")]
    for m1, m2 in pairs:
        d = e2e.max_abs(refs[m1], refs[m2])
        t.check("control: model aa=%s and aa=%s differ by > 10*tol at %s%s "
                "(%.3g)" % (m1, m2, res, extra, d), d > 10 * TOL)

# At 64x32 the truncation point moves (term 5 passes pi), and terms=auto is
# cut by the footprint in every mode.
check_names([("gardner:res=64x32:aa=%s" % m, "small_" + m)
             for m in ("none", "truncate", "fade", "box")]
            + [("gardner:res=256x128:terms=auto:aa=%s" % m, "auto_" + m)
               for m in ("none", "truncate", "fade", "box")]
            + [("gardner:res=96x48:aa=%s" % m, "mid_" + m)
               for m in ("truncate", "fade")],
            direct=("auto_box", "mid_fade"))

# --------------------------------------------------------------------------
# 2. More parameter sets.
# --------------------------------------------------------------------------

more = [
    "gardner:res=256x128:seed=3",
    "gardner:res=256x128:seed=3:aa=none",
    "gardner:res=128x64:seed=-1",                     # two's complement
    "gardner:res=128x64:seed=12345678901234567890",   # > 2^63
    "gardner:res=256x128:terms=auto",
    "gardner:res=256x128:window=-5,-3,7,2",
    "gardner:res=256x128:window=-5,-3,7,2:seed=11:aa=box",
    "gardner:res=128x64:window=2,1,0,0",              # flipped axes
    "gardner:res=256x128:lacunarity=2.3",
    "gardner:res=256x128:lacunarity=1.7:terms=10:aa=truncate",
    "gardner:res=256x128:fx=0.6:fy=1.7",
    "gardner:res=256x128:fx=3:fy=0.5:seed=2:aa=none",
    "gardner:res=256x128:offset=0.5,0.25,0",
    "gardner:res=256x128:offset=-3.25,7.5,2:seed=4",
    "gardner:res=256x128:c1=0.8:gain=0.5:t0=0.3:phase=1:terms=9",
    "gardner:res=256x128:t0=0:aa=none",
    "gardner:res=256x128:phase=0:aa=none",
    "gardner:res=256x128:aa=fade:aa_cutoff=0.5",
    "gardner:res=256x128:aa=box:aa_cutoff=1.7:terms=auto",
    "gardner:res=256x128:aa=truncate:aa_cutoff=2",
    "gardner:res=256x128:t1=0.4:d=0.1",
    "gardner:res=256x128:t1=-0.2:d=2.5:seed=9",
    # aa_widen (model.md §5.5): eq. 9 widened by the removed variance,
    # under aa_ramp=widen: revision 2's keys, and the sidebands' variance.
    "gardner:res=128x64:window=0,0,24,12:aa=box:aa_widen=12:seed=3"
    ":aa_phase=filter:aa_ramp=widen",
    "gardner:res=128x64:window=0,0,12,6:aa=fade:aa_widen=4:t1=0.3"
    ":aa_ramp=widen",
    "gardner:res=128x64:window=0,0,24,12:aa=box:aa_widen=0:seed=3"
    ":aa_phase=filter:aa_ramp=widen",
    # aa_phase (model.md §5.2): revision 2's modulation filtered apart from
    # the carrier, and revision 1's Carson rate, under their keys.
    "gardner:res=128x64:window=0,0,24,12:aa=box:aa_phase=filter:seed=3"
    ":aa_ramp=widen",
    "gardner:res=128x64:window=0,0,12,6:aa=fade:aa_phase=filter:phase=2.5"
    ":terms=auto:aa_ramp=widen",
    "gardner:res=128x64:window=0,0,24,12:aa=box:aa_phase=carson:aa_widen=0"
    ":aa_ramp=widen",
    "gardner:res=128x64:window=0,0,12,6:aa=fade:aa_phase=carson:aa_widen=12"
    ":aa_ramp=widen",
    "gardner:res=128x64:window=0,0,24,12:aa=truncate:aa_phase=carson"
    ":aa_widen=0:seed=3:aa_ramp=widen",
    # Revision 3 (the defaults) spelled out: every sideband filtered by its
    # own wave vector, and TR as the ramp's expectation (model.md §5.2, 5.5).
    "gardner:res=128x64:window=0,0,24,12:aa=box:aa_phase=sidebands:seed=3"
    ":aa_ramp=expect",
    "gardner:res=128x64:window=0,0,12,6:aa=fade:aa_phase=sidebands"
    ":phase=2.5:aa_ramp=none",
    "gardner:res=96x48:window=0,0,40,20:aa=truncate:aa_phase=sidebands"
    ":terms=auto:aa_ramp=expect:seed=5",
    # model.md §4: time with wind translates, evolve changes the psi phases.
    "gardner:res=256x128:time=2:wind=0.3,-0.1,0",
    "gardner:res=256x128:seed=7:time=2:evolve=0.7",
    "gardner:res=256x128:seed=7:time=2.5:wind=0.3,-0.1,0.2:evolve=-1.3"
    ":offset=0.5,0.25,0:lacunarity=2.1",
    "gardner:res=256x128:time=4",                     # time alone: no change
    # model.md §5.4: terms=auto past 16 terms (K from the first 16): a gain near
    # 1 makes terms 17-24 matter; a tiny window puts the fade cut there.
    "gardner:res=128x64:terms=auto:gain=0.9:aa=none",
    "gardner:res=256x128:terms=auto:gain=0.9:seed=2"
    ":window=3,1,3.001,1.0005",
    "gardner:res=256x128:terms=auto:gain=0.9:seed=2:aa=truncate"
    ":window=3,1,3.0001,1.00005",
]
check_names([(name, "more%02d" % k) for k, name in enumerate(more)],
            direct=["more%02d" % k for k in range(0, len(more), 3)])

# Controls for the implementation-defined conventions: a wrong hash slot, a
# wrong seed or no evolve would be caught (the reference moves by far more
# than the tolerance).
ref3 = spec.image_for_name("gardner:res=256x128:seed=3")[0]
ref4 = spec.image_for_name("gardner:res=256x128:seed=4")[0]
ref0 = spec.image_for_name("gardner:res=256x128")[0]
t.check("control: seed 3 and seed 4 differ in the model model",
        e2e.max_abs(ref3, ref4) > 10 * TOL)
t.check("control: seed 3 and seed 0 differ in the model model",
        e2e.max_abs(ref3, ref0) > 10 * TOL)
ev = spec.image_for_name("gardner:res=256x128:seed=7:time=2:evolve=0.7")[0]
ev0 = spec.image_for_name("gardner:res=256x128:seed=7")[0]
t.check("control: evolve changes the model model",
        e2e.max_abs(ev, ev0) > 10 * TOL)
r3 = "gardner:res=128x64:window=0,0,24,12:aa=box:seed=3"
sb = spec.image_for_name(r3)  # the defaults: sidebands, expect
wd = spec.image_for_name(r3 + ":aa_ramp=widen")
t.check("control: the model's defaults are aa_phase=sidebands and "
        "aa_ramp=expect", e2e.max_abs(sb[1], spec.image_for_name(
            r3 + ":aa_phase=sidebands:aa_ramp=expect")[1]) == 0)
t.check("control: aa_phase=sidebands's T is not aa_phase=filter's",
        e2e.max_abs(sb[0], spec.image_for_name(r3 + ":aa_phase=filter")[0])
        > 10 * TOL)
t.check("control: aa_ramp=expect's TR is not aa_ramp=widen's",
        e2e.max_abs(sb[1], wd[1]) > 10 * TOL)
t.check("control: time alone changes nothing in the model model",
        e2e.max_abs(spec.image_for_name("gardner:res=256x128:time=4")[0],
                    ref0) == 0)

# The hash itself: seed 0 gives all-zero phases; others are in [0, 2pi)
# and the four slots of a term differ.
ph = [spec.phase_radians(3, 1, s) for s in range(4)]
t.check("hash: seed 3 term 1 phases are distinct and in [0, 2pi): %s"
        % ["%.6f" % v for v in ph],
        len(set(ph)) == 4 and all(0 <= v < 2 * np.pi for v in ph))
t.check("hash: seed -1 and seed 2^64-1 agree",
        spec.phase_hash(-1, 2, 3) == spec.phase_hash((1 << 64) - 1, 2, 3))

# --------------------------------------------------------------------------
# 3. coverage (model.md §7): T1 solved from the texture's distribution.
# --------------------------------------------------------------------------

for cov in (0.5, 0.2):
    name = ("gardner:res=512x512:window=0.1,0.3,40.1,40.3:aa=none:coverage=%g"
            % cov)
    r = e2e.iinfo("-v", name)
    t.check("iinfo -v %s exits 0" % name, r.rc == 0, r)
    attrs = e2e.iinfo_attributes(r.out)
    T1 = None
    try:
        T1 = float(attrs["gardner:resolved_t1"])
        t.check("coverage=%g: iinfo -v reports gardner:resolved_t1 = %g" % (cov, T1),
                0 < T1 < 1)
    except (KeyError, ValueError):
        t.check("coverage=%g: iinfo -v reports gardner:resolved_t1" % cov, False,
                r.out)
    t.check("coverage=%g: iinfo -v reports gardner:coverage" % cov,
            attrs.get("gardner:coverage") == "%g" % cov,
            "got %r" % attrs.get("gardner:coverage"))
    img = render(name, "coverage%g.exr" % cov)
    if img is None or T1 is None:
        continue
    TR = img.channel("TR")
    frac = float(np.mean(TR < 1))
    t.check("coverage=%g: fraction of pixels with TR < 1 is %.4f (within "
            "0.03)" % (cov, frac), abs(frac - cov) <= 0.03)
    # T does not depend on coverage; TR is eq. 9 with the reported T1.
    check_image("coverage=%g" % cov, img, name, T1=T1)
    # The independent estimate: the (1 - coverage) quantile of T over the
    # same large window.
    Tref = spec.image_for_name(name)[0]
    q = float(np.quantile(Tref, 1 - cov))
    t.check("coverage=%g: T1 %.4f is the (1-coverage) quantile of T "
            "(%.4f, within 0.01)" % (cov, T1, q), abs(T1 - q) <= 0.01)
    d = t.guard("bindings open %s" % name, e2e.read_image, name)
    if d is not None:
        v = d.spec["attribs"].get("gardner:resolved_t1")
        t.check("coverage=%g: bindings see gardner:resolved_t1 = %s" % (cov, v),
                v is not None and abs(float(v) - T1) <= 1e-6)

# --------------------------------------------------------------------------
# 4. The same window at two resolutions samples the same texture (model.md §8).
# --------------------------------------------------------------------------

win = "window=-1.25,0.5,2.75,2.5"
lo_name = "gardner:res=96x48:%s:aa=none:seed=5" % win
hi_name = "gardner:res=288x144:%s:aa=none:seed=5" % win
imgs = check_names([(lo_name, "res_lo"), (hi_name, "res_hi")]
                   + [("gardner:res=%s:%s:seed=5" % (res, win), "fade_" + res)
                      for res in ("96x48", "288x144")])
lo, hi = imgs.get("res_lo"), imgs.get("res_hi")
if lo is not None and hi is not None:
    # Pixel (i, j) of the W-wide image and pixel (3i+1, 3j+1) of the
    # 3W-wide image share a centre: with aa=none they are the same sample.
    t.check_close("aa=none: 288x144 pixels (3i+1, 3j+1) equal the 96x48 "
                  "pixels (i, j)", hi.pixels[1::3, 1::3, :], lo.pixels, 1e-5)
# With the default box (the fade_* images above, named before the default
# changed) both are the same
# continuous texture at their own band limit: each equals the model at its
# own centres and footprint.

t.finish()
