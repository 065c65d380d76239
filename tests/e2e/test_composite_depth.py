# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: hits are composited with *over* in distance order per pixel
(model.md §9), whatever the order of the scene file.

Each ellipsoid is also rendered alone; the render of both must then equal
nearer-over-farther of the two lone renders, pixel by pixel, with "nearer"
decided here from the sphere/ray intersection in numpy.  Two cases: one
ellipsoid wholly in front of the other, and two interpenetrating spheres
whose order changes across the image.  Real (seeded) textures and the
default shading: only the order is under test.
"""

import copy
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_depth")

W, H = 96, 64
EYE = [0.0, 0.0, 0.0]


def scene(ellipsoids, layers=None):
    base = {"terms": 6, "fx": 1.3, "fy": 1.3, "seed": 11, "t1": 0.0,
            "t2": 0.3, "d": 0.3}
    if layers is None:
        layer = dict(base, name="pair", type="ellipsoids",
                     ellipsoids=ellipsoids)
        layers = [layer]
    else:
        layers = [dict(base, name=n, type="ellipsoids", ellipsoids=[e])
                  for n, e in layers]
    return {
        "camera": {"position": EYE, "look_at": [0, 10, 0], "vfov": 30,
                   "resolution": [W, H]},
        "sun": {"azimuth": 200, "elevation": 35},
        "background": {"color": [0.2, 0.3, 0.5]},
        "layers": layers,
    }


def render(name, sc):
    r, img = ce.render(t, sc, name + ".exr", "--type", "float")
    t.check("%s: render exits 0" % name, r.rc == 0, r)
    return img


def sphere_entry(center, radius):
    """Entry distance along each pixel's ray (inf where it misses)."""
    d, _ = ce.pinhole_rays(EYE, [0, 10, 0], 30, W, H)
    dn = d / np.linalg.norm(d, axis=-1)[..., np.newaxis]
    oc = -np.asarray(center, float)
    b = dn @ oc
    disc = b * b - (oc @ oc - radius * radius)
    s = -b - np.sqrt(np.maximum(disc, 0))
    return np.where(disc > 0, s, np.inf)


def check_pair(label, a_desc, b_desc, nearer_a):
    """Render a, b, both (both orders in the file, one layer and two)."""
    a = render(label + "_a", scene([a_desc]))
    b = render(label + "_b", scene([b_desc]))
    ab = render(label + "_ab", scene([a_desc, b_desc]))
    ba = render(label + "_ba", scene([b_desc, a_desc]))
    two = render(label + "_layers", scene(None, [("far", b_desc),
                                                 ("near", a_desc)]))
    if None in (a, b, ab, ba, two):
        return
    la, lb = ce.rgba(a, "pair"), ce.rgba(b, "pair")
    m = nearer_a[..., np.newaxis]
    expected = np.where(m, ce.over(la, lb), ce.over(lb, la))
    wrong = np.where(m, ce.over(lb, la), ce.over(la, lb))
    overlap = (la[..., 3] > 0) & (lb[..., 3] > 0)
    t.check("%s: the two overlap on screen (%d pixels) and the order "
            "matters there (max |a over b - b over a| = %.3f)"
            % (label, int(overlap.sum()),
               float(np.max(np.abs(expected - wrong)))),
            overlap.sum() > 50 and np.max(np.abs(expected - wrong)) > 0.05)
    t.check_close("%s: the layer is nearer-over-farther of the lone renders"
                  % label, ce.rgba(ab, "pair"), expected, 2e-6)
    t.check("%s: the scene file's order does not matter (identical pixels)"
            % label, np.array_equal(ab.pixels, ba.pixels))
    bg = np.array([0.2, 0.3, 0.5, 1.0])
    t.check_close("%s: the composite is that over the background" % label,
                  ce.rgba(ab), ce.over(expected, bg), 2e-6)
    t.check_close("%s: as two layers listed far first, the composite is the "
                  "same (distance order across layers)" % label,
                  ce.rgba(two), ce.rgba(ab), 2e-6)
    t.check("%s: and each of the two layers holds its ellipsoid alone"
            % label, np.array_equal(ce.rgba(two, "near"), la)
            and np.array_equal(ce.rgba(two, "far"), lb))
    # Z: the nearest hit whose own opacity passes 0.5.
    za, zb = a.channel("Z"), b.channel("Z")
    aa, ab_ = la[..., 3] > 0.5, lb[..., 3] > 0.5
    first = np.where(nearer_a, np.where(aa, za, zb), np.where(ab_, zb, za))
    t.check("%s: Z is the nearest hit whose opacity passes 0.5" % label,
            np.array_equal(ab.channel("Z"), first))


# One wholly in front of the other (different colours, via overrides).
A = {"center": [-0.6, 10, 0.1], "radii": [1.2, 0.8, 1.0],
     "color": [1.0, 0.35, 0.3]}
B = {"center": [0.7, 14, -0.2], "radii": [2.0, 1.0, 1.4], "rotation": [0, 20, 0],
     "color": [0.3, 0.4, 1.0]}
