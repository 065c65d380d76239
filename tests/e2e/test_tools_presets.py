# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: the example preset files in tools/presets/.

* every file there is small and opens through iinfo: exit 0, the size its
  `res` line gives, `gardner:preset_file` naming it, and the cloud type of
  its `preset` line in `gardner:preset`;
* its pixels read through the bindings equal those of the `gardner:` name
  made of the same lines (the file is no more than its keys);
* a file named after a cloud type (the types the plug-in lists for an
  unknown `preset`, presets.h's cloud_preset_names()) is that type: its
  `gardner:preset` is the type and every model key the file does not give
  itself resolves to the type's value, as `gardner:preset=TYPE` gives it;
* cumulus.gardner is the preset block of docs/plugin.md, and bakes into a
  texture the way the docs say, `oiiotool tools/presets/cumulus.gardner
  -otex FILE.tx`: a tiled, MIP-mapped file whose level 0 holds the
  plug-in's pixels.
"""

import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402

import numpy as np  # noqa: E402

t = e2e.Test("tools_presets")
SOURCE = os.environ.get("GARDNER_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
PRESETS = os.path.join(SOURCE, "tools", "presets")


def keys_of(path):
    """The file's `key = value` lines, read here (not by the plug-in)."""
    keys = []
    with open(path, encoding="utf-8-sig") as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                k, v = line.split("=", 1)
                keys.append((k.strip(), v.strip()))
    return keys


files = sorted(f for f in os.listdir(PRESETS))
t.check("tools/presets/ holds cumulus, stratocumulus and cirrus",
        {"cumulus.gardner", "stratocumulus.gardner",
         "cirrus.gardner"} <= set(files), files)
t.check("every file in tools/presets/ is a .gardner preset file",
        all(f.endswith(".gardner") for f in files), files)

for f in files:
    path = os.path.join(PRESETS, f)
    t.check("%s is small (< 1 KB)" % f, os.path.getsize(path) < 1024,
            os.path.getsize(path))
    keys = dict(keys_of(path))
    t.check("%s gives each key once" % f,
            len(keys) == len(keys_of(path)), keys_of(path))
    r = e2e.iinfo("-v", path)
    a = e2e.iinfo_attributes(r.out)
    t.check("iinfo -v %s exits 0" % f, r.rc == 0, r)
    w, h = keys.get("res", "1024x1024").split("x")
    t.check("iinfo %s: %s x %s" % (f, w, h),
            re.search(r"\b%s x +%s, " % (w, h), r.out) is not None, r.out)
    t.check("iinfo %s: gardner:preset_file names it" % f,
            a.get("gardner:preset_file") == path,
            a.get("gardner:preset_file"))
    t.check("iinfo %s: gardner:preset is %r" % (f, keys.get("preset",
                                                            "none")),
            a.get("gardner:preset") == keys.get("preset", "none"),
            a.get("gardner:preset"))
    t.check("iinfo %s: no 'gardner: ' message" % f,
            not ph.gardner_messages(r.err), r.err)
    # The same keys as a name, `preset` first as the file is read.
    pairs = sorted(keys.items(), key=lambda kv: kv[0] != "preset")
    name = "gardner:" + ":".join("%s=%s" % kv for kv in pairs)
    if "mip" in keys:
        continue  # compared below for cumulus, by level 0
    ph.check_bits(t, "%s and %s give bit-identical pixels" % (f, name),
                  t.guard("read " + f, ph.read_level, path),
                  t.guard("read " + name, ph.read_level, name))

# A file named after a cloud type is that type.  The types, as the plug-in
# lists them when refusing one it does not know.
r = e2e.iinfo("-v", "gardner:preset=?")
m = re.search(r"expected one of (.*), or 'none'", r.err + r.out)
types = m.group(1).split(", ") if m else []
t.check("the plug-in lists the cloud types (%s)" % ", ".join(types),
        "cumulus" in types and "cirrus" in types, r)
IMAGE_KEYS = {"res", "window", "view", "camera_height", "heading", "pitch",
              "roll", "fov", "altitude", "channels", "type", "tile", "mip",
              "tileable", "sun", "sun_color"}
for f in files:
    kind = f[:-len(".gardner")]
    if kind not in types:
        continue
    path = os.path.join(PRESETS, f)
    own = dict(keys_of(path))
    got = e2e.iinfo_attributes(e2e.iinfo("-v", path).out)
    want = e2e.iinfo_attributes(e2e.iinfo("-v", "gardner:preset=" + kind).out)
    t.check("%s is the %s cloud type (gardner:preset)" % (f, kind),
            got.get("gardner:preset") == kind, got.get("gardner:preset"))
    model = [k[len("gardner:"):] for k in want
             if re.fullmatch(r"gardner:\w+", k) and k[len("gardner:"):] not in
             IMAGE_KEYS | {"preset", "preset_file", "resolved_t1"}]
    differ = [(k, got.get("gardner:" + k), want["gardner:" + k])
              for k in model if k not in own
              and got.get("gardner:" + k) != want["gardner:" + k]]
    t.check("%s: the %d model keys it does not give are the %s type's"
            % (f, len([k for k in model if k not in own]), kind),
            len(model) > 20 and not differ, differ)

# docs/plugin.md shows cumulus.gardner as it is.
with open(os.path.join(SOURCE, "docs", "plugin.md"), encoding="utf-8") as f:
    doc = f.read()
block = re.search(r"`tools/presets/cumulus.gardner`[^\n]*\n+```text\n(.*?)```",
                  doc, re.S)
with open(os.path.join(PRESETS, "cumulus.gardner"), encoding="utf-8") as f:
    text = f.read()
t.check("docs/plugin.md's preset block is tools/presets/cumulus.gardner",
        block is not None and block.group(1) == text,
        block and block.group(1))

# Baking: oiiotool NAME -otex FILE (maketx refuses generated names).
cumulus = os.path.join(PRESETS, "cumulus.gardner")
tx = t.path("cumulus.tx")
r = e2e.oiiotool(cumulus, "-otex", tx)
t.check("oiiotool tools/presets/cumulus.gardner -otex cumulus.tx exits 0",
        r.rc == 0 and os.path.isfile(tx), r)
if os.path.isfile(tx):
    info = t.guard("describe cumulus.tx", ph.describe, tx)
    t.check("cumulus.tx is 2048x1024, tiled, with 12 MIP levels",
            info is not None and (info["width"], info["height"]) == (2048, 1024)
            and info["tile_width"] > 0 and info["levels"] == 12,
            info and (info["width"], info["height"], info["tile_width"],
                      info["levels"]))
    baked = t.guard("read cumulus.tx level 0", ph.read_level, tx)
    plugin = t.guard("read cumulus.gardner level 0", ph.read_level, cumulus)
    if baked is not None and plugin is not None:
        ph.check_bits(t, "cumulus.tx level 0 holds the plug-in's T, TR",
                      baked.astype(np.float32), plugin.astype(np.float32))
        t.check("control: cumulus has cloud and sky (T spans > 0.5)",
                float(np.ptp(plugin[..., 0])) > 0.5)

t.finish()
