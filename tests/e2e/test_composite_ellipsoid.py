# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: one ellipsoid seen head-on by gardner-composite.  Its opacity
at the silhouette centre, near the limb and everywhere else equals eq. 11
with the limb function g of model.md §7.1 computed here, independently, in numpy.

The texture is held at a known constant so that eq. 11 is the only thing
under test: with one term of frequency 1e6 cycles per unit every footprint
truncates the series (model.md §5.3, weight 0), so Sx = Sy = 0 and
T = K·T0² = (T0/(C1 + T0))² = 1/4 exactly (t0 = auto = C1).  With
ambient = 1, eq. 8 gives I = 1 and the premultiplied colour is color·α.
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_ellipsoid")

W, H = 80, 60
CENTER, RADII = (0.0, 10.0, 0.0), (2.0, 1.0, 1.5)
T1, T2, D = -1.0, 0.0, 1.5
COLOR = (1.0, 0.5, 0.25)
T_CONST = 0.25


def scene(camera):
    return {
        "camera": camera,
        "sun": {"azimuth": 30, "elevation": 40},
        "background": {"color": [0, 0, 0, 0]},
        "layers": [{
            "name": "cloud", "type": "ellipsoids",
            "terms": 1, "fx": 1e6, "fy": 1e6,
            # eq. 11 itself on the filtered T, not widened or spread by the
            # removed term's variance (model.md §5.5)
            "aa_ramp": "none",
            "t1": T1, "t2": T2, "d": D, "ambient": 1, "color": list(COLOR),
            "ellipsoids": [{"center": list(CENTER), "radii": list(RADII)}],
        }],
    }


def eq11_alpha(g, hit):
    """alpha = 1 - TR, TR = clamp(1 - (It - T1 - (T2 - T1)(1 - g))/D)."""
    TR = np.clip(1 - (T_CONST - T1 - (T2 - T1) * (1 - g)) / D, 0, 1)
    return np.where(hit, 1 - TR, 0.0)


def check_render(label, img, g, hit, dist):
    A = img.channel("A")
    expected = eq11_alpha(g, hit)
    # The silhouette centre: the pixel where g is largest.
    jc, ic = np.unravel_index(int(np.argmax(np.where(hit, g, -1))), g.shape)
    t.check("%s: g at the centre pixel is near 1 (%.4f)" % (label, g[jc, ic]),
            g[jc, ic] > 0.99)
    t.check_close("%s: opacity at the silhouette centre equals eq. 11 "
                  "(g = %.4f, alpha = %.6f)" % (label, g[jc, ic],
                                                expected[jc, ic]),
                  A[jc, ic], expected[jc, ic], 1e-5)
    limb = hit & (g < 0.25)
    t.check("%s: there are pixels near the limb (g < 0.25): %d"
            % (label, int(limb.sum())), limb.sum() >= 8)
    t.check_close("%s: opacity near the limb (g < 0.25) equals eq. 11"
                  % label, A[limb], expected[limb], 1e-5)
    t.check_close("%s: opacity everywhere equals eq. 11" % label, A,
                  expected, 1e-5)
    t.check("%s: outside the silhouette nothing is drawn" % label,
            np.all(img.pixels[~hit][:, :4] == 0))
    for k, c in enumerate("RGB"):
        t.check_close("%s: %s = color.%s * alpha (premultiplied, I = 1)"
                      % (label, c, c), img.channel(c), COLOR[k] * expected,
                      1e-5)
    t.check_close("%s: the layer's channels equal the composite's (the "
                  "background is transparent)" % label,
                  ce.rgba(img, "cloud"), ce.rgba(img), 0)
    # Z: distance of the nearest hit whose opacity passes 0.5.
    Z = img.channel("Z")
    solid = expected > 0.5
    t.check("%s: Z is the far depth (1e10, --far-depth) where no hit "
            "passes 0.5" % label, np.all(Z[~solid] == np.float32(1e10)))
    t.check_close("%s: Z is the distance to the entry point where alpha > 0.5"
                  % label, Z[solid], dist[solid], 1e-4 * 12)


# --------------------------------------------------------------------------
# Pinhole, head-on: the eye on the ellipsoid's axis.
# --------------------------------------------------------------------------

EYE = (0.0, 0.0, 0.0)
r, img = ce.render(t, scene({"position": list(EYE), "look_at": list(CENTER),
                             "vfov": 40, "resolution": [W, H]}),
                   "pinhole.exr", "--type", "float")
t.check("pinhole render exits 0", r.rc == 0, r)
if img is not None:
    d, (F, R, U) = ce.pinhole_rays(EYE, CENTER, 40, W, H)
    A_, b_, c_ = ce.ellipsoid_quadric(CENTER, RADII)
    f = ce.quarter_discriminant(A_, b_, c_, EYE, d)
    hit = f > 0
    g = ce.limb_g(A_, b_, c_, EYE, F, R, U, d)
    # Entry: s = (-β - sqrt(f))/α along d; distance s·|d|.
    alpha = np.einsum("...i,ij,...j->...", d, A_, d)
    beta = np.einsum("...i,ij,j->...", d, A_, np.asarray(EYE)) + 0.5 * d @ b_
    s = (-beta - np.sqrt(np.maximum(f, 0))) / alpha
    dist = s * np.linalg.norm(d, axis=-1)
    check_render("pinhole", img, g, hit, dist)

# --------------------------------------------------------------------------
# Orthographic, head-on: the ray origin moves over the image plane, d fixed.
# --------------------------------------------------------------------------

VIEW_H = 4.0
r, img = ce.render(t, scene({"position": list(EYE), "look_at": list(CENTER),
                             "orthographic": True, "view_height": VIEW_H,
                             "resolution": [W, H]}),
                   "ortho.exr", "--type", "float")
t.check("orthographic render exits 0", r.rc == 0, r)
if img is not None:
    F = np.array([0.0, 1.0, 0.0])
    R = np.array([1.0, 0.0, 0.0])
    U = np.array([0.0, 0.0, 1.0])
    half_h = VIEW_H / 2
    half_w = half_h * W / H
    sx = 2 * (np.arange(W) + 0.5) / W - 1
    sy = 1 - 2 * (np.arange(H) + 0.5) / H
    o = (np.asarray(EYE) + (sx * half_w)[np.newaxis, :, np.newaxis] * R
         + (sy * half_h)[:, np.newaxis, np.newaxis] * U)
    A_, b_, c_ = ce.ellipsoid_quadric(CENTER, RADII)
    alpha = F @ A_ @ F
    beta = np.einsum("i,ij,...j->...", F, A_, o) + 0.5 * F @ b_
    gamma = np.einsum("...i,ij,...j->...", o, A_, o) + o @ b_ + c_
    f = beta * beta - alpha * gamma
    # f is quadratic in the image plane with its maximum where the ray
    # passes through the centre: o = centre projected on the image plane.
    oc = np.asarray(CENTER) - F * (np.asarray(CENTER) @ F)
    bc = F @ A_ @ oc + 0.5 * F @ b_
    fmax = bc * bc - alpha * (oc @ A_ @ oc + oc @ b_ + c_)
    g = f / fmax
    hit = f > 0
    s = (-beta - np.sqrt(np.maximum(f, 0))) / alpha
    check_render("orthographic", img, g, hit, s)

t.finish()
