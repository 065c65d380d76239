# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: `view=sky`, the sky plane Z = altitude seen from the ground
through a pinhole camera (model.md §1, 2, 5.1, 8; camera.h, sky_view.h).

An independent numpy model of the camera, written from camera.h's
documentation:

* orientation: heading 0 looks along +Y and 90 along +X, pitch > 0 looks
  up, roll > 0 banks right (the up vector tilts towards the right);
* pinhole rays d = forward + right*sx*tan(fov/2)*aspect + up*sy*tan(fov/2)
  with sx = 2(i+0.5)/W - 1, sy = 1 - 2(j+0.5)/H, from (0, 0, camera_height);
* the hit of the plane Z = A: s = (A - camera_height)/d_z, s > 0;
* footprints (model.md §5.1, 8: analytic, at the hit point): with
  P(u, v) = O + s(u, v) d(u, v), s = (A - h)/d_z,
  dP/du = s (dd/du - (dd/du)_z / d_z * d), likewise for v, where
  dd/du = right * 2 tan(fov/2) aspect / W, dd/dv = -up * 2 tan(fov/2) / H;
  a = dP/du, b = dP/dv span the footprint's parallelogram (the box weight,
  aa_phase=sidebands and filter), Dx = max(|dPx/du|, |dPx/dv|), Dy
  likewise (aa_phase=carson).  (Checked here against tiny central
  differences of the exact intersection.)

