# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: `shadow_density` (docs/look.md) against an analytic
two-ellipsoid case.  A sphere under a flat ellipsoid, the sun straight
overhead, seen by an orthographic camera along +Y: at each visible point P
of the sphere the sun ray P + t·(0,0,1) crosses the flat ellipsoid along
a chord of closed form, and eq. 8's diffuse term is darkened by
exp(-shadow_density × chord) (the ambient term stays).  The texture is held
at the constant T = 1/4 (one term at 1e6 cycles per unit, truncated) and
the ellipsoids are opaque, so eq. 8 is the only thing under test:

    I = (1 - a)·max(0, N·L)·exp(-σ·chord) + a.

Also: shadow_density 0 (and no key) is eq. 8 exactly; the flat ellipsoid's
own top, facing the sun, is unshadowed; the key is refused on a plane and
below 0.

`shadow_terms` (SPEC §6.1): with texmix t > 0 the texture term It = 1/4
is dimmed too under `all` (revision 2, the default),

    I = (1 - a)·exp(-σ·chord)·((1 - t)·max(0, N·L) + t/4) + a,

chord now the sphere's own too where N·L < 0, and left lit under `direct`
(revision 1),

    I = (1 - a)·((1 - t)·max(0, N·L)·exp(-σ·chord) + t/4) + a;

