# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: the forms of a name (gardner_name.h) and preset files.

* `gardner:res=96x64:seed=3:fx=1.5`, the REST form over an empty preset
  file, `e.gardner?res=96x64&seed=3&fx=1.5`, and the preset file
  `p.gardner` (res, seed; comments, blank lines, spaces, trailing
  comments) named `p.gardner?fx=1.5` give bit-identical pixels,
  through oiiotool and through the bindings; a REST key overrides the
  same key of the preset;
* the metadata: gardner:preset_file for preset files only (gardner:preset
  is the cloud type, `none` here), one fingerprint for one texture
  whatever its form;
* preset errors: a malformed line and a bad value name the file and the
  line (and the key), a directory or an unreadable file is refused; each
  time oiiotool exits non-zero and writes nothing;
* the edges of the forms: the bare `gardner` (OpenImageIO's format name)
  and `gardner:` open the default texture; a `.gardner` name, with `?` or
  without, that is no file is refused naming the path tried (so
  `cumulus.gardner?seed=4` reads the file in a folder that holds it and is
  refused in one that does not, never the default texture), as is a key
  given twice in a name or in a preset file; a REST key overrides the
  file's; a preset file may start with a UTF-8 byte-order mark.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402

t = e2e.Test("plugin_forms")
SOURCE = os.environ.get("GARDNER_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
START_DIR = os.getcwd()
os.chdir(t.dir)  # preset names are relative, as a user types them


def write(name, text):
    with open(t.path(name), "w") as f:
        f.write(text)


# --------------------------------------------------------------------------
# Presets
# --------------------------------------------------------------------------

write("p.gardner",
      "# A preset for the forms test: res and seed; fx comes from the name.\n"
      "\n"
      "   # an indented comment\n"
      "res = 96x64     # trailing comment\n"
      "\t\n"
      "  seed=3\n"
      "\n")
# Every key the name also gives, with other values: the name must win.
write("q.gardner",
      "res = 96x64\n"
      "seed = 7   # overridden by ?seed=3\n"
      "fx = 2     # overridden by &fx=1.5\n")
write("bad_syntax.gardner",
      "# line 1\n"
      "res = 96x64\n"
      "\n"
      "this line has no equals sign\n"
      "seed = 3\n")
write("bad_value.gardner",
      "res = 96x64\n"
      "# line 2\n"
      "gain = 1.5   # out of (0, 1)\n")
write("bad_key.gardner",
      "res = 96x64\n"
      "seeds = 3\n")
write("no_key.gardner",
      "res = 96x64\n"
      "   = 3\n")
write("e.gardner", "")  # the REST form's keys over no keys of a file
os.mkdir(t.path("x.gardner"))
write("ro.gardner", "res = 96x64\nseed = 3\n")
os.chmod(t.path("ro.gardner"), 0)

COLON = "gardner:res=96x64:seed=3:fx=1.5"
REST = "e.gardner?res=96x64&seed=3&fx=1.5"
PRESET = "p.gardner?fx=1.5"
OVERRIDE = "q.gardner?seed=3&fx=1.5"
FORMS = [("colon", COLON), ("rest", REST), ("preset", PRESET),
         ("override", OVERRIDE)]

# --------------------------------------------------------------------------
# 1. The same pixels from every form
# --------------------------------------------------------------------------

args = []
for tag, name in FORMS:
    args += [name, "-d", "float", "-o", t.path(tag + ".exr")]
r = e2e.oiiotool(*args, cwd=t.dir)
t.check("oiiotool with the four forms exits 0", r.rc == 0, r)
from_tool = {}
for tag, name in FORMS:
    p = t.path(tag + ".exr")
    if t.check("oiiotool wrote %s.exr for %s" % (tag, name),
               os.path.isfile(p)):
        img = t.guard("read %s.exr" % tag, e2e.read_image, p)
        if img is not None:
            from_tool[tag] = img.pixels

base = from_tool.get("colon")
for tag, name in FORMS[1:]:
    ph.check_bits(t, "oiiotool: %s and %s give bit-identical pixels"
                  % (name, COLON), from_tool.get(tag), base)

direct = {}
for tag, name in FORMS:
    direct[tag] = t.guard("bindings read %s" % name, ph.read_level, name)
    ph.check_bits(t, "bindings: %s equals oiiotool's %s" % (name, COLON),
                  direct[tag], base)
t.check("the image is 96x64 with channels T, TR",
        base is not None and base.shape == (64, 96, 2))

# The preset alone (no REST) is another texture: the REST keys matter.
for name in ("p.gardner", "q.gardner"):
    other = t.guard("bindings read %s" % name, ph.read_level, name)
    t.check("control: %s alone differs from %s" % (name, COLON),
            other is not None and base is not None
            and ph.bits_detail(other, base) != "")

# --------------------------------------------------------------------------
# 2. Metadata: preset, resolved keys, fingerprint
# --------------------------------------------------------------------------

infos = {tag: t.guard("describe %s" % name, ph.describe, name)
         for tag, name in FORMS}
for tag, name in FORMS:
    info = infos.get(tag)
    a = info["attribs"] if info else {}
    t.check("%s: gardner:seed is 3 and gardner:fx is 1.5" % name,
            a.get("gardner:seed") == 3 and a.get("gardner:fx") == 1.5,
            "seed %r fx %r" % (a.get("gardner:seed"), a.get("gardner:fx")))
    want = {"rest": "e.gardner", "preset": "p.gardner",
            "override": "q.gardner"}.get(tag)
    t.check("%s: gardner:preset_file is %r" % (name, want),
            a.get("gardner:preset_file") == want,
            "got %r" % a.get("gardner:preset_file"))
    t.check("%s: gardner:preset (the cloud type) is 'none'" % name,
            a.get("gardner:preset") == "none",
            "got %r" % a.get("gardner:preset"))
shas = {tag: (infos[tag] or {}).get("attribs", {}).get("oiio:SHA-1")
        for tag in infos}
t.check("one texture, one oiio:SHA-1 in every form",
        shas.get("colon") and len(set(shas.values())) == 1, shas)

r = e2e.iinfo("-v", PRESET, cwd=t.dir)
attrs = e2e.iinfo_attributes(r.out)
t.check("iinfo -v %s exits 0" % PRESET, r.rc == 0, r)
t.check("iinfo -v %s shows gardner:preset_file \"p.gardner\"" % PRESET,
        attrs.get("gardner:preset_file") == "p.gardner", r.out)
t.check("iinfo -v %s shows gardner:fx 1.5 and gardner:seed 3" % PRESET,
        attrs.get("gardner:fx") == "1.5" and attrs.get("gardner:seed") == "3",
        r.out)

# --------------------------------------------------------------------------
# 3. Preset errors
# --------------------------------------------------------------------------

ERRORS = [
    # (name, texts the message must hold)
    ("bad_syntax.gardner",
     ["bad_syntax.gardner:4", "this line has no equals sign",
      "key = value"]),
    ("bad_value.gardner",
     ["bad_value.gardner:3", "key 'gain'", "'1.5'", "out of range",
      "(0, 1)"]),
    ("bad_key.gardner",
     ["bad_key.gardner:2", "unknown key 'seeds'",
      "did you mean 'seed'? Expected one of"]),
    ("no_key.gardner", ["no_key.gardner:2", "key = value"]),
    ("x.gardner", ["cannot read preset file", "'x.gardner'",
                   "not a regular file"]),
    # The REST form over a bad preset, and a bad REST value over a good
    # preset: names that are not files, so the message must reach stderr
    # as for any such name (gardner_input.cpp, report_dropped_error).
    ("bad_value.gardner?seed=1",
     ["bad_value.gardner:3", "key 'gain'", "'1.5'"]),
    ("x.gardner?seed=1", ["'x.gardner'", "not a regular file"]),
    ("p.gardner?fx=-1", ["key 'fx'", "'-1'", "> 0"]),
]
readable_when_0000 = os.access(t.path("ro.gardner"), os.R_OK)
if readable_when_0000:
    print("NOTE: running as uid %d, chmod 000 does not stop reads; the "
          "unreadable-preset case uses the directory x.gardner only"
          % os.geteuid())
else:
    ERRORS.append(("ro.gardner", ["cannot read preset file",
                                  "'ro.gardner'"]))

runs = [[e2e.OIIOTOOL, name, "-d", "float", "-o", t.path("err%d.exr" % k)]
        for k, (name, _) in enumerate(ERRORS)]
results = e2e.run_many(runs, cwd=t.dir)
for k, ((name, texts), r) in enumerate(zip(ERRORS, results)):
    ph.check_failure(t, "oiiotool %s" % name, r, texts,
                     t.path("err%d.exr" % k))

# The same names through the bindings (one child process): open() fails
# and geterror() carries the same message.
verdicts, r = ph.open_in_child([name for name, _ in ERRORS], cwd=t.dir)
t.check("bindings child process ran", r.rc == 0, r)
for name, texts in ERRORS:
    ph.check_binding_failure(t, name, verdicts.get(name), texts)

# The good presets still open after all that.
verdicts, r = ph.open_in_child([PRESET, OVERRIDE], cwd=t.dir)
for name in (PRESET, OVERRIDE):
    t.check("control: bindings open %s" % name,
            verdicts.get(name, (False, ""))[0], r)

# --------------------------------------------------------------------------
# 4. Names at the edges of the forms: every name the plug-in accepts opens
#    to a valid image, every other one is refused with a message
# --------------------------------------------------------------------------

# The bare `gardner` is OpenImageIO's format name: ImageInput::create()
# hands the reader over without asking it, and oiiotool then read it as a
# procedural image and crashed (SIGSEGV, rc 134); iinfo showed a 0x0 image
# and exited 0.  It is the default texture, as `gardner:` is.
DEFAULT_NAMES = ["gardner", "gardner:", "gardner::"]
args = []
for k, name in enumerate(DEFAULT_NAMES):
    args += [name, "-o", t.path("default%d.exr" % k)]
r = e2e.oiiotool(*args, cwd=t.dir)
t.check("oiiotool reads %s and exits 0" % DEFAULT_NAMES, r.rc == 0, r)
default = None
for k, name in enumerate(DEFAULT_NAMES):
    img = None
    if os.path.isfile(t.path("default%d.exr" % k)):
        img = t.guard("read default%d.exr" % k, e2e.read_image,
                      t.path("default%d.exr" % k))
    t.check("oiiotool %s -o: a 1024x1024 T, TR image" % name,
            img is not None and img.pixels.shape == (1024, 1024, 2)
            and img.channels == ["T", "TR"],
            None if img is None else (img.pixels.shape, img.channels))
    if img is None:
        continue
    if default is None:
        default = img.pixels
    else:
        ph.check_bits(t, "oiiotool %s equals %s" % (name, DEFAULT_NAMES[0]),
                      img.pixels, default)
t.check("control: the default texture is not uniform",
        default is not None and float(default[..., 0].std()) > 0.05)
for name in ("gardner", "gardner:"):
    r = e2e.oiiotool(name, "--printinfo", cwd=t.dir)
    t.check("oiiotool %s --printinfo exits 0 with '1024 x 1024, 2 channel'"
            % name, r.rc == 0 and "1024 x 1024, 2 channel" in r.out, r)
    r = e2e.iinfo("-v", name, cwd=t.dir)
    t.check("iinfo -v %s exits 0 with '1024 x 1024, 2 channel' and "
            "gardner:res \"1024x1024\"" % name,
            r.rc == 0 and "1024 x 1024, 2 channel" in r.out
            and e2e.iinfo_attributes(r.out).get("gardner:res") == "1024x1024",
            r)
bare = t.guard("bindings read gardner", ph.read_level, "gardner")
ph.check_bits(t, "bindings: gardner equals oiiotool's gardner", bare, default)

# A `.gardner` name, with `?` or without, names a preset file: when there
# is none, that is an error naming the path tried, not the default texture
# (it was, for a name with `?`: `cumulus.gardner?seed=4` read the preset
# file in tools/presets/ and the default texture anywhere else).
write("dup_file.gardner", "res = 32x16\nseed = 3\nseed = 4\n")
with open(t.path("bom.gardner"), "wb") as f:
    f.write(b"\xef\xbb\xbfres = 48x16\nseed = 3\n")  # UTF-8 BOM first
MISSING = [
    ("cumulus.gardner", ["cannot read preset file", "'cumulus.gardner'",
                         "no such file"]),
    (".gardner", ["cannot read preset file", "'.gardner'", "no such file"]),
    ("cumulus.gardner?seed=4",
     ["cannot read preset file 'cumulus.gardner' (%s)"
      % t.path("cumulus.gardner"), "no such file", "gardner:key=value"]),
    ("label.gardner?", ["'label.gardner' (%s)" % t.path("label.gardner"),
                        "no such file"]),
    (".gardner?", ["'.gardner'", "no such file"]),
    (t.path("nodir", "a.gardner"), ["cannot read preset file",
                                    "nodir/a.gardner'", "no such file"]),
    # The same key twice in one place is refused, as scene files refuse
    # it, naming the key and both values (the last one used to win).
    ("gardner:res=32x16:seed=3:seed=4",
     ["key 'seed' is given twice", "'3' and '4'", "once in a name"]),
    ("e.gardner?seed=3&res=32x16&seed=4",
     ["key 'seed' is given twice", "'3' and '4'", "once in a name"]),
    ("dup_file.gardner", ["dup_file.gardner:3: key 'seed' is given twice",
                          "once in a preset file"]),
    ("dup_file.gardner?fx=2", ["dup_file.gardner:3: key 'seed'"]),
]
runs = [[e2e.OIIOTOOL, name, "-o", t.path("missing%d.exr" % k)]
        for k, (name, _) in enumerate(MISSING)]
for (name, texts), r, k in zip(MISSING, e2e.run_many(runs, cwd=t.dir),
                               range(len(MISSING))):
    ph.check_failure(t, "oiiotool %s" % name, r, texts,
                     t.path("missing%d.exr" % k))
verdicts, r = ph.open_in_child([name for name, _ in MISSING], cwd=t.dir)
for name, texts in MISSING:
    ph.check_binding_failure(t, name, verdicts.get(name), texts, r.err)
r = e2e.iinfo("cumulus.gardner", cwd=t.dir)
t.check("iinfo cumulus.gardner (no such file) exits non-zero and names it",
        r.rc != 0 and "'cumulus.gardner'" in r.out + r.err, r)

# The issue's name where the file is: the same name reads it (the bindings'
# read against the `gardner:` name of its keys, iinfo shows the file).
os.mkdir(t.path("presets"))
with open(os.path.join(SOURCE, "tools", "presets", "cumulus.gardner")) as f:
    write(os.path.join("presets", "cumulus.gardner"), f.read())
r = e2e.iinfo("-v", "cumulus.gardner?seed=4", cwd=t.path("presets"))
a = e2e.iinfo_attributes(r.out)
t.check("iinfo -v cumulus.gardner?seed=4 where the file is: exit 0, "
        "gardner:preset_file cumulus.gardner, gardner:preset cumulus, "
        "gardner:seed 4",
        r.rc == 0 and a.get("gardner:preset_file") == "cumulus.gardner"
        and a.get("gardner:preset") == "cumulus"
        and a.get("gardner:seed") == "4", r)
r = e2e.iinfo("-v", "cumulus.gardner?seed=4", cwd=t.dir)
t.check("iinfo -v cumulus.gardner?seed=4 where no file is: exit non-zero, "
        "naming the path tried",
        r.rc != 0 and "'cumulus.gardner' (%s)" % t.path("cumulus.gardner")
        in r.out + r.err, r)

# A REST key over the preset file's same key overrides it: not a duplicate.
over = t.guard("bindings read p.gardner?seed=5",
               ph.read_level, "p.gardner?seed=5")
want = t.guard("bindings read gardner:res=96x64:seed=5",
               ph.read_level, "gardner:res=96x64:seed=5")
ph.check_bits(t, "p.gardner?seed=5 (seed = 3 in the file) equals "
              "gardner:res=96x64:seed=5", over, want)
# A preset file may start with a UTF-8 byte-order mark (it read as the key
# '\ufeffres').
bom = t.guard("bindings read bom.gardner", ph.read_level, "bom.gardner")
plain = t.guard("bindings read gardner:res=48x16:seed=3", ph.read_level,
                "gardner:res=48x16:seed=3")
ph.check_bits(t, "bom.gardner (BOM, res = 48x16, seed = 3) equals "
              "gardner:res=48x16:seed=3", bom, plain)

os.chmod(t.path("ro.gardner"), 0o644)
os.chdir(START_DIR)
t.finish()
