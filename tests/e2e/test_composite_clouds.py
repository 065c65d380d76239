# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: cloud types, clusters and fields in gardner-composite scenes.

* `"preset": "cirrus"` on a layer renders exactly as the same layer with
  the preset's resolved keys (read back from the EXR's
  composite:layer:<name>) spelled out, at the preset's altitude; a key
  given on the layer overrides the preset's;
* every preset renders as a scene layer (sheets as planes, heaped types as
  clusters, by default);
* a `cluster` layer is deterministic per seed (bit-identical renders; a
  different `shape_seed` gives another cloud) and has the preset's count;
* a `field` layer scatters clusters (several clusters' ellipsoids), and
  `-v` prints its count, as generated (the EXR's count) and as estimated
  from its keys (within a factor of 2);
* errors name the JSON path: an unknown preset (listing the types), a
  cluster without a position, a field's cover outside (0, 1), a field
  estimated to hold more than 100000 ellipsoids (a region in kilometres
  typed as metres; sizes [4, 1200] for [400, 1200]).
"""

import copy
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_clouds")

W, H = 80, 45
CAMERA = {"position": [0, 0, 2], "heading": 0, "pitch": 14, "vfov": 60,
          "resolution": [W, H]}
PRESETS = ["cirrus", "cirrostratus", "altostratus", "stratus",
           "stratocumulus", "cumulus", "cumulonimbus"]


def scene(*layers, camera=CAMERA):
    return {"camera": camera, "sun": {"azimuth": 200, "elevation": 35},
            "layers": list(layers)}


def layer_keys(img, name):
    """composite:layer:<name> as (type words, {key: value text})."""
    text = img.spec["attribs"].get("composite:layer:" + name, "")
    words = dict(w.split("=", 1) for w in text.split() if "=" in w)
    return words


def json_value(key, text):
    """A model value's text as the JSON a scene gives it."""
    if text in ("auto", "unset") or key in ("aa", "aa_phase", "aa_ramp"):
        return text
    if "," in text:
        return [float(v) for v in text.split(",")]
    return float(text) if key != "seed" else int(text)


# 1. A preset equals its keys spelled out; a layer key overrides.
r, a = ce.render(t, scene({"name": "ci", "preset": "cirrus"}), "ci.exr",
                 "--type", "float")
t.check("a cirrus preset layer renders", r.rc == 0, r)
if a is not None:
    words = layer_keys(a, "ci")
    t.check("its metadata says preset=cirrus type=plane",
            words.get("preset") == "cirrus" and words.get("type") == "plane",
            words)
    spelled = {"name": "ci", "type": "plane",
               "altitude": float(words["altitude"])}
    for k, v in words.items():
        if k in ("preset", "type", "altitude") or v == "unset":
            continue
        spelled[k] = json_value(k, v)
    r, b = ce.render(t, scene(spelled), "spelled.exr", "--type", "float")
    t.check("the spelled-out layer renders", r.rc == 0, r)
    if b is not None:
        t.check("the preset layer equals its keys spelled out, bit for bit",
                np.array_equal(ce.rgba(a), ce.rgba(b)))
    t.check("cirrus sits at its altitude (5-13 km)",
            5000 <= float(words["altitude"]) <= 13000, words)

r, c = ce.render(t, scene({"name": "ci", "preset": "cirrus", "seed": 99,
                           "altitude": 9000}), "ci99.exr")
if c is not None:
    words = layer_keys(c, "ci")
    t.check("layer keys override the preset's (seed=99, altitude=9000)",
            words.get("seed") == "99" and words.get("altitude") == "9000",
            words)

# 2. Every preset renders as a layer of its own form.
for p in PRESETS:
    lay = {"name": p, "preset": p}
    if p in ("cumulus", "cumulonimbus"):
        lay["position"] = [0, 9000 if p == "cumulus" else 30000]
    r, img = ce.render(t, scene(lay), "%s.exr" % p)
    ok = r.rc == 0 and img is not None
    t.check("preset %s renders" % p, ok, r)
    if ok:
        words = layer_keys(img, p)
        form = "cluster" if "position" in lay else "plane"
        alpha = float(np.mean(ce.rgba(img)[..., 3]))
        t.check("preset %s is a %s layer and covers some of the view "
                "(mean alpha %.3f)" % (p, form, alpha),
                words.get("type") == form and alpha > 0.002, words)

# 3. Clusters: deterministic per seed.
cu = {"name": "cu", "preset": "cumulus", "position": [0, 7000], "seed": 5}
r1, a = ce.render(t, scene(cu), "cu1.exr", "--type", "float")
r2, b = ce.render(t, scene(cu), "cu2.exr", "--type", "float")
other = dict(cu, shape_seed=6)
r3, c = ce.render(t, scene(other), "cu3.exr", "--type", "float")
if a is not None and b is not None and c is not None:
    t.check("a cluster renders bit-identically twice",
            np.array_equal(a.pixels, b.pixels))
    t.check("another shape_seed gives another cloud",
            not np.array_equal(ce.rgba(a), ce.rgba(c)))
    words = layer_keys(a, "cu")
    t.check("the cluster has the cumulus preset's type and a count",
            words.get("type") == "cluster" and int(words.get("count", 0)) > 3,
            words)

# 4. A field of clusters seen from the ground.
field = {"name": "cuf", "type": "field", "preset": "cumulus",
         "region": [-20000, 3000, 20000, 40000], "cover": 0.25, "seed": 3}
r, f = ce.render(t, scene(field), "field.exr", "-v")
t.check("a cumulus field renders", r.rc == 0, r)
if f is not None:
    words = layer_keys(f, "cuf")
    count = int(words.get("count", 0))
    t.check("the field holds many ellipsoids (several clusters)",
            words.get("type") == "field" and count > 40, words)
    m = re.search(r'layers\[0\] \(field "cuf"\): about (\d+) ellipsoids '
                  r'estimated, (\d+) generated', r.err)
    t.check("-v prints the field's ellipsoids, generated as many as the EXR "
            "holds (%d) and estimated within a factor of 2" % count,
            m is not None and int(m.group(2)) == count
            and count / 2 <= int(m.group(1)) <= count * 2, r.err)

# 5. Errors.
for lay, what, message in (
        ({"name": "x", "preset": "nimbus"}, "an unknown preset",
         "layers[0].preset: unknown cloud type \"nimbus\"; expected one of "
         + ", ".join(PRESETS)),
        ({"name": "x", "preset": "cumulus"}, "a cluster without a position",
         "layers[0]: missing key 'position'"),
        (dict(field, cover=1.5), "a field cover of 1.5",
         "layers[0].cover: 1.5 is out of range; expected a fraction of the "
         "region in (0, 1)"),
        (dict(cu, count=0), "a cluster count of 0",
         "layers[0].count: 0 is out of range; expected an integer in "
         "[1, 4096]"),
        (dict(field, region=[-4e5, 1000, 4e5, 8e5], cover=0.6,
              sizes=[2900, 3000]), "a field of millions of ellipsoids",
         "layers[0]: the field would hold about "),
        (dict(field, region=[-2500, -2500, 2500, 2500], cover=0.3,
              sizes=[4, 1200]), "a field of sizes [4, 1200]",
         "ellipsoids (estimated from its region, cover, sizes and density), "
         "more than the limit of 100000 a layer may hold; shrink the region, "
         "lower the cover or the density, or raise the smaller of the "
         "sizes")):
    path = ce.write_scene(t, "bad.json", scene(lay))
    r = ce.composite(path, "-q", "-o", t.path("bad.exr"))
    t.check("%s: exit 1 and the message names the path" % what,
            r.rc == 1 and message in r.err, r)
    t.check("%s: no output" % what, not os.path.exists(t.path("bad.exr")))

t.finish()