a value other than the two is refused in the key table's words.
"""

import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402
import gardner_spec as spec  # noqa: E402

t = e2e.Test("look_shadow")

W = H = 64
R = 100.0                              # the sphere, at the origin
TOP_C, TOP_R = (0.0, 0.0, 250.0), (400.0, 400.0, 80.0)
SIGMA, AMB = 0.01, 0.2


def scene(density, texmix=0.0, terms=None, sampling="surface"):
    layer = {
        "name": "cloud", "type": "ellipsoids",
        "terms": 1, "fx": 1e6, "fy": 1e6, "aa_ramp": "none",
        "t1": -2, "t2": -2, "d": 1, "ambient": AMB, "texmix": texmix,
        "specmix": 0,
        "ellipsoids": [{"center": [0, 0, 0], "radii": [R, R, R]},
                       {"center": list(TOP_C), "radii": list(TOP_R)}],
    }
    if density is not None:
        layer["shadow_density"] = density
    if terms is not None:
        layer["shadow_terms"] = terms
    if sampling is not None:
        layer["shadow_sampling"] = sampling
    return {
        "camera": {"position": [0, -1000, 125], "heading": 0, "pitch": 0,
                   "orthographic": True, "view_height": 500,
                   "resolution": [W, H]},
        "sun": {"direction": [0, 0, 1]},
        "background": {"color": [0, 0, 0, 0]},
        "layers": [layer],
    }


# Pixel centres in the view plane: x to the right, z up (model.md §8).
i = np.arange(W) + 0.5
j = np.arange(H) + 0.5
X = (i[None, :] / W - 0.5) * 500.0 + 0 * j[:, None]
Z = 125.0 + (0.5 - j[:, None] / H) * 500.0 + 0 * i[None, :]
r2 = X ** 2 + Z ** 2
on_sphere = r2 < (R * 0.98) ** 2      # away from the silhouette's edge
Y = -np.sqrt(np.maximum(0.0, R * R - r2))   # the near side
NdotL = np.maximum(0.0, Z / R)
# The chord of x = X, y = Y through the flat ellipsoid (semi-axes a, a, c):
# ((X² + Y²)/a² + (z - zc)²/c² <= 1) from z = max(Z, ...) upward.
q = 1 - (X ** 2 + Y ** 2) / TOP_R[0] ** 2
half = TOP_R[2] * np.sqrt(np.maximum(0.0, q))
lo = np.maximum(Z, TOP_C[2] - half)
chord = np.where(q > 0, np.maximum(0.0, TOP_C[2] + half - lo), 0.0)

for density, label in ((None, "no key"), (0, "0"), (SIGMA, str(SIGMA))):
    r, img = ce.render(t, scene(density), "s_%s.exr" % label.replace(" ", ""),
                       "--type", "float")
    t.check("renders with shadow_density %s" % label, r.rc == 0, r)
    if img is None:
        continue
    got = img.channel("cloud.R")
    sun = np.exp(-(density or 0) * chord)
    expected = (1 - AMB) * NdotL * sun + AMB
    t.check_close("shadow_density %s: the sphere's shading is eq. 8 with "
                  "the diffuse term times exp(-density x chord)" % label,
                  got[on_sphere], expected[on_sphere], 2e-5)
    if density:
        shadowed = on_sphere & (chord > 50)
        t.check("some of the sphere is deep in the shadow (%d pixels)"
                % shadowed.sum(), shadowed.sum() > 50)
        unlit = (1 - AMB) * NdotL + AMB
        t.check("the shadowed part is darker than without the key",
                got[shadowed].mean() < 0.8 * unlit[shadowed].mean())
        # The flat ellipsoid's top faces the sun with nothing above it.
        top = np.abs(X) < 200
        ztop = TOP_C[2] + TOP_R[2] * np.sqrt(np.maximum(
            0.0, 1 - X ** 2 / TOP_R[0] ** 2))
        rows = (Z > TOP_C[2] + 5) & (Z < ztop - 5) & top
        t.check("the flat ellipsoid's upper half is not darkened (its sun "
                "rays leave the cluster)",
                np.all(got[rows] > AMB + 1e-3) and rows.sum() > 10)

# Under `all` the texture term is dimmed where N·L < 0 as well, and there the
# sun ray first crosses the sphere itself, a chord 2|Z| long (the flat
# ellipsoid's starts above the sphere's top, so the two add).
TEX, IT = 0.4, 0.25
sun = np.exp(-SIGMA * (chord + np.maximum(0.0, -2 * Z)))
for terms in (None, "all", "direct"):
    label = terms or "no key"
    expected = spec.shade(NdotL, 0, IT, AMB, TEX, 0, sun, terms or "all")
    r, img = ce.render(t, scene(SIGMA, TEX, terms),
                       "terms_%s.exr" % label.replace(" ", ""), "--type",
                       "float")
    t.check("renders with shadow_terms %s" % label, r.rc == 0, r)
    if img is None:
        continue
    got = img.channel("cloud.R")
    t.check_close("shadow_terms %s: texmix %g, the sphere's shading is SPEC "
                  "6.1's formula" % (label, TEX),
                  got[on_sphere], expected[on_sphere], 2e-5)
    deep = on_sphere & (chord > 50)
    other = spec.shade(NdotL, 0, IT, AMB, TEX, 0, sun,
                       "all" if terms == "direct" else "direct")
    t.check("shadow_terms %s: the two revisions differ in the shadow (by "
            "%.3f)" % (label, np.abs(other - expected)[deep].min()),
            np.abs(other - expected)[deep].min() > 1e-2)

for value, reason in (("texture", '"texture" is not a choice'),
                      (1, "1 is not a word")):
    r, _ = ce.render(t, scene(SIGMA, TEX, value), "bad_terms.exr")
    t.check("shadow_terms %r is refused, naming the key and the choices"
            % value,
            r.rc != 0 and "layers[0].shadow_terms: %s; expected one of all, "
            "direct" % reason in r.err, r)
plane = scene(None)
plane["layers"][0] = {"name": "p", "type": "plane", "altitude": 900,
                      "shadow_terms": "direct"}
r, _ = ce.render(t, plane, "plane_terms.exr")
t.check("shadow_terms on a plane is refused",
        r.rc != 0 and "layers[0].shadow_terms" in r.err
        and "only ellipsoids" in r.err, r)

# shadow_sampling = depth (beyond the SPEC, the default scene's; model.md
# §10.9): the neighbours' path is averaged over the depth behind the
# surface.  A point of the sphere whose sun ray misses the flat ellipsoid
# still has depths behind it whose rays cross it, so it is darker than at
# the surface, never lighter.
r, img = ce.render(t, scene(SIGMA, TEX, None, "depth"), "depth.exr",
                   "--type", "float")
t.check("renders with shadow_sampling depth", r.rc == 0, r)
if img is not None:
    got = img.channel("cloud.R")
    at_surface = spec.shade(NdotL, 0, IT, AMB, TEX, 0, sun)
    t.check("shadow_sampling depth: no point lighter than at the surface",
            np.all(got[on_sphere] <= at_surface[on_sphere] + 2e-5))
    t.check("shadow_sampling depth: the depths behind the surface are "
            "shadowed more (by %.4f at most)"
            % (at_surface - got)[on_sphere].max(),
            np.any(got[on_sphere] < at_surface[on_sphere] - 1e-3))
# Without the key a layer is the SPEC's (§6.1: the path from the sample).
r1, plain = ce.render(t, scene(SIGMA, TEX, None, None), "no_key.exr",
                      "--type", "float")
r2, surface = ce.render(t, scene(SIGMA, TEX, None, "surface"), "surface.exr",
                        "--type", "float")
if plain is not None and surface is not None:
    t.check("no shadow_sampling key is shadow_sampling surface, bit for bit",
            np.array_equal(plain.channel("cloud.R"),
                           surface.channel("cloud.R")))
for value in ("volume", 2):
    r, _ = ce.render(t, scene(SIGMA, TEX, None, value), "bad_sampling.exr")
    t.check("shadow_sampling %r is refused, naming the key and the choices"
            % value, r.rc != 0 and "layers[0].shadow_sampling: " in r.err
            and "expected one of surface, depth" in r.err, r)

# The default scene's vertical edge (docs/look.md): at 640x360, rows
# 174-191, the sun ray from the surface starts to clip a neighbour between
# columns 297 and 298, and its path grows as the square root of the
# distance from the tangent, so at the surface the shadow steps in one
# pixel.  At depth it is 16 steps of 1/16 its height.
def edge_step(sampling):
    sc = json.loads(ce.composite("--print-default-scene").out)
    for layer in sc["layers"]:
        if layer["type"] == "ellipsoids":
            layer["shadow_sampling"] = sampling
            # look.md's measurement, under revision 2's antialiasing keys
            # (model.md §5.6): the step is the shadow's, and revision 3's
            # sidebands cost this 640x360 cumulus several times as much.
            layer.update({"aa_phase": "filter", "aa_ramp": "widen"})
    sc["camera"]["resolution"] = [640, 360]
    sc["layers"] = [l for l in sc["layers"] if l["type"] == "ellipsoids"]
    sc["background"] = {"color": [0, 0, 0, 0]}
    sc.pop("haze", None)
    r, img = ce.render(t, sc, "edge_%s.exr" % sampling, "--type", "float")
    t.check("renders the default scene's cumulus, %s" % sampling, r.rc == 0, r)
    if img is None:
        return None
    R = img.channel("R")[174:192]
    steps = np.abs(np.diff(R, axis=1)).mean(axis=0)
    return steps[297], float(np.median(steps[277:318]))


for sampling, edge in (("surface", True), ("depth", False)):
    got = edge_step(sampling)
    if got is None:
        continue
    step, typical = got
    t.check("shadow_sampling %s: the default scene's cumulus %s at "
            "columns 297|298 (%.4f against a median %.4f nearby)"
            % (sampling, "steps" if edge else "does not step", step, typical),
            (step > 4 * typical) if edge else (step < 2 * typical))

# A heaped preset shadows unless the layer says otherwise (model.md §10.2).
def preset_cluster(**keys):
    layer = {"name": "c", "preset": "cumulus", "position": [0, 6000]}
    layer.update(keys)
    return {"camera": {"position": [0, 0, 1200], "look_at": [0, 6000, 1900],
                       "vfov": 30, "resolution": [64, 36]},
            "sun": {"azimuth": 90, "elevation": 20},
            "background": {"color": [0, 0, 0, 0]}, "layers": [layer]}


imgs = {}
for label, keys in (("no key", {}), ("0.006", {"shadow_density": 0.006}),
                    ("0", {"shadow_density": 0})):
    r, img = ce.render(t, preset_cluster(**keys),
                       "preset_%s.exr" % label.replace(" ", ""), "--type",
                       "float")
    t.check("a cumulus preset cluster renders with shadow_density %s" % label,
            r.rc == 0, r)
    imgs[label] = None if img is None else img.channel("c.R")
if all(v is not None for v in imgs.values()):
    t.check("the cumulus preset's shadow_density is 0.006 by default",
            np.array_equal(imgs["no key"], imgs["0.006"]))
    t.check("shadow_density 0 turns a preset's shadows off",
            np.abs(imgs["no key"] - imgs["0"]).max() > 1e-2)

bad = scene(-1)
r, _ = ce.render(t, bad, "neg.exr")
t.check("shadow_density -1 is refused, naming the key",
        r.rc != 0 and "layers[0].shadow_density" in r.err
        and ">= 0" in r.err, r)
plane = scene(None)
plane["layers"][0] = {"name": "p", "type": "plane", "altitude": 900,
                      "shadow_density": 0.1}
r, _ = ce.render(t, plane, "plane.exr")
t.check("shadow_density on a plane is refused",
        r.rc != 0 and "layers[0].shadow_density" in r.err
        and "only ellipsoids" in r.err, r)
t.finish()
