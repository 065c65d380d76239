# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Helpers for the compositor's end-to-end tests (test_composite_*.py):
where gardner-composite and the shipped OCIO config are, writing a scene
dict to a JSON file, running the program, and the model's camera rays and
limb function written out in numpy from docs/model.md (§7.1 and §9), never
from the C++.

Built on gardner_e2e (import it first: it finds the plug-in and sets the
environment).
"""

import json
import math
import os
import sys

import numpy as np

import gardner_e2e as e2e

BUILD_DIR = os.environ.get("GARDNER_BUILD_DIR",
                           os.path.join(e2e.SOURCE_DIR, "build"))
COMPOSITE = os.path.join(BUILD_DIR, "tools", "gardner-composite",
                         "gardner-composite")
CONFIG = os.path.join(e2e.SOURCE_DIR, "tools", "ocio", "config.ocio")
SCENES = os.path.join(e2e.SOURCE_DIR, "tools", "scenes")

if not os.path.isfile(COMPOSITE):
    print("FATAL: %s is not built (set GARDNER_BUILD_DIR)" % COMPOSITE)
    sys.exit(2)


def composite(*args, env=None, timeout=300):
    """Run gardner-composite with `args`; returns a gardner_e2e.Result."""
    saved = dict(os.environ)
    try:
        # Under the sanitizer build the test's environment turns leak
        # detection off for the uninstrumented programs; gardner-composite
        # is ours and keeps it on.
        own = os.environ.get("GARDNER_OWN_ASAN_OPTIONS")
        if own:
            os.environ["ASAN_OPTIONS"] = own
        if env is not None:
            for k, v in env.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
        return e2e.run([COMPOSITE] + [str(a) for a in args], timeout=timeout)
    finally:
        os.environ.clear()
        os.environ.update(saved)


def write_scene(t, name, scene):
    """Write `scene` (a dict, or JSON text) to the test's folder."""
    path = t.path(name)
    with open(path, "w") as f:
        f.write(scene if isinstance(scene, str) else json.dumps(scene,
                                                                indent=1))
    return path


def render(t, scene, out, *extra, name=None):
    """Write `scene`, render it to t.path(out) (plus extra args); returns
    (Result, Image or None)."""
    path = write_scene(t, name or (os.path.splitext(out)[0] + ".json"), scene)
    r = composite(path, "-q", "-o", t.path(out), *extra)
    img = None
    if r.rc == 0 and out.endswith(".exr"):
        img = t.guard("read %s" % out, e2e.read_image, t.path(out))
    return r, img


def rgba(img, prefix=""):
    """The (H, W, 4) premultiplied RGBA of the composite or of a layer."""
    p = prefix + "." if prefix else ""
    return np.stack([img.channel(p + c) for c in "RGBA"], axis=-1)


# --------------------------------------------------------------------------
# The camera of model.md §7.1 / the project's conventions (README "Camera
# orientation"), for a pinhole at `eye` looking at `target` with up +Z.
# --------------------------------------------------------------------------

def pinhole_rays(eye, target, vfov_deg, width, height, up=(0, 0, 1)):
    """Per pixel centre, the ray direction d(p) on the focal plane at
    distance 1 (not normalised), shape (H, W, 3); and the basis (F, R, U)."""
    eye = np.asarray(eye, float)
    F = np.asarray(target, float) - eye
    F /= np.linalg.norm(F)
    R = np.cross(F, np.asarray(up, float))
    R /= np.linalg.norm(R)
    U = np.cross(R, F)
    half_h = math.tan(math.radians(vfov_deg) / 2)
    half_w = half_h * width / height
    i = np.arange(width) + 0.5
    j = np.arange(height) + 0.5
    sx = 2 * i / width - 1
    sy = 1 - 2 * j / height
    a = (sx * half_w)[np.newaxis, :, np.newaxis]
    b = (sy * half_h)[:, np.newaxis, np.newaxis]
    d = F + a * R + b * U
    return d, (F, R, U)


def ellipsoid_quadric(center, radii):
    """Axis-aligned ellipsoid as (A, bvec, c): Q(p) = pᵀAp + bᵀp + c."""
    c = np.asarray(center, float)
    A = np.diag(1.0 / np.asarray(radii, float) ** 2)
    bvec = -2 * A @ c
    cc = c @ A @ c - 1
    return A, bvec, cc


def quarter_discriminant(A, bvec, c, o, d):
    """f = β² - αγ of Q(o + s d) = α s² + 2β s + γ, for d of shape (..., 3)."""
    o = np.asarray(o, float)
    alpha = np.einsum("...i,ij,...j->...", d, A, d)
    beta = np.einsum("...i,ij,j->...", d, A, o) + 0.5 * d @ bvec
    gamma = o @ A @ o + bvec @ o + c
    return beta * beta - alpha * gamma


def limb_g(A, bvec, c, eye, F, R, U, d):
    """model.md §7.1, revision 2: g = (f(d)/|d|²) / λ_max(M), f(d) = dᵀMd
    with M = w·wᵀ - γ·A, w = A·eye + b/2, γ = Q(eye); λ_max(M) is the
    maximum of f over unit directions.  The camera frame F, R, U does not
    enter: g is the same however the camera turns about its eye."""
    eye = np.asarray(eye, float)
    w = A @ eye + 0.5 * bvec
    gamma = eye @ A @ eye + bvec @ eye + c
    lam = np.linalg.eigvalsh(np.outer(w, w) - gamma * A)[-1]
    dd = np.einsum("...i,...i->...", d, d)
    return quarter_discriminant(A, bvec, c, eye, d) / dd / lam


def over(front, back):
    """Premultiplied *over* (model.md §9) of (..., 4) arrays."""
    return front + (1 - front[..., 3:4]) * back
