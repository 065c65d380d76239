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

Under aa_ramp=none that is eq. 11 itself; under the default aa_ramp=expect
(model.md §5.5) the opacity is the ramp's expectation with s² = σ² +
(T2 - T1)²·(g_u² + g_v²)/12, σ² the removed term's variance and g_u, g_v
central differences of g over one pixel step, also computed here.
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402
import gardner_spec as spec  # noqa: E402

t = e2e.Test("composite_ellipsoid")

W, H = 80, 60
CENTER, RADII = (0.0, 10.0, 0.0), (2.0, 1.0, 1.5)
T1, T2, D = -1.0, 0.0, 1.5
COLOR = (1.0, 0.5, 0.25)
T_CONST = 0.25


def scene(camera, ramp="none"):
    return {
        "camera": camera,
        "sun": {"azimuth": 30, "elevation": 40},
        "background": {"color": [0, 0, 0, 0]},
        "layers": [{
            "name": "cloud", "type": "ellipsoids",
            "terms": 1, "fx": 1e6, "fy": 1e6,
            # "none": eq. 11 itself on the filtered T, not widened or
            # spread by the removed term's variance (model.md §5.5)
            "aa_ramp": ramp,
            "t1": T1, "t2": T2, "d": D, "ambient": 1, "color": list(COLOR),
            "ellipsoids": [{"center": list(CENTER), "radii": list(RADII)}],
        }],
    }


def eq11_alpha(g, hit):
    """alpha = 1 - TR, TR = clamp(1 - (It - T1 - (T2 - T1)(1 - g))/D)."""
    TR = np.clip(1 - (T_CONST - T1 - (T2 - T1) * (1 - g)) / D, 0, 1)
    return np.where(hit, 1 - TR, 0.0)


# model.md §5.5: the one term (C1 = 1, T0 = 1, K = 1/4) removed from both
# series, Rx = Ry = C1²/2, Vx = Vy = 0.
K, T0, R_ = 0.25, 1.0, 0.5
SIGMA2 = K * K * (T0 * T0 * R_ + T0 * T0 * R_ + R_ * R_)


def expect_alpha(g, g_u, g_v, hit):
    """alpha = 1 - TR, TR the ramp's expectation about eq. 11's threshold
    with s² = σ² + (T2 - T1)²(g_u² + g_v²)/12 (aa_ramp=expect)."""
    s2 = SIGMA2 + (T2 - T1) ** 2 * (g_u * g_u + g_v * g_v) / 12
    TR = np.array([float(spec.ramp_expectation(T_CONST, T1 + (T2 - T1)
                                               * (1 - gk), D, sk))
                   for gk, sk in zip(g.ravel(), s2.ravel())]).reshape(g.shape)
    return np.where(hit, 1 - TR, 0.0)


def check_expect(label, camera, g, g_u, g_v, hit):
    """The same ellipsoid under aa_ramp=expect."""
    r, img = ce.render(t, scene(camera, "expect"), label + "_expect.exr",
                       "--type", "float")
    if not t.check("%s, aa_ramp=expect: render exits 0" % label, r.rc == 0, r):
        return
    A, plain = img.channel("A"), eq11_alpha(g, hit)
    expected = expect_alpha(g, g_u, g_v, hit)
    t.check("%s, aa_ramp=expect: not eq. 11 itself (the test can fail: "
            "max %.3f)" % (label, float(np.max(np.abs(expected - plain)))),
            float(np.max(np.abs(expected - plain))) > 0.01)
    t.check_close("%s, aa_ramp=expect: opacity everywhere is the ramp's "
                  "expectation (σ² = %.6f, g's change per pixel)"
                  % (label, SIGMA2), A, expected, 1e-5)
    flat = expect_alpha(g, 0 * g, 0 * g, hit)
    t.check("%s, aa_ramp=expect: g's change counts (without it max %.2g)"
            % (label, float(np.max(np.abs(flat - expected)))),
            float(np.max(np.abs(flat - expected))) > 1e-4)  # 10 x tol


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
    # g's change per pixel step: d moves by R·2·tan(vfov/2)·(W/H)/W along
    # a row and by -U·2·tan(vfov/2)/H down a column.
    th = math.tan(math.radians(40) / 2)
    du, dv = R * (2 * th * W / H / W), -U * (2 * th / H)
    gat = lambda dd: ce.limb_g(A_, b_, c_, EYE, F, R, U, d + dd)  # noqa: E731
    check_expect("pinhole", {"position": list(EYE), "look_at": list(CENTER),
                             "vfov": 40, "resolution": [W, H]},
                 g, (gat(du) - gat(-du)) / 2, (gat(dv) - gat(-dv)) / 2, hit)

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

    def gat(do):
        """g for the ray origins moved by `do`."""
        oo = o + do
        be = np.einsum("i,ij,...j->...", F, A_, oo) + 0.5 * F @ b_
        ga = np.einsum("...i,ij,...j->...", oo, A_, oo) + oo @ b_ + c_
        return (be * be - alpha * ga) / fmax
    du, dv = R * (2 * half_w / W), -U * (2 * half_h / H)
    check_expect("orthographic", {"position": list(EYE),
                                  "look_at": list(CENTER),
                                  "orthographic": True, "view_height": VIEW_H,
                                  "resolution": [W, H]},
                 g, (gat(du) - gat(-du)) / 2, (gat(dv) - gat(-dv)) / 2, hit)

t.finish()
