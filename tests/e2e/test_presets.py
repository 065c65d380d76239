# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: cloud types, `preset=NAME` (presets.h, gardner_name.h),
through the real oiiotool, iinfo and idiff.

* `gardner:preset=cirrus:res=64x32` is bit-identical to the same name with
  the preset's keys (and its window, `extent` metres high) spelled out, in
  the plane and the sky view (where the preset gives the altitude); a plain
  name is not (a control);
* every key overrides the preset wherever it stands: `seed=5:preset=cumulus`
  keeps seed 5; the metadata shows gardner:preset=cumulus and the plane
  fallback's fx; the fingerprint differs from the spelled-out name's, as
  `preset` is a resolved key;
* the REST form and a preset file with a `preset = stratus` line give the
  colon form's pixels; the file's other lines and the REST pairs override
  the type;
* the resolved keys of ImageDescription, read back as a `gardner:` name,
  give the same pixels;
* an unknown or repeated preset: non-zero exit, a message naming `preset`,
  the value and every type, and no output file.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402

t = e2e.Test("presets")
START_DIR = os.getcwd()
os.chdir(t.dir)  # preset file names are relative, as a user types them

TYPES = ["cirrus", "cirrostratus", "altostratus", "stratus",
         "stratocumulus", "cumulus", "cumulonimbus"]
# lib/gardner/presets.cpp's cirrus entry, spelled out: a change of the
# table must be made here too (the test then says the preset is its keys).
CIRRUS_KEYS = ("terms=auto:fx=3e-5:fy=2.4e-4:gain=0.7:phase=4:seed=11"
               ":t1=0.25:d=0.4:ambient=0.75:texmix=0.5:specmix=0.1"
               ":color=0.96,0.97,1")
CIRRUS_ALTITUDE = "9000"
CIRRUS_EXTENT = 40000


def write(name, text):
    with open(t.path(name), "w") as f:
        f.write(text)


def render(jobs):
    """oiiotool NAME -d float -o TAG.exr for each (tag, name), several at a
    time; {tag: pixels} for the ones written."""
    runs = [[e2e.OIIOTOOL, name, "-d", "float", "-o", t.path(tag + ".exr")]
            for tag, name in jobs]
    out = {}
    for (tag, name), r in zip(jobs, e2e.run_many(runs, cwd=t.dir)):
        if t.check("oiiotool %s exits 0" % name, r.rc == 0, r):
            img = t.guard("read %s.exr" % tag, e2e.read_image,
                          t.path(tag + ".exr"))
            if img is not None:
                out[tag] = img.pixels
    return out


def attribs(name):
    info = t.guard("describe %s" % name, ph.describe, name)
    return info["attribs"] if info else {}


# --------------------------------------------------------------------------
# 1. A preset is its keys
# --------------------------------------------------------------------------

RGBA = ":channels=T,TR,A,I,R,G,B"
write("clouds.gardner", "")  # the REST names' preset file, without keys
window = "0,0,%d,%d" % (2 * CIRRUS_EXTENT, CIRRUS_EXTENT)
JOBS = [
    ("plane_preset", "gardner:preset=cirrus:res=64x32" + RGBA),
    ("plane_keys", "gardner:res=64x32:window=%s:%s%s"
     % (window, CIRRUS_KEYS, RGBA)),
    ("sky_preset", "gardner:preset=cirrus:view=sky:res=64x32" + RGBA),
    ("sky_keys", "gardner:view=sky:res=64x32:altitude=%s:%s%s"
     % (CIRRUS_ALTITUDE, CIRRUS_KEYS, RGBA)),
    ("plain", "gardner:res=64x32" + RGBA),
    ("rest", "clouds.gardner?preset=cirrus&res=64x32&channels=T,TR,A,I,R,G,B"),
]
px = render(JOBS)
ph.check_bits(t, "plane view: preset=cirrus equals its keys and a window "
              "%s, bit for bit" % window,
              px.get("plane_preset"), px.get("plane_keys"))
ph.check_bits(t, "sky view: preset=cirrus equals its keys and altitude=%s, "
              "bit for bit" % CIRRUS_ALTITUDE,
              px.get("sky_preset"), px.get("sky_keys"))
