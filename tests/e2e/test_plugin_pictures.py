# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: pictures from the plug-in through OpenImageIO's own writers.

docs/plugin.md's table of picture channels ("Pictures") is read here, and
each of its rows is written by oiiotool to each format it names; the file
is read back (its stored values: unassociated alpha as stored) and checked
against the plug-in's T and TR read directly:

* `channels=T,A` to PNG and TIFF: grey T as it is (not T / A: the image
  says its alpha is unassociated, oiio:UnassociatedAlpha) and alpha
  A = 1 - TR, opaque where the clouds are thickest, transparent in clear
  sky (the default T,TR gives the reverse in a PNG: test_plugin_metadata);
* `channels=T` to JPEG (no alpha) and PNG: grey T;
* the README's first command that writes a picture names one of the
  table's channel sets.
"""

import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402

import numpy as np  # noqa: E402

oiio = e2e.oiio
t = e2e.Test("plugin_pictures")
SOURCE = e2e.SOURCE_DIR

with open(os.path.join(SOURCE, "docs", "plugin.md"), encoding="utf-8") as f:
    plugin_md = f.read()
section = plugin_md.split("**Pictures.**", 1)[-1].split("\n\n## ", 1)[0]
rows = re.findall(r"^\| ([A-Z][A-Z, ]*?) \| `channels=([A-Za-z,]+)` \|",
                  section, re.M)
t.check("docs/plugin.md's picture table has rows", len(rows) >= 2, rows)

# What each channel set must store, from the plug-in's T and TR.
EXPECTED = {
    "T,A": lambda T, TR: [T, 1 - TR],
    "T": lambda T, TR: [T],
}
# Largest |stored - expected|: half a step of 8 bits; JPEG's loss (its DCT
# on a smooth texture, measured 0.01 at 64x32); TIFF keeps float exactly.
TOLERANCE = {"png": 0.5 / 255 + 1e-6, "tif": 0.0, "jpg": 0.03}
EXTENSION = {"PNG": "png", "TIFF": "tif", "JPEG": "jpg"}

NAME = "gardner:res=64x32:seed=3:window=0,0,4,2"
direct = t.guard("read %s" % NAME, ph.read_level, NAME)
T, TR = (direct[..., 0], direct[..., 1]) if direct is not None else (0, 0)
t.check("control: the texture has clear sky and thick cloud (TR spans "
        "0 .. 1)", direct is not None and float(TR.min()) < 0.01
        and float(TR.max()) > 0.99)
cfg = oiio.ImageSpec()
cfg.attribute("oiio:UnassociatedAlpha", 1)  # the values as stored

for formats, channels in rows:
    if not t.check("channels=%s: the test knows what it stores" % channels,
                   channels in EXPECTED):
        continue
    for fmt in [f.strip() for f in formats.split(",")]:
        ext = EXTENSION.get(fmt)
        if not t.check("%s: a format the test writes" % fmt, ext):
            continue
        out = t.path("%s_%s.%s" % (channels.replace(",", ""), fmt, ext))
        name = NAME + ":channels=" + channels
        r = e2e.oiiotool(name, "-o", out)
        label = "oiiotool %s -o %s" % (name, os.path.basename(out))
        if not t.check("%s exits 0" % label, r.rc == 0 and os.path.isfile(out),
                       r):
            continue
        inp = oiio.ImageInput.open(out, cfg)
        if not t.check("%s opens" % out, inp is not None, oiio.geterror()):
            continue
        stored = inp.read_image(oiio.FLOAT)
        spec = inp.spec()
        inp.close()
        want = EXPECTED[channels](T, TR)
        t.check("%s: %d channel(s), alpha channel %s"
                % (label, len(want), "1" if len(want) == 2 else "none"),
                spec.nchannels == len(want)
                and spec.alpha_channel == (1 if len(want) == 2 else -1),
                (list(spec.channelnames), spec.alpha_channel))
        if direct is None or spec.nchannels != len(want):
            continue
        t.check_close("%s: its grey is T, as it is" % label,
                      stored[..., 0], want[0], TOLERANCE[ext])
        if len(want) == 2:
            t.check("%s: the file says its alpha is unassociated" % label,
                    spec.get_int_attribute("oiio:UnassociatedAlpha") == 1)
            t.check_close("%s: its alpha is A = 1 - TR" % label,
                          stored[..., 1], want[1], TOLERANCE[ext])
            thick, clear = np.unravel_index(np.argmin(TR), TR.shape), \
                np.unravel_index(np.argmax(TR), TR.shape)
            t.check("%s: opaque where the cloud is thickest, transparent "
                    "in clear sky" % label,
                    stored[thick][1] > 0.99 and stored[clear][1] < 0.01,
                    (stored[thick], stored[clear]))

# The README's first picture is one of the table's.
with open(os.path.join(SOURCE, "README.md"), encoding="utf-8") as f:
    readme = f.read()
first = re.search(r'oiiotool "(gardner:[^"]*)"[^\n]*-o \S+\.(png|jpg|tif)\b',
                  readme)
t.check("the README's first oiiotool picture of a gardner: name uses a "
        "channel set of the table (%s)"
        % (first.group(1) if first else None),
        first is not None and any("channels=" + c in first.group(1)
                                  for _, c in rows + [("", "rgba")]))

t.finish()
