# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: colour through OpenColorIO, checked against a real client.

* the shipped config passes `ociocheck`;
* every display-referred output (PNG 8-bit, TIFF 16-bit, both views, with
  and without a look) equals what oiiotool makes from the EXR with the same
  config: `oiiotool --colorconfig CONFIG out.exr --ch R,G,B,A --ociodisplay
  DISPLAY VIEW -o check.png`, compared by idiff with its default thresholds
  (`--ch` because oiiotool 2.4's --ociodisplay mixes channels beyond the
  fourth into its transform); from a half EXR, within one 8-bit step;
* the config is chosen as OCIO tools do: --colorconfig, else $OCIO, else the
  shipped one;
* a background plate is converted from its declared colour space, or the
  one its metadata names, into the working space exactly as oiiotool's
  --colorconvert does (also after a resize, and into ACEScg); a `gardner:`
  name works as a plate.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_color")

CFG = ce.CONFIG
DISPLAY = "sRGB - Display"
W, H = 96, 54
RES = "%dx%d" % (W, H)

r = e2e.run(["ociocheck", "--iconfig", CFG])
t.check("ociocheck passes on tools/ocio/config.ocio",
        r.rc == 0 and "passed" in r.out and "ERROR" not in r.out, r)
for name in ("ACEScg", "ACES2065-1", "Linear Rec.709 (sRGB)",
             "sRGB - Texture", "Raw", "ACES 1.0 - SDR Video",
             "Un-tone-mapped"):
    t.check("the config has '%s'" % name, name in r.out, r.out[-2000:])
with open(CFG) as f:
    text = f.read()
t.check("the config uses no file transforms (built-in transforms only)",
        "FileTransform" not in text and "!<BuiltinTransform>" in text)


def idiff_same(label, a, b):
    r = e2e.idiff(a, b)
    t.check("%s: idiff (default thresholds) finds them equal" % label,
            r.rc == 0, r)


def display_check(label, view, ext, extra_args=(), oiio_mods="",
                  oiio_type=()):
    out = t.path("%s.exr" % label)
    disp = t.path("%s.%s" % (label, ext))
    # A float EXR, so that oiiotool starts from the very values the
    # display output was made from (a half EXR rounds them first).
    r = ce.composite("--default-scene", "-q", "--res", RES, "--type", "float",
                     "-o", out, "-o", disp, *extra_args)
    if not t.check("%s: render exits 0" % label, r.rc == 0, r):
        return
    check = t.path("%s_check.%s" % (label, ext))
    r = e2e.oiiotool("--colorconfig", CFG, out, "--ch", "R,G,B,A",
                     "--ociodisplay" + oiio_mods, DISPLAY, view, *oiio_type,
                     "-o", check)
    if t.check("%s: oiiotool --ociodisplay '%s' '%s' exits 0"
               % (label, DISPLAY, view), r.rc == 0, r):
        idiff_same("%s: %s output vs oiiotool" % (label, ext), disp, check)


display_check("sdr_png", "ACES 1.0 - SDR Video", "png")

# From a half EXR (the default type) oiiotool starts from rounded values:
# compositor.md says some pixels then differ by one 8-bit step, never more.
half_exr, half_png = t.path("half.exr"), t.path("half.png")
r = ce.composite("--default-scene", "-q", "--res", RES, "-o", half_exr, "-o",
                 half_png)
if t.check("half EXR and PNG: render exits 0", r.rc == 0, r):
    check = t.path("half_check.png")
    r = e2e.oiiotool("--colorconfig", CFG, half_exr, "--ch", "R,G,B,A",
                     "--ociodisplay", DISPLAY, "ACES 1.0 - SDR Video", "-o",
                     check)
    if t.check("half EXR: oiiotool --ociodisplay exits 0", r.rc == 0, r):
        a = np.rint(e2e.read_image(half_png).pixels * 255)
        b = np.rint(e2e.read_image(check).pixels * 255)
        steps = np.abs(a - b)
        t.check("half EXR: oiiotool's PNG is within one 8-bit step of ours "
                "(%.2f %% of pixels differ)"
                % (100.0 * np.mean(np.any(steps > 0, axis=2))),
                a.shape == b.shape and steps.max() <= 1, steps.max())
display_check("untonemapped_png", "Un-tone-mapped", "png",
              ("--view", "Un-tone-mapped"))
display_check("sdr_tif", "ACES 1.0 - SDR Video", "tif",
              oiio_type=("-d", "uint16"))
LOOK = "ACES 1.3 Reference Gamut Compression"
display_check("look_png", "ACES 1.0 - SDR Video", "png", ("--look", LOOK),
              oiio_mods=":looks=%s" % LOOK)

# Config choice: --colorconfig, $OCIO, built-in give the same pixels here
# (the same file); the metadata names which was used.
base = t.path("sdr_png.png")
for label, args, env in (
        ("--colorconfig", ("--colorconfig", CFG), {"OCIO": None}),
        ("$OCIO", (), {"OCIO": CFG})):
    out = t.path("cfg_%s.exr" % label.strip("-$"))
    png = t.path("cfg_%s.png" % label.strip("-$"))
    r = ce.composite("--default-scene", "-q", "--res", RES, "-o", out, "-o",
                     png, *args, env=env)
    if t.check("config from %s: exits 0" % label, r.rc == 0, r):
        idiff_same("config from %s" % label, png, base)
        img = e2e.read_image(out)
        t.check("config from %s: the EXR names it" % label,
                img.spec["attribs"].get("composite:colorconfig") == CFG,
                img.spec["attribs"].get("composite:colorconfig"))