then gardner_spec's texture with each pixel's own antialiasing weights, and
eq. 9 of the filtered T (the defaults: aa_phase=sidebands, aa_ramp=expect,
model.md §5.2, 5.5).  The plug-in's T and TR must match to 2e-4 for two cameras and every
`aa` mode; pixels whose ray misses the plane are T = 0, TR = 1 exactly; near
the horizon `aa=fade` truncates the series, so those rows vary less than
with `aa=none`.
"""

import math
import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plugin_helpers as ph  # noqa: E402  (imports gardner_e2e first)
import gardner_e2e as e2e  # noqa: E402
import gardner_spec as spec  # noqa: E402

import numpy as np  # noqa: E402

t = e2e.Test("plugin_sky")
TOL = 2e-4

# SkyCamera defaults (gardner_name.h, documented keys).
DEFAULT_CAMERA = dict(camera_height=0.0, heading=0.0, pitch=15.0, roll=0.0,
                      fov=60.0, altitude=10.0)


# --------------------------------------------------------------------------
# The camera, from its documentation
# --------------------------------------------------------------------------

def basis(heading, pitch, roll):
    """(forward, right, up), orthonormal, for Z-up compass angles."""
    h, p, r = (math.radians(v) for v in (heading, pitch, roll))
    forward = np.array([math.sin(h) * math.cos(p), math.cos(h) * math.cos(p),
                        math.sin(p)])
    # Unrolled: right is horizontal, 90 degrees clockwise of the heading;
    # up completes a right-handed frame (right x forward = up).
    right0 = np.array([math.cos(h), -math.sin(h), 0.0])
    up0 = np.cross(right0, forward)
    # Banking right turns up towards right (and right towards -up).
    up = math.cos(r) * up0 + math.sin(r) * right0
    right = math.cos(r) * right0 - math.sin(r) * up0
    return forward, right, up


def rays(cam, W, H, di=0.0, dj=0.0):
    """Directions (H, W, 3) through pixel centres offset by (di, dj)."""
    forward, right, up = basis(cam["heading"], cam["pitch"], cam["roll"])
    th = math.tan(math.radians(cam["fov"]) / 2)
    aspect = W / H
    i = np.arange(W, dtype=np.float64)[np.newaxis, :] + 0.5 + di
    j = np.arange(H, dtype=np.float64)[:, np.newaxis] + 0.5 + dj
    sx = 2 * i / W - 1
    sy = 1 - 2 * j / H
    d = (forward[None, None, :]
         + right[None, None, :] * (sx * th * aspect)[:, :, None]
         + up[None, None, :] * (sy * th)[:, :, None])
    dd_du = right * (2 * th * aspect / W)
    dd_dv = -up * (2 * th / H)
    return d, dd_du, dd_dv


def hits(cam, W, H, di=0.0, dj=0.0):
    """(P (H, W, 3), s (H, W), hit mask) of the plane Z = altitude."""
    d, _, _ = rays(cam, W, H, di, dj)
    O = np.array([0.0, 0.0, cam["camera_height"]])
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (cam["altitude"] - O[2]) / d[:, :, 2]
    mask = np.isfinite(s) & (s > 0)
    P = O[None, None, :] + np.where(mask, s, 0)[:, :, None] * d
    return P, s, mask


def footprints(cam, W, H):
    """Analytic dP/du, dP/dv (H, W, 3) at the hit points."""
    d, dd_du, dd_dv = rays(cam, W, H)
    _, s, mask = hits(cam, W, H)
    s = np.where(mask, s, 0)[:, :, None]
    dz = d[:, :, 2:3]
    dPdu = s * (dd_du[None, None, :] - dd_du[2] / dz * d)
    dPdv = s * (dd_dv[None, None, :] - dd_dv[2] / dz * d)
    return dPdu, dPdv, mask


def reference(cam, W, H, params):
    """(T, TR, hit mask): gardner_spec's texture at each hit point with that
    pixel's footprint (model.md §5.1), eq. 9 as aa_ramp says (§5.5);
    T = 0, TR = 1 off the plane."""
    model = spec.Model(params)
    P, _, mask = hits(cam, W, H)
    dPdu, dPdv, _ = footprints(cam, W, H)
    Dx = np.maximum(np.abs(dPdu[:, :, 0]), np.abs(dPdv[:, :, 0]))
    Dy = np.maximum(np.abs(dPdu[:, :, 1]), np.abs(dPdv[:, :, 1]))
    T = np.zeros((H, W))
    TR = np.ones((H, W))
    for j, i in zip(*np.nonzero(mask)):
        # model.md §5.1: the parallelogram a = dP/du, b = dP/dv.
        fp = (Dx[j, i], Dy[j, i], tuple(dPdu[j, i, :2]), tuple(dPdv[j, i, :2]))
        T[j, i] = model.T(P[j, i, 0], P[j, i, 1], *fp)
        TR[j, i] = model.TR(T[j, i], model.p["t1"], *fp)  # eq. 9, §5.5
    return T, TR, mask


def sky_name(W, H, cam, aa, seed=3):
    keys = "".join(":%s=%s" % (k, repr(float(v))) for k, v in cam.items()
                   if DEFAULT_CAMERA[k] != v)
    return "gardner:res=%dx%d:seed=%d:view=sky:aa=%s%s" % (W, H, seed, aa,
                                                          keys)


# --------------------------------------------------------------------------
# 0. The reference's own footing
# --------------------------------------------------------------------------

CAM2 = dict(DEFAULT_CAMERA, heading=30.0, pitch=25.0, roll=10.0, fov=50.0,
            camera_height=2.0, altitude=12.0)
f, r, u = basis(0, 0, 0)
t.check("reference camera: heading 0 looks along +Y, right is +X, up +Z",
        np.allclose(f, [0, 1, 0]) and np.allclose(r, [1, 0, 0])
        and np.allclose(u, [0, 0, 1]))
f, r, u = basis(90, 0, 0)
t.check("reference camera: heading 90 looks along +X",
        np.allclose(f, [1, 0, 0]))
f, r, u = basis(0, 30, 0)
t.check("reference camera: pitch 30 looks up (forward z = sin 30)",
        abs(f[2] - 0.5) < 1e-12 and u[2] > 0)
f, r, u = basis(0, 0, 20)
t.check("reference camera: roll 20 tilts up towards the right (+X) and the "
        "right vector down", u[0] > 0 and r[2] < 0)
for cam in (DEFAULT_CAMERA, CAM2):
    f, r, u = basis(cam["heading"], cam["pitch"], cam["roll"])
    M = np.stack([f, r, u])
    t.check("reference camera %s: orthonormal basis" % cam,
            np.allclose(M @ M.T, np.eye(3), atol=1e-12))
    W, H = 64, 48
    dPdu, dPdv, mask = footprints(cam, W, H)
    h = 1e-4
    Pp = hits(cam, W, H, di=h)[0]
    Pm = hits(cam, W, H, di=-h)[0]
    Qp = hits(cam, W, H, dj=h)[0]
    Qm = hits(cam, W, H, dj=-h)[0]
    # Only pixels whose neighbourhood stays on the plane.
    ok = mask & hits(cam, W, H, dj=0.5)[2] & hits(cam, W, H, dj=-0.5)[2]
    fd_u = (Pp - Pm) / (2 * h)
    fd_v = (Qp - Qm) / (2 * h)
    scale = np.maximum(np.linalg.norm(dPdu, axis=2),
                       np.linalg.norm(dPdv, axis=2))[ok][:, None]
    rel = max(float(np.max(np.abs(fd_u - dPdu)[ok] / scale)),
              float(np.max(np.abs(fd_v - dPdv)[ok] / scale)))
    t.check("reference footprint: analytic dP/du, dP/dv equal central "
            "differences (h = 1e-4 px) of the exact hit to %.1e relative"
            % rel, rel < 1e-6)
    P = hits(cam, W, H)[0]
    t.check("reference hits lie on Z = altitude",
            np.allclose(P[mask][:, 2], cam["altitude"], atol=1e-9))

# --------------------------------------------------------------------------
# 1. T and TR for two cameras and every aa mode
# --------------------------------------------------------------------------

W, H = 64, 48
for label, cam in (("default camera", DEFAULT_CAMERA),
                   ("heading=30:pitch=25:roll=10:fov=50:camera_height=2:"
                    "altitude=12", CAM2)):
    masks = None
    for aa in ("none", "truncate", "fade", "box"):
        name = sky_name(W, H, cam, aa)
        img = t.guard("read %s" % name, ph.read_level, name)
        if img is None:
            continue
        T, TR, mask = reference(cam, W, H, {"seed": 3, "aa": aa})
        if masks is None:
            masks = mask
            t.check("%s: the image holds both sky and below-horizon pixels "
                    "(%d of %d hit the plane)" % (label, mask.sum(), mask.size),
                    0 < mask.sum() < mask.size)
        t.check_close("%s aa=%s: T matches the numpy sky model" % (label, aa),
                      img[:, :, 0], T, TOL)
        t.check_close("%s aa=%s: TR matches the numpy sky model" % (label, aa),
                      img[:, :, 1], TR, TOL)
        miss = ~mask
        t.check("%s aa=%s: the %d pixels whose ray misses the plane are T = 0, "
                "TR = 1 exactly" % (label, aa, miss.sum()),
                np.all(img[:, :, 0][miss] == 0) and
                np.all(img[:, :, 1][miss] == 1))

# --------------------------------------------------------------------------
# 2. The horizon
# --------------------------------------------------------------------------

LEVEL = dict(DEFAULT_CAMERA, pitch=0.0)
W2, H2 = 128, 64
imgs = {}
for aa in ("none", "fade"):
    name = sky_name(W2, H2, LEVEL, aa)
    imgs[aa] = t.guard("read %s" % name, ph.read_level, name)
if imgs["none"] is not None and imgs["fade"] is not None:
    for aa, img in imgs.items():
        lower = img[H2 // 2:]
        t.check("pitch=0 aa=%s: the lower half (below the horizon) is T = 0, "
                "TR = 1 exactly" % aa,
                np.all(lower[:, :, 0] == 0) and np.all(lower[:, :, 1] == 1))
        T, TR, mask = reference(LEVEL, W2, H2, {"seed": 3, "aa": aa})
        t.check("pitch=0: the reference's rays hit the plane exactly in the "
                "upper half", np.all(mask[:H2 // 2]) and not
                np.any(mask[H2 // 2:]))
        t.check_close("pitch=0 aa=%s: T matches the numpy sky model" % aa,
                      img[:, :, 0], T, TOL)
    rows = slice(H2 // 2 - 4, H2 // 2)  # the last 4 rows above the horizon
    v_none = float(np.var(imgs["none"][rows, :, 0]))
    v_fade = float(np.var(imgs["fade"][rows, :, 0]))
    t.check("near-horizon rows vary with aa=none (var %.4g)" % v_none,
            v_none > 1e-3)
    t.check("near-horizon rows: aa=fade has less variance than aa=none "
            "(%.4g vs %.4g, ratio %.3f)" % (v_fade, v_none,
                                             v_fade / v_none),
            v_fade < 0.5 * v_none)
    # The mean brightness stays (model.md §3: K is fixed by the undamped
    # amplitudes, a removed term is replaced by its average): far rows of
    # aa=fade tend to K*T0^2 = 0.25.
    far = imgs["fade"][H2 // 2 - 1, :, 0]
    t.check("the row next to the horizon with aa=fade is near the mean "
            "K*T0^2 = 0.25 (mean %.4f, max |T - 0.25| %.4f)"
            % (float(np.mean(far)), float(np.max(np.abs(far - 0.25)))),
            float(np.max(np.abs(far - 0.25))) < 0.05)

t.finish()
