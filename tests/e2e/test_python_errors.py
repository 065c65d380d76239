# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: docs/python.md's table "Where the errors appear", cell by
cell.

The table is read here: its columns name the bad names (a preset file
`badp.gardner` whose line 2 is `gain = 1.5`, REST pairs over it, and a
`gardner:` name), its rows the calls, and each cell what the call's error
text is, in the legend's terms `M` (the plug-in's message, computed here
from the bad value, not read from the docs) and `G` (OpenImageIO's own,
as the legend quotes it).  Each cell is run in a fresh child process, so
that caches and the once-per-process stderr line start empty, and the call
must also fail as the row says (None, has_error, zeros).  A row whose call
this test does not know fails, so the table cannot grow a claim that is
not checked.
"""

import json
import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402

t = e2e.Test("python_errors")
with open(os.path.join(e2e.SOURCE_DIR, "docs", "python.md"),
          encoding="utf-8") as f:
    doc = f.read()
section = doc.split("## Where the errors appear", 1)[-1]

with open(t.path("badp.gardner"), "w") as f:
    f.write("res = 64x64\ngain = 1.5\n")
OUT_OF_RANGE = "key 'gain': '1.5' is out of range; expected a number in (0, 1)"
MESSAGE = {"badp.gardner": "gardner: badp.gardner:2: " + OUT_OF_RANGE,
           "gardner:gain=1.5": "gardner: " + OUT_OF_RANGE}
MESSAGE["badp.gardner?seed=3"] = MESSAGE["badp.gardner"]

legend = re.search(r"^- `G`: [^`]*`([^`]+)`", section, re.M)
t.check("the legend quotes G", legend is not None)
G = legend.group(1) if legend else "?"
lines = [ln for ln in section.splitlines() if ln.startswith("| ")]
header = [c.strip() for c in lines[0].strip("|").split("|")] if lines else []
names = [c.strip("`") for c in header[1:]]
t.check("the table's columns are the names %s" % list(MESSAGE),
        sorted(names) == sorted(MESSAGE), names)
rows = [[c.strip() for c in ln.strip().strip("|").split("|")]
        for ln in lines[1:]]

# The child: one call (a row of the table) on one name, in the test's folder.
CHILD = r"""
import json
import gardner_e2e as e2e
oiio = e2e.oiio
row, name = sys.argv[1], sys.argv[2]
opt = oiio.TextureOpt()


def lookup(ts):
    return list(ts.texture(name, opt, 0.5, 0.5, 0, 0, 0, 0, 2))


failed, text = None, None
if row == "ImageInput.open":
    inp = oiio.ImageInput.open(name)
    failed, text = inp is None, oiio.geterror()
elif row == "ImageBuf":
    buf = oiio.ImageBuf(name)
    failed, text = buf.has_error, buf.geterror()
elif row.startswith("ImageCache"):
    results = []
    for shared in (True, False):
        ic = oiio.ImageCache(shared=shared)
        p = ic.get_pixels(name, 0, 0, 0, 4, 0, 4, 0, 1, oiio.FLOAT)
        results.append((p is None, ic.geterror()))
    failed = all(r[0] for r in results)
    text = results[0][1] if results[0][1] == results[1][1] else results
elif row == "texture first":
    results = []
    for shared in (True, False):
        ts = oiio.TextureSystem(shared=shared)
        results.append((lookup(ts) == [0, 0], ts.geterror()))
    failed = all(r[0] for r in results)
    text = results[0][1] if results[0][1] == results[1][1] else results
elif row == "texture second":
    ts = oiio.TextureSystem(shared=True)
    lookup(ts)
    ts.geterror()
    failed, text = lookup(ts) == [0, 0], ts.geterror()
elif row.startswith("after ImageBuf"):
    oiio.ImageBuf(name).geterror()
    ts = oiio.TextureSystem(shared=row == "after ImageBuf shared")
    failed, text = lookup(ts) == [0, 0], ts.geterror()
elif row == "stderr":
    failed, text = oiio.ImageInput.open(name) is None, None
print("JSON " + json.dumps({"failed": failed, "text": text}))
"""

CALLS = {
    "`oiio.ImageInput.open(name)` returns `None`; `oiio.geterror()`":
        "ImageInput.open",
    "`buf = oiio.ImageBuf(name)`: `buf.has_error` is true; "
    "`buf.geterror()`": "ImageBuf",
    "`ic.get_pixels(name, ...)` returns `None`; `ic.geterror()`, shared "
    "ImageCache or not": "ImageCache",
    "`ts.texture(name, ...)` returns zeros; `ts.geterror()` after the first "
    "lookup, shared TextureSystem or not": "texture first",
    "`ts.geterror()` after a second lookup of the same name":
        "texture second",
    "`ts.geterror()` on the shared TextureSystem after "
    "`oiio.ImageBuf(name)`": "after ImageBuf shared",
    "`ts.geterror()` on an unshared TextureSystem after "
    "`oiio.ImageBuf(name)`": "after ImageBuf unshared",
    "stderr, once per process and message": "stderr",
}
t.check("the table has a row for every call the test knows, and no other",
        sorted(r[0] for r in rows) == sorted(CALLS),
        sorted(set(r[0] for r in rows) ^ set(CALLS)))

cells = []  # (call, name, the text the cell says)
for row in rows:
    call = CALLS.get(row[0])
    if call is None or len(row) != len(names) + 1:
        t.check("row %r: a known call with a cell per name" % row[0], False)
        continue
    for name, cell in zip(names, row[1:]):
        m = re.fullmatch(r"`([^`]*)`", cell)
        if not t.check("%s, %s: the cell is one quoted text" % (call, name),
                       m, cell):
            continue
        terms = {"M": MESSAGE[name], "G": G.replace("NAME", name),
                 "NAME": name}
        want = "" if m.group(1) == "''" else re.sub(
            r"\b(M|G|NAME)\b", lambda w: terms[w.group(1)], m.group(1))
        cells.append((call, name, want))

# A fresh process per cell, a few at a time (each spends its second
# loading OpenImageIO).
PRELUDE = "import sys\nsys.dont_write_bytecode = True\n" \
          "sys.path.insert(0, %r)\n" % ph.HERE
results = e2e.run_many([[ph.PYTHON, "-c", PRELUDE + CHILD, call, name]
                        for call, name, _ in cells], cwd=t.dir)
for (call, name, want), r in zip(cells, results):
    got = [json.loads(ln[5:]) for ln in r.out.splitlines()
           if ln.startswith("JSON ")]
    if not t.check("%s on %s: the child ran" % (call, name),
                   r.rc == 0 and got, r):
        continue
    got = got[0]
    t.check("%s on %s fails as the row says" % (call, name),
            got["failed"], got)
    if call == "stderr":
        text = "\n".join(ph.gardner_messages(r.err))
    else:
        text = got["text"]
    t.check("%s on %s: %r" % (call, name, want), text == want,
            "got %r" % (text,))

t.finish()