img = e2e.read_image(t.path("sdr_png.exr"))
t.check("no --colorconfig, no $OCIO: the built-in config is used",
        img.spec["attribs"].get("composite:colorconfig", "")
        .startswith("built-in"), img.spec["attribs"])
r = ce.composite("--default-scene", "-q", "-o", t.path("x.exr"),
                 env={"OCIO": t.path("missing.ocio")})
t.check("$OCIO naming a missing file is an error",
        r.rc != 0 and "$OCIO" in r.err and not os.path.exists(t.path("x.exr")),
        r)

# --------------------------------------------------------------------------
# Background plates.
# --------------------------------------------------------------------------

plate = t.path("plate.png")
r = e2e.oiiotool("--pattern", "fill:topleft=0.9,0.2,0.1:topright=0.1,0.8,0.3:"
                 "bottomleft=0.2,0.3,0.9:bottomright=1,1,0.5",
                 RES, "3", "-d", "uint8", "-o", plate)
t.check("make an 8-bit sRGB plate with oiiotool", r.rc == 0, r)
big = t.path("plate_big.png")
r = e2e.oiiotool(plate, "--resize", "%dx%d" % (2 * W, 2 * H), "-o", big)
t.check("make a plate of twice the size", r.rc == 0, r)


def plate_scene(image, colorspace=None, working=None):
    bg = {"image": image}
    if colorspace:
        bg["colorspace"] = colorspace
    sc = {
        "camera": {"position": [0, 0, 0], "look_at": [0, 1, 0], "vfov": 40,
                   "resolution": [W, H]},
        "background": bg,
        "layers": [{"name": "speck", "type": "ellipsoids",
                    "ellipsoids": [{"center": [0, 100, 0],
                                    "radii": [1, 1, 1]}]}],
    }
    if working:
        sc["color"] = {"working_space": working}
    return sc


def plate_check(label, scene, reference_args):
    r, img = ce.render(t, scene, "%s.exr" % label, "--type", "float")
    if not t.check("%s: render exits 0" % label, r.rc == 0, r) or img is None:
        return
    ref = t.path("%s_ref.exr" % label)
    r = e2e.oiiotool("--colorconfig", CFG, *reference_args, "-d", "float",
                     "-o", ref)
    if not t.check("%s: oiiotool reference exits 0" % label, r.rc == 0, r):
        return
    want = e2e.read_image(ref).pixels[..., :3]
    free = img.channel("speck.A") == 0
    t.check("%s: the speck covers a few pixels only (%d free)"
            % (label, int(free.sum())), free.sum() > W * H - 60)
    got = ce.rgba(img)[..., :3]
    t.check_close("%s: the background equals oiiotool's conversion" % label,
                  got[free], want[free], 2e-5)
    t.check("%s: the background is opaque" % label,
            np.all(img.channel("A") == 1))


plate_check("plate_declared", plate_scene(plate, "sRGB - Texture"),
            (plate, "--colorconvert", "sRGB - Texture",
             "Linear Rec.709 (sRGB)"))
plate_check("plate_metadata", plate_scene(plate),
            (plate, "--colorconvert", "sRGB - Texture",
             "Linear Rec.709 (sRGB)"))
plate_check("plate_acescg", plate_scene(plate, "sRGB - Texture", "ACEScg"),
            (plate, "--colorconvert", "sRGB - Texture", "ACEScg"))
for label, want in (("plate_declared", (0.64, 0.33, 0.3, 0.6, 0.15, 0.06,
                                         0.3127, 0.329)),
                    ("plate_acescg", (0.713, 0.293, 0.165, 0.83, 0.128, 0.044,
                                      0.32168, 0.33767))):
    if os.path.isfile(t.path(label + ".exr")):
        got = e2e.read_image(t.path(label + ".exr")).spec["attribs"].get(
            "chromaticities")
        t.check("%s: the EXR's chromaticities are the working space's" % label,
                got is not None and np.allclose(got, want, atol=1e-6),
                got)
plate_check("plate_resized", plate_scene(big, "sRGB - Texture"),
            (big, "--resize", RES, "--colorconvert", "sRGB - Texture",
             "Linear Rec.709 (sRGB)"))

# A `gardner:` name as the plate: its T channel, as grey, untouched (Raw).
name = "gardner:res=%s:seed=3" % RES
r, img = ce.render(t, plate_scene(name, "Raw"), "plate_gardner.exr",
                   "--type", "float")
if t.check("gardner: plate: render exits 0", r.rc == 0, r) and img:
    T = e2e.read_image(name).channel("T")
    free = img.channel("speck.A") == 0
    for c in "RGB":
        t.check_close("gardner: plate: %s is the plug-in's T" % c,
                      img.channel(c)[free], T[free], 1e-6)

t.finish()