ph.check_bits(t, "REST form clouds.gardner?preset=cirrus equals the colon "
              "form", px.get("rest"), px.get("plane_preset"))
t.check("control: a plain name differs from preset=cirrus",
        px.get("plain") is not None and px.get("plane_preset") is not None
        and ph.bits_detail(px["plain"], px["plane_preset"]) != "")
for tag in ("plane_preset", "sky_preset"):
    # (At 64x32 the series is short and cirrus faint, but not absent.  Its
    # clear sky is A < 0.01, not 0: under aa_ramp=expect, model.md §5.5, a
    # pixel whose texture the filter smoothed keeps the ramp's tail.)
    t.check("control: %s is not empty sky nor an even veil (some A > 0.02, "
            "some A < 0.01)" % tag,
            px.get(tag) is not None
            and float(px[tag][:, :, 2].max()) > 0.02
            and float(px[tag][:, :, 2].min()) < 0.01,
            px.get(tag) is not None and (float(px[tag][:, :, 2].min()),
                                         float(px[tag][:, :, 2].max())))

# idiff agrees (the way a user would compare), and fails for the control.
r = e2e.idiff("-fail", "0", t.path("plane_preset.exr"),
              t.path("plane_keys.exr"))
t.check("idiff -fail 0: preset=cirrus and its keys match", r.rc == 0,
        r.out + r.err)
r = e2e.idiff("-fail", "0", t.path("plane_preset.exr"), t.path("plain.exr"))
t.check("control: idiff -fail 0 tells preset=cirrus from a plain name",
        r.rc != 0, r.out + r.err)

# --------------------------------------------------------------------------
# 2. Overrides and metadata
# --------------------------------------------------------------------------

a = attribs("gardner:seed=5:preset=cumulus:res=16x8")
t.check("seed=5:preset=cumulus keeps gardner:seed 5",
        a.get("gardner:seed") == 5, a.get("gardner:seed"))
t.check("seed=5:preset=cumulus has gardner:preset cumulus",
        a.get("gardner:preset") == "cumulus", a.get("gardner:preset"))
t.check("cumulus as a plane draws its fallback (gardner:fx 3e-04)",
        a.get("gardner:fx") == 3e-04, a.get("gardner:fx"))
t.check("cumulus: no gardner:preset_file for a name that is no file",
        "gardner:preset_file" not in a, a.get("gardner:preset_file"))
t.check("cumulus: ImageDescription starts with preset=cumulus",
        "plane view: preset=cumulus res=16x8"
        in a.get("ImageDescription", ""), a.get("ImageDescription"))
a = attribs("gardner:preset=cumulus:res=16x8")
t.check("control: preset=cumulus alone has the preset's seed (not 5)",
        a.get("gardner:seed") not in (None, 5), a.get("gardner:seed"))

a = attribs("gardner:altitude=2500:view=sky:preset=cirrus:res=16x8")
t.check("altitude given before the preset wins (gardner:altitude 2500)",
        a.get("gardner:altitude") == 2500, a.get("gardner:altitude"))
a = attribs("gardner:view=sky:preset=cirrus:res=16x8")
t.check("the preset gives the sky view's altitude (gardner:altitude %s)"
        % CIRRUS_ALTITUDE,
        a.get("gardner:altitude") == float(CIRRUS_ALTITUDE),
        a.get("gardner:altitude"))

a = attribs("gardner:res=16x8")
t.check("a name without a preset shows gardner:preset none",
        a.get("gardner:preset") == "none", a.get("gardner:preset"))

sha_preset = attribs(JOBS[0][1]).get("oiio:SHA-1")
sha_keys = attribs(JOBS[1][1]).get("oiio:SHA-1")
t.check("oiio:SHA-1 changes with preset (a resolved key)",
        sha_preset and sha_keys and sha_preset != sha_keys,
        "%r %r" % (sha_preset, sha_keys))

r = e2e.iinfo("-v", "gardner:preset=stratocumulus:res=16x8", cwd=t.dir)
t.check("iinfo -v shows gardner:preset \"stratocumulus\"",
        r.rc == 0 and e2e.iinfo_attributes(r.out).get("gardner:preset")
        == "stratocumulus", r)

