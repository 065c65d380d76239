# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: channels, pixel types, metadata and image-key errors of the
plug-in (gardner_name.h, gardner_input.cpp; model.md §6, 7).

* channels=T,TR,A,I,R,G,B: A = 1 - TR (model.md §7: opacity), I = eq. 8 for the
  plane view seen from below (N = V = (0,0,-1), Lambert Id, Phong Is,
  computed here in numpy) with a sun that lights the underside (Id > 0) and
  one above the plane (Id = 0), R,G,B = I * color * sun_color * A
  (premultiplied, model.md §9); `rgba` is R,G,B,A;
* type=half|uint16|uint8 hold the float image converted;
* metadata: every resolved key as gardner:KEY (and in ImageDescription),
  gardner:resolved_t1 (the threshold in force), Software, oiio:SHA-1 (same for one texture, different when any key changes),
  oiio:ColorSpace only with colour channels;
* bad image keys: non-zero exit, a message naming the key, the value and
  what is accepted, no output file.
"""

import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402
import gardner_spec as spec  # noqa: E402

import numpy as np  # noqa: E402

t = e2e.Test("plugin_channels")

BASE = "gardner:res=64x48:seed=3"
SHADING = dict(ambient=0.3, texmix=0.5, specmix=0.4, shininess=5.0)
COLOR = (0.9, 0.7, 0.5)
SUN_COLOR = (1.0, 0.8, 0.6)
SHADE_KEYS = (":ambient=0.3:texmix=0.5:specmix=0.4:shininess=5"
              ":color=0.9,0.7,0.5:sun_color=1,0.8,0.6")
ALL = ":channels=T,TR,A,I,R,G,B"

# --------------------------------------------------------------------------
# Error names go through oiiotool, started first so they run while the
# bindings checks below work.
# --------------------------------------------------------------------------

ERRORS = [
    # (pairs appended to BASE, texts the message must hold)
    ("channels=", ["key 'channels'", "''", "empty",
                   "T, TR, A, I, R, G, B", "rgba"]),
    ("channels=T,T", ["key 'channels'", "'T,T'", "repeats 'T'", "distinct"]),
    ("channels=T,X", ["key 'channels'", "'T,X'", "unknown channel 'X'",
                      "T, TR, A, I, R, G, B"]),
    ("channels=R,G,B", ["key 'channels'", "R, G and B", "'A'"]),
    ("type=int32", ["key 'type'", "'int32'", "float, half, uint16, uint8"]),
    ("tile=8192x64", ["key 'tile'", "'8192x64'", "out of range", "4096"]),
    ("tile=0x64", ["key 'tile'", "'0x64'", "out of range", "WxH"]),
    ("mip=2", ["key 'mip'", "'2'", "0 or 1"]),
    ("view=sky:tileable=1", ["key 'tileable'", "view=plane"]),
    ("view=top", ["key 'view'", "'top'", "plane, sky"]),
    ("view=sky:fov=180", ["key 'fov'", "'180'", "(0, 180)"]),
    ("view=sky:pitch=95", ["key 'pitch'", "'95'", "[-90, 90]"]),
    ("view=sky:camera_height=10:altitude=10",
     ["key 'camera_height'", "altitude", "10"]),
]
error_names = [BASE + ":" + pairs for pairs, _ in ERRORS]
from concurrent.futures import ThreadPoolExecutor  # noqa: E402
pool = ThreadPoolExecutor(max_workers=1)
pending_errors = pool.submit(
    e2e.run_many, [[e2e.OIIOTOOL, name, "-o", t.path("err%02d.exr" % k)]
                   for k, name in enumerate(error_names)], t.dir, 2)
pending_iinfo = pool.submit(
    e2e.iinfo, "-v", BASE + ":channels=T,TR,I:sun=0,0,2:t1=0.3:tile=32x16")

# --------------------------------------------------------------------------
# 1. Channels T, TR, A, I, R, G, B
# --------------------------------------------------------------------------


def shading_I(T, sun):
    """eq. 8 on the plane seen from below, in float64 from the plug-in's T:
    N = V = (0,0,-1), Id = max(0, N.L), Is = max(0, R.V)^shininess,
    R = 2(N.L)N - L, L the normalised sun."""
    L = np.asarray(sun, dtype=np.float64)
    L = L / np.linalg.norm(L)
    N = np.array([0.0, 0.0, -1.0])
    V = N
    NL = float(N @ L)
    Id = max(0.0, NL)
    R = 2 * NL * N - L
    Is = max(0.0, float(R @ V)) ** SHADING["shininess"]
    a, tm, s = SHADING["ambient"], SHADING["texmix"], SHADING["specmix"]
    I = (1 - a) * ((1 - tm) * ((1 - s) * Id + s * Is)
                   + tm * T.astype(np.float64)) + a
    return I, Id, Is


plain = t.guard("read %s" % BASE, ph.read_level, BASE)
ref_T, ref_TR = spec.plane_image(64, 48, {"seed": 3})
lit_img = None
for sun, lit in (((0.3, 0.2, -1.0), True), ((0.3, 0.2, 1.0), False)):
    sun_text = ",".join(repr(v) for v in sun)
    name = BASE + ALL + SHADE_KEYS + ":sun=" + sun_text
    info = t.guard("describe %s" % name, ph.describe, name)
    img = t.guard("read %s" % name, ph.read_level, name)
    if info is None or img is None:
        continue
    ch = info["channels"]
    t.check("sun=%s: channels are T, TR, A, I, R, G, B" % sun_text,
            ch == ["T", "TR", "A", "I", "R", "G", "B"], ch)
    t.check("sun=%s: the spec's alpha channel is A (index 2)" % sun_text,
            info["alpha_channel"] == 2, info["alpha_channel"])
    c = {n: img[:, :, k] for k, n in enumerate(ch)}
    ph.check_bits(t, "sun=%s: T and TR are those of the default channels"
                  % sun_text, img[:, :, :2], plain)
    t.check_close("sun=%s: T and TR match the model (gardner_spec)" % sun_text,
                  np.stack([c["T"], c["TR"]], axis=-1),
                  np.stack([ref_T, ref_TR], axis=-1), 1e-4)
    ph.check_bits(t, "sun=%s: A == 1 - TR exactly" % sun_text, c["A"],
                  np.float32(1) - c["TR"])
    I, Id, Is = shading_I(c["T"], sun)
    t.check("sun=%s: this sun gives Id %s 0 (Id=%.4f, Is=%.4f)"
            % (sun_text, ">" if lit else "=", Id, Is),
            (Id > 0) if lit else (Id == 0))
    t.check_close("sun=%s: I equals eq. 8 with N = V = (0,0,-1)" % sun_text,
                  c["I"], I, 2e-6)
    t.check("sun=%s: I varies with T (texmix > 0)" % sun_text,
            float(np.ptp(c["I"])) > 0.1)
    for k, n in enumerate("RGB"):
        want = (c["I"].astype(np.float64) * COLOR[k] * SUN_COLOR[k]
                * c["A"].astype(np.float64))
        t.check_close("sun=%s: %s == I * color * sun_color * A" % (sun_text, n),
                      c[n], want, 2e-6)
    if lit:
        lit_img = img

rgba_name = BASE + ":channels=rgba" + SHADE_KEYS + ":sun=0.3,0.2,-1.0"
rgba_info = t.guard("describe rgba", ph.describe, rgba_name)
rgba = t.guard("read rgba", ph.read_level, rgba_name)
t.check("channels=rgba is R, G, B, A with alpha channel 3",
        rgba_info and rgba_info["channels"] == ["R", "G", "B", "A"]
        and rgba_info["alpha_channel"] == 3, rgba_info and
        (rgba_info["channels"], rgba_info["alpha_channel"]))
if rgba is not None and lit_img is not None:
    ph.check_bits(t, "channels=rgba equals channels R, G, B, A of the full "
                  "list", rgba, lit_img[:, :, [4, 5, 6, 2]])

# --------------------------------------------------------------------------
# 2. Pixel types
# --------------------------------------------------------------------------

for typ in ("half", "uint16", "uint8"):
    name = BASE + ":type=" + typ
    info = t.guard("describe %s" % name, ph.describe, name)
    t.check("%s: the spec's format is %s" % (name, typ),
            info and info["format"] == typ, info and info["format"])
    native = t.guard("read %s natively" % name, ph.read_level, name, 0, typ)
    if native is None or plain is None:
        continue
    if typ == "half":
        ph.check_bits(t, "type=half equals the float image converted to half",
                      native, plain.astype(np.float16))
    else:
        top = 255 if typ == "uint8" else 65535
        want = np.round(np.clip(plain.astype(np.float64), 0, 1) * top)
        err = float(np.max(np.abs(native.astype(np.float64) - want)))
        t.check("type=%s equals round(clamp(v)*%d) of the float image within "
                "1 code value (max %g)" % (typ, top, err), err <= 1)
    as_float = t.guard("read %s as float" % name, ph.read_level, name)
    t.check_close("type=%s read as float is the %s values scaled"
                  % (typ, typ), as_float,
                  native.astype(np.float64) / (1 if typ == "half" else
                                               (255 if typ == "uint8"
                                                else 65535)), 1e-7)

# --------------------------------------------------------------------------
# 3. Metadata
# --------------------------------------------------------------------------

r = pending_iinfo.result()
attrs = e2e.iinfo_attributes(r.out)
t.check("iinfo -v exits 0", r.rc == 0, r)
WANT = {
    "gardner:res": "64x48", "gardner:seed": "3",
    # iinfo prints a number attribute with 6 significant digits, a vector
    # as "x, y, z"; the bindings' exact values are checked below.
    "gardner:window": "0, 0, 1.33333, 1",
    "gardner:channels": "T,TR,I", "gardner:type": "float",
    "gardner:tile": "32x16", "gardner:mip": "0", "gardner:view": "plane",
    "gardner:sun": "0, 0, 1", "gardner:t1": "0.3",
    "gardner:resolved_t1": "0.3",
    "gardner:fx": "1", "gardner:aa": "box", "gardner:terms": "6",
}
for k, v in WANT.items():
    t.check("iinfo -v shows %s: %s" % (k, v), attrs.get(k) == v,
            "got %r" % attrs.get(k))
t.check("iinfo -v: Software names gardner",
        "gardner" in attrs.get("Software", ""), attrs.get("Software"))
t.check("iinfo -v: oiio:SHA-1 is 40 hex digits",
        re.fullmatch(r"[0-9A-Fa-f]{40}", attrs.get("oiio:SHA-1", "")),
        attrs.get("oiio:SHA-1"))

# Every key the plug-in knows (its own list, from the unknown-key message)
# is in the metadata, resolved: the plane view has all but the camera keys.
r = ph.run_child("import gardner_e2e as e2e\n"
                 "e2e.oiio.ImageInput.open('gardner:nosuchkey=1')\n")
m = re.search(r"expected one of (.*)", r.err)
known = [k.strip() for k in m.group(1).split(",")] if m else []
t.check("the plug-in lists its keys in the unknown-key message (%d keys)"
        % len(known), len(known) > 30, r.err)
CAMERA_KEYS = {"camera_height", "heading", "pitch", "roll", "fov", "altitude"}
for view in ("plane", "sky"):
    name = BASE + ":view=" + view + ":coverage=0.5:t1=0.3"
    info = t.guard("describe %s" % name, ph.describe, name)
    a = info["attribs"] if info else {}
    want = [k for k in known if view == "sky" or k not in CAMERA_KEYS]
    missing = [k for k in want if "gardner:" + k not in a]
    t.check("view=%s: every key has its gardner:KEY (case as the key)"
            % view, info and not missing, "missing: %s" % missing)
    # README: "ImageDescription carries the same keys as text".
    desc = a.get("ImageDescription", "")
    pairs = dict(p.split("=", 1) for p in desc.split(": ", 1)[-1].split()
                 if "=" in p)
    # The attributes are typed (numbers, vectors, words): each is the value
    # its text in the description reads as.
    differ = {k: (pairs.get(k), a.get("gardner:" + k)) for k in want
              if not ph.same_value(pairs.get(k), a.get("gardner:" + k))}
    t.check("view=%s: ImageDescription lists every key=value of the "
            "gardner:KEY attributes" % view, desc and not differ,
            "differ (description, attribute): %s\n%s" % (differ, desc))
    if view == "plane":
        extra = [k for k in CAMERA_KEYS if "gardner:" + k in a]
        t.check("view=plane: no camera keys in the metadata", not extra,
                extra)
        T1 = a.get("gardner:resolved_t1")
        t.check("coverage=0.5: gardner:resolved_t1 is the solved threshold "
                "(%r), not t1" % T1,
                isinstance(T1, float) and 0 < T1 < 1 and T1 != 0.3)
        t.check("coverage=0.5: gardner:t1 still records the key t1 = 0.3",
                a.get("gardner:t1") == 0.3,
                "gardner:t1 = %r, gardner:resolved_t1 = %r"
                % (a.get("gardner:t1"), T1))


def sha(name):
    info = t.guard("describe %s" % name, ph.describe, name)
    return info["attribs"].get("oiio:SHA-1") if info else None


FP_PRESET = t.path("fp.gardner")  # empty: a preset file adds no key
with open(FP_PRESET, "w"):
    pass
base_sha = sha(BASE)
t.check("the same name twice: the same oiio:SHA-1", base_sha
        and sha(BASE) == base_sha)
for same in ("gardner:seed=3:res=64x48", "gardner:res=64x48,seed=3",
             BASE + ":fx=1:sun=0,0,5:channels=T,TR",
             FP_PRESET + "?res=64x48&seed=3"):
    t.check("%s (same resolved keys) has the same oiio:SHA-1" % same,
            sha(same) == base_sha)
CHANGES = ["seed=4", "fx=1.5", "fy=0.5", "gain=0.6", "t1=0.3", "d=0.3",
           "res=64x49", "window=0,0,1,1", "channels=T", "type=half",
           "tile=32x32", "mip=1", "aa=fade", "view=sky", "sun=0,1,1",
           "offset=1,0,0", "terms=7", "lacunarity=2.5", "phase=1",
           "zphase=1", "t0=3", "c1=2", "time=1", "wind=1,0,0", "evolve=1",
           "aa_cutoff=0.5", "ambient=0.4", "texmix=0.3", "specmix=0.2",
           "shininess=4", "color=1,0.5,0.5", "t2=0.5", "coverage=0.5",
           "tileable=1", "sun_color=1,1,0.5"]
seen = {base_sha: "(base)"}
for change in CHANGES:
    # A key of BASE is replaced, not given twice (which is refused).
    key = change.split("=")[0]
    s = sha(":".join(p for p in BASE.split(":") if not p.startswith(key + "="))
            + ":" + change)
    t.check("%s changes oiio:SHA-1" % change, s and s != base_sha
            and s not in seen, "%s (also %s)" % (s, seen.get(s)))
    seen[s] = change
SKY = BASE + ":view=sky"
sky_sha = sha(SKY)
for change in ("camera_height=1", "heading=10", "pitch=20", "roll=5",
               "fov=50", "altitude=11"):
    s = sha(SKY + ":" + change)
    t.check("view=sky: %s changes oiio:SHA-1" % change,
            s and s != sky_sha and s not in seen, s)
    seen[s] = change

for chans, colour in (("T,TR", False), ("T,TR,A,I", False), ("rgba", True),
                      ("R,G,B,A", True), ("R,A", True), ("G,A", True),
                      ("B,A", True)):
    name = BASE + ":channels=" + chans
    info = t.guard("describe %s" % name, ph.describe, name)
    cs = info["attribs"].get("oiio:ColorSpace") if info else "?"
    if colour:
        t.check("channels=%s: oiio:ColorSpace is present (Linear)" % chans,
                cs == "Linear", "got %r" % cs)
    else:
        t.check("channels=%s: no oiio:ColorSpace" % chans, cs is None,
                "got %r" % cs)

# --------------------------------------------------------------------------
# 4. Errors
# --------------------------------------------------------------------------

results = pending_errors.result()
for k, ((pairs, texts), r) in enumerate(zip(ERRORS, results)):
    ph.check_failure(t, "oiiotool %s:%s" % (BASE, pairs), r, texts,
                     t.path("err%02d.exr" % k))
verdicts, r = ph.open_in_child(error_names)
t.check("bindings child process ran", r.rc == 0, r)
for name, (pairs, texts) in zip(error_names, ERRORS):
    ph.check_binding_failure(t, pairs, verdicts.get(name), texts, r.err)
pool.shutdown()

t.finish()