check_pair("front_back", A, B, np.ones((H, W), bool))

# Interpenetrating spheres: which is nearer changes across the image.
SA = {"center": [-0.45, 10.0, 0.0], "radii": [1.2, 1.2, 1.2],
      "color": [1.0, 0.4, 0.3]}
SB = {"center": [0.45, 10.3, 0.1], "radii": [1.2, 1.2, 1.2],
      "color": [0.3, 0.5, 1.0]}
ea = sphere_entry(SA["center"], 1.2)
eb = sphere_entry(SB["center"], 1.2)
both = np.isfinite(ea) & np.isfinite(eb)
t.check("interpenetrating: each sphere is nearer somewhere both are hit "
        "(%d / %d pixels)" % (int((both & (ea < eb)).sum()),
                              int((both & (eb < ea)).sum())),
        (both & (ea < eb)).sum() > 20 and (both & (eb < ea)).sum() > 20)
check_pair("interpenetrating", SA, SB, ea <= eb)

# The depth a compositor reads: Z finite where nothing is hit (the far
# depth, 1e10 by default, --far-depth D), so that filters make no NaN; and
# the camera as OpenEXR's worldToCamera and worldToNDC.
EYE2, AT2 = [3.0, -2.0, 1.0], [0.5, 10.0, 2.0]
far_scene = scene([SA])
far_scene["camera"].update({"position": EYE2, "look_at": AT2, "vfov": 40})
r, img = ce.render(t, far_scene, "far.exr", "--type", "float")
if t.check("far: render exits 0", r.rc == 0, r) and img is not None:
    z = img.channel("Z")
    miss = ce.rgba(img, "pair")[..., 3] == 0
    t.check("Z is finite everywhere (%d of %d pixels miss the sphere)"
            % (int(miss.sum()), W * H),
            np.all(np.isfinite(z)) and 0 < miss.sum() < W * H)
    t.check("Z is 1e10 exactly where nothing is hit",
            np.all(z[miss] == np.float32(1e10))
            and np.all(z[ce.rgba(img, "pair")[..., 3] > 0.5] < 100))
    resized = t.path("far_z.exr")
    rr = e2e.oiiotool(t.path("far.exr"), "--ch", "Z", "--resize", "40x27",
                      "-o", resized)
    if t.check("oiiotool --ch Z --resize exits 0", rr.rc == 0, rr):
        zr = e2e.read_image(resized).pixels
        t.check("... and gives no NaN and no inf (%d NaN)"
                % int(np.isnan(zr).sum()), np.all(np.isfinite(zr)))
    attribs = img.spec["attribs"]
    w2c = attribs.get("worldToCamera")
    w2n = attribs.get("worldToNDC")
    if t.check("worldToCamera and worldToNDC are written",
               w2c is not None and w2n is not None, sorted(attribs)):
        M = np.array(w2c, float).reshape(4, 4)  # p' = p·M (Imath)
        N = np.array(w2n, float).reshape(4, 4)

        def apply(m, p):
            q = np.append(np.asarray(p, float), 1.0) @ m
            return q[:3] / q[3]

        t.check_close("worldToCamera maps the camera position to the origin",
                      apply(M, EYE2), np.zeros(3), 1e-4)
        dist = np.linalg.norm(np.subtract(AT2, EYE2))
        t.check_close("... and the look_at point to +Z at its distance "
                      "(OpenEXR: +z is the viewing direction)",
                      apply(M, AT2), [0, 0, dist], 1e-4)
        t.check("... and a point above the camera to +Y, one to its right "
                "to +X", apply(M, np.add(EYE2, [0, 0, 1]))[1] > 0.9
                and apply(M, np.add(EYE2, [1, 0, 0]))[0] > 0.9)
        t.check_close("worldToNDC maps the look_at point to the image "
                      "centre (0.5, 0.5)", apply(N, AT2)[:2], [0.5, 0.5],
                      1e-6)
        # Each pixel centre's ray (from docs/model.md §7.1 in numpy) lands
        # on that pixel's centre in NDC, (0, 0) top left, (1, 1) bottom
        # right.
        d, _ = ce.pinhole_rays(EYE2, AT2, 40, W, H)
        pts = np.asarray(EYE2) + 7.0 * d
        ndc = np.array([[apply(N, pts[j, i])[:2] for i in range(W)]
                        for j in range(H)])
        want = np.stack(np.meshgrid((np.arange(W) + 0.5) / W,
                                    (np.arange(H) + 0.5) / H), axis=-1)
        t.check_close("worldToNDC takes every pixel's ray to its centre",
                      ndc, want, 1e-5)
r, img = ce.render(t, far_scene, "far2.exr", "--type", "float",
                   "--far-depth", "5000")
if t.check("--far-depth 5000: exits 0", r.rc == 0, r) and img is not None:
    miss = ce.rgba(img, "pair")[..., 3] == 0
    t.check("... and Z is 5000 where nothing is hit",
            np.all(img.channel("Z")[miss] == 5000))

t.finish()