# --------------------------------------------------------------------------
# 3. A preset file's `preset` line
# --------------------------------------------------------------------------

write("st.gardner", "# stratus, 64x32\nres = 64x32\npreset = stratus\n")
write("st_over.gardner",
      "res = 64x32\nseed = 77   # overrides the type's seed\n"
      "preset = stratus\n")
px = render([
    ("file", "st.gardner"),
    ("file_rest", "st.gardner?seed=77"),
    ("file_over", "st_over.gardner"),
    ("colon", "gardner:preset=stratus:res=64x32"),
    ("colon_seed", "gardner:preset=stratus:res=64x32:seed=77"),
])
ph.check_bits(t, "preset file with `preset = stratus` equals "
              "gardner:preset=stratus", px.get("file"), px.get("colon"))
ph.check_bits(t, "st.gardner?seed=77 equals gardner:preset=stratus:seed=77",
              px.get("file_rest"), px.get("colon_seed"))
ph.check_bits(t, "a seed line before the preset line overrides it",
              px.get("file_over"), px.get("colon_seed"))
t.check("control: seed=77 changes the stratus texture",
        px.get("colon") is not None and px.get("colon_seed") is not None
        and ph.bits_detail(px["colon"], px["colon_seed"]) != "")
a = attribs("st.gardner?seed=77")
t.check("st.gardner?seed=77: gardner:preset stratus, gardner:preset_file "
        "st.gardner, gardner:seed 77",
        a.get("gardner:preset") == "stratus"
        and a.get("gardner:preset_file") == "st.gardner"
        and a.get("gardner:seed") == 77,
        "%r %r %r" % (a.get("gardner:preset"), a.get("gardner:preset_file"),
                      a.get("gardner:seed")))

# --------------------------------------------------------------------------
# 4. The resolved keys read back as a name
# --------------------------------------------------------------------------

for name in ("gardner:preset=cumulonimbus:res=48x24:seed=4" + RGBA,
             "gardner:view=sky:preset=altostratus:res=48x24:pitch=30" + RGBA,
             "st.gardner?seed=77"):
    desc = attribs(name).get("ImageDescription", "")
    pairs = [p for p in desc.split(": ", 1)[-1].split() if "=" in p]
    again = "gardner:" + ":".join(pairs)
    t.check("%s: ImageDescription starts with preset=" % name,
            pairs and pairs[0].startswith("preset="), desc)
    both = render([("orig", name), ("again", again)])
    ph.check_bits(t, "%s: its ImageDescription's keys as a name give the "
                  "same pixels" % name, both.get("orig"), both.get("again"))

# --------------------------------------------------------------------------
# 5. Errors
# --------------------------------------------------------------------------

write("bad_type.gardner", "res = 16x8\npreset = stratos\n")
write("two_types.gardner", "preset = stratus\npreset = cirrus\n")
ERRORS = [
    ("gardner:preset=nope:res=16x8",
     ["key 'preset'", "'nope'", "is not a cloud type", "expected one of"]
     + TYPES),
    ("gardner:preset=cirrus:res=16x8:preset=stratus",
     ["key 'preset'", "'stratus'", "second cloud type", "'cirrus'"]),
    ("clouds.gardner?preset=Cirrus", ["key 'preset'", "'Cirrus'"] + TYPES),
    ("bad_type.gardner", ["bad_type.gardner:2", "key 'preset'", "'stratos'",
                          "cumulonimbus"]),
    ("two_types.gardner", ["two_types.gardner:2", "key 'preset'",
                           "second cloud type"]),
    ("st.gardner?preset=cirrus", ["key 'preset'", "'cirrus'",
                                  "second cloud type", "'stratus'"]),
]
runs = [[e2e.OIIOTOOL, name, "-d", "float", "-o", t.path("err%d.exr" % k)]
        for k, (name, _) in enumerate(ERRORS)]
for k, ((name, texts), r) in enumerate(zip(ERRORS, e2e.run_many(runs,
                                                                cwd=t.dir))):
    ph.check_failure(t, "oiiotool %s" % name, r, texts,
                     t.path("err%d.exr" % k))

os.chdir(START_DIR)
t.finish()
