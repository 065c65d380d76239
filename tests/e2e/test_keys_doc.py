# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""docs/keys.md is the key table as gardner-keys-doc (tests/keys_doc)
prints it, so the page of every key cannot drift from what the readers
accept.

* the page equals the generator's output, line for line; on a difference
  the test prints the first differing lines and the command that
  regenerates the page;
* the generator's rows say what the readers do: a few keys' type,
  default, range and accepted text, and the plug-in's and the scene
  reader's refusals of bad values name the accepted text the page gives.
"""

import difflib
import json
import os
import subprocess

import gardner_e2e as e2e

t = e2e.Test("test_keys_doc")
BUILD_DIR = os.environ.get("GARDNER_BUILD_DIR",
                           os.path.join(e2e.SOURCE_DIR, "build"))
GEN = os.path.join(BUILD_DIR, "tests", "keys_doc", "gardner-keys-doc")
PAGE = os.path.join(e2e.SOURCE_DIR, "docs", "keys.md")
REGENERATE = "%s > %s" % (os.path.relpath(GEN, e2e.SOURCE_DIR),
                          os.path.relpath(PAGE, e2e.SOURCE_DIR))

r = subprocess.run([GEN], capture_output=True, text=True)
t.check("gardner-keys-doc runs", r.returncode == 0, r.stderr)
generated = r.stdout
page = open(PAGE, encoding="utf-8").read() if os.path.isfile(PAGE) else ""
diff = list(difflib.unified_diff(page.splitlines(), generated.splitlines(),
                                 "docs/keys.md", "gardner-keys-doc", n=1,
                                 lineterm=""))
t.check("docs/keys.md is the generator's output", page == generated,
        "\n".join(diff[:40]) + "\nregenerate it, from the source tree's "
        "root, with\n    " + REGENERATE)


def row(section, key):
    """The cells of `key`'s row in `section`'s table of the output."""
    at = generated.find("\n## `%s`\n" % section)
    if at < 0:
        return None
    for line in generated[at + 1:].split("\n## ")[0].splitlines():
        if line.startswith("| `%s` |" % key):
            return [c.strip() for c in line.strip("|").split(" | ")]
    return None


# key: type, default, range, accepted (as the readers' messages say it).
for section, key, want in (
        ("view", "pitch", ["`pitch`", "number", "15", "[-90, 90]",
                           "a number of degrees in [-90, 90]"]),
        ("model", "gain", ["`gain`", "number", "0.707", "(0, 1)",
                           "a number in (0, 1)"]),
        ("model", "terms", ["`terms`", "integer", "6", "1..16",
                            "an integer from 1 to 16, or 'auto'"]),
        ("camera", "vfov", ["`vfov`", "number", "50", "(0, 180)",
                            "a number of degrees in (0, 180)"]),
        ("model", "aa", ["`aa`", "word", "box", "none, truncate, fade, box",
                         "one of none, truncate, fade, box"]),
        ("camera", "orthographic", ["`orthographic`", "boolean", "false",
                                    "—", "true or false"]),
        ("sun", "direction", ["`direction`", "3 numbers", "—", "—",
                              "three numbers [x, y, z]"])):
    cells = row(section, key)
    t.check("section %s, key %s: %s" % (section, key, " | ".join(want)),
            cells is not None and cells[:5] == want, cells)

# The readers' messages say what the page says is accepted: the plug-in's
# for an out-of-range pitch, the scene reader's for a number where a
# boolean goes and a word where three numbers go.
r = e2e.iinfo("gardner:view=sky:pitch=95")
t.check("the plug-in refuses pitch=95 with the page's accepted text",
        r.rc != 0 and "expected a number of degrees in [-90, 90]"
        in r.out + r.err, r)
COMPOSITE = os.path.join(BUILD_DIR, "tools", "gardner-composite",
                         "gardner-composite")
scene = json.loads(e2e.run([COMPOSITE, "--print-default-scene"]).out)
orthographic = json.loads(json.dumps(scene))
orthographic["camera"]["orthographic"] = 1
direction = dict(scene, sun={"direction": "x"})  # alone: not with azimuth
for what, bad, words in (
        ("camera.orthographic = 1", orthographic,
         "camera.orthographic: expected true or false"),
        ('sun.direction = "x"', direction,
         "sun.direction: expected three numbers [x, y, z]")):
    f = t.path("bad.json")
    with open(f, "w") as out:
        json.dump(bad, out)
    r = e2e.run([COMPOSITE, f, "-o", t.path("x.exr")])
    t.check("the scene reader refuses %s with the page's accepted text"
            % what, r.rc != 0 and words in r.err, r)
t.finish()
