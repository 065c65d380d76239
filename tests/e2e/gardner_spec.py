# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""An independent float64 (numpy) implementation of the model's plane texture.

Written from docs/model.md (sections 3, 4, 5, 7 and 8), not from the
C++: the end-to-end tests compare the plug-in's pixels against it.  Only the
conventions the model leaves implementation-defined follow the project's
documented choices:

* the phase hash (model.md §3) is lib/gardner/util/hash.h's
  SplitMix64-based hash, re-implemented here with explicit 64-bit masking;
* the evolve rate (model.md §4): term i's psi phases advance by
  evolve * time * lacunarity**((i - 1) / 2) radians;
* terms=auto (model.md §5.4): T0 = auto is the sum of the same first 16
  amplitudes that K uses.

Everything is evaluated directly from the formulas (no separable tables,
no float32), so agreement with the plug-in is a real check.
"""

import math

import numpy as np

MASK64 = (1 << 64) - 1
GOLDEN = 0x9E3779B97F4A7C15

MAX_TERMS = 16       # model.md §3: terms in 1..16
AUTO_MAX_TERMS = 24  # model.md §5.4
AUTO_K_TERMS = 16    # model.md §5.4

# Phase slots (lib/gardner/util/hash.h).
PHI_X, PHI_Y, PSI_X, PSI_Y = 0, 1, 2, 3

# model.md §3 and 5.3 defaults.
DEFAULTS = {
    "terms": 6,
    "fx": 1.0,
    "fy": 1.0,
    "lacunarity": 2.0,
    "c1": 1.0,
    "gain": 0.707,
    "t0": "auto",
    "phase": math.pi / 2,
    "seed": 0,
    "offset": (0.0, 0.0, 0.0),
    "time": 0.0,
    "wind": (0.0, 0.0, 0.0),
    "evolve": 0.0,
    "aa": "box",
    "aa_cutoff": 1.0,
    "aa_widen": 12.0,
    # SPEC 5.7: revision 3 (revision 2 is aa_phase=filter, aa_ramp=widen).
    "aa_phase": "sidebands",
    "aa_ramp": "expect",
    # model.md §7
    "t1": 0.25,
    "d": 0.25,
}


# --------------------------------------------------------------------------
# The phase hash
# --------------------------------------------------------------------------

def mix64(z):
    """SplitMix64's finaliser, on Python ints masked to 64 bits."""
    z &= MASK64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
    return z ^ (z >> 31)


def phase_hash(seed, term, slot):
    """hash(seed, term (1-based), slot) as a 64-bit unsigned integer."""
    h = mix64((seed & MASK64) + GOLDEN)
    h ^= (term * 4 + slot) & MASK64
    return mix64(h + GOLDEN)


def phase_cycles(seed, term, slot):
    """The phase as a fraction of a cycle in [0, 1): top 53 bits / 2^53."""
    return (phase_hash(seed, term, slot) >> 11) / float(1 << 53)


def phase_radians(seed, term, slot):
    """model.md §3: 0 for seed 0, otherwise the hash's phase in [0, 2pi)."""
    if seed & MASK64 == 0:
        return 0.0
    return 2.0 * math.pi * phase_cycles(seed, term, slot)


# --------------------------------------------------------------------------
# Parameters
# --------------------------------------------------------------------------

def resolve(params):
    """The defaults overridden by `params` (a dict of model names)."""
    p = dict(DEFAULTS)
    for k, v in params.items():
        if k not in DEFAULTS and k != "coverage":
            raise KeyError("gardner_spec: unknown parameter %r" % k)
        p[k] = v
    p["seed"] = int(p["seed"]) & MASK64
    p["offset"] = tuple(float(c) for c in p["offset"])
    p["wind"] = tuple(float(c) for c in p["wind"])
    return p


class Term:
    """One term i (1-based) of both series, angles in radians."""

    def __init__(self, p, i):
        lac = p["lacunarity"]
        self.i = i
        self.FX = 2.0 * math.pi * p["fx"] * lac ** (i - 1)  # eq. 4
        self.FY = 2.0 * math.pi * p["fy"] * lac ** (i - 1)
        self.C = p["c1"] * p["gain"] ** (i - 1)              # eq. 5
        seed = p["seed"]
        self.phix = phase_radians(seed, i, PHI_X)  # in PY_i
        self.phiy = phase_radians(seed, i, PHI_Y)  # in PX_i
        # model.md §4, the project's rate: evolve*time*lac^((i-1)/2).
        adv = p["evolve"] * p["time"] * lac ** ((i - 1) / 2.0)
        self.psix = phase_radians(seed, i, PSI_X) + adv  # in Sx
        self.psiy = phase_radians(seed, i, PSI_Y) + adv  # in Sy


class Model:
    """The texture of one parameter set (model.md §3)."""

    def __init__(self, params=None):
        p = resolve(params or {})
        self.p = p
        if p["terms"] == "auto":
            self.auto = True
            n, n_k = AUTO_MAX_TERMS, AUTO_K_TERMS
        else:
            self.auto = False
            n = n_k = int(p["terms"])
            if not 1 <= n <= MAX_TERMS:
                raise ValueError("terms out of range")
        self.terms = [Term(p, i) for i in range(1, n + 1)]
        sum_c = sum(t.C for t in self.terms[:n_k])
        self.T0 = sum_c if p["t0"] == "auto" else float(p["t0"])
        self.K = 1.0 / (sum_c + self.T0) ** 2  # eq. 3

    # ---- model.md §5 ---------------------------------------------------

    def weight(self, rho):
        """model.md §5.3: the weight of a term of phase rate rho."""
        mode, q = self.p["aa"], self.p["aa_cutoff"]
        if mode == "none":
            return 1.0
        if mode == "truncate":
            return 1.0 if rho <= q * math.pi else 0.0
        if mode == "fade":
            e0, e1 = q * math.pi, 2 * q * math.pi   # revision 2
            t = min(max((rho - e0) / (e1 - e0), 0.0), 1.0)
            return 1.0 - t * t * (3.0 - 2.0 * t)
        if mode == "box":
            if rho >= 2.0 * math.pi * q:
                return 0.0
            h = rho / 2.0
            return 1.0 if h == 0 else math.sin(h) / h
        raise ValueError("unknown aa mode %r" % mode)

    def weight_of(self, k, a, b):
        """model.md §5.1, §5.3: the weight of a sinusoid of angular
        frequency k = (kx, ky) over the footprint spanned by a and b, from
        (w_u, w_v) = (k.a, k.b) and rho = max |w|; box is
        sinc(w_u/2) sinc(w_v/2), the parallelogram's box filter."""
        wu = k[0] * a[0] + k[1] * a[1]
        wv = k[0] * b[0] + k[1] * b[1]
        rho = max(abs(wu), abs(wv))
        if self.p["aa"] != "box":
            return self.weight(rho)
        if rho >= 2.0 * math.pi * self.p["aa_cutoff"]:
            return 0.0

        def sinc(v):
            return 1.0 if v == 0 else math.sin(v) / v
        return sinc(wu / 2.0) * sinc(wv / 2.0)

    def weights(self, dx, dy):
        """Per-series weights (wx, wy), each cut at the first zero weight.

        model.md §5.2: rho_x = FX dx + phase FY/2 dy, rho_y = FY dy + phase FX/2 dx.
        """
        phase = self.p["phase"]
        wx, wy = [], []
        x_done = y_done = False
        for t in self.terms:
            if not x_done:
                w = self.weight(t.FX * dx + phase * (t.FY / 2) * dy)
                if w == 0:
                    x_done = True
                else:
                    wx.append(w)
            if not y_done:
                w = self.weight(t.FY * dy + phase * (t.FX / 2) * dx)
                if w == 0:
                    y_done = True
                else:
                    wy.append(w)
        return wx, wy

    # ---- model.md §3, eq. 3 and 6 ----------------------------------------

    def to_texture(self, X, Y):
        """(x, y) = (X, Y) - offset - wind * time."""
        p = self.p
        x = X - p["offset"][0] - p["wind"][0] * p["time"]
        y = Y - p["offset"][1] - p["wind"][1] * p["time"]
        return x, y

    def series(self, X, Y, dx, dy, a=None, b=None):
        """(Sx, Sy) at world points X, Y (broadcastable float64 arrays).

        The footprint: a = dp/du and b = dp/dv (their x, y parts, model.md
        §5.1); when not given, the plane view's a = (dx, 0), b = (0, dy)
        (model.md §5.6).  aa_phase=carson uses only dx, dy."""
        X = np.asarray(X, dtype=np.float64)
        Y = np.asarray(Y, dtype=np.float64)
        x, y = self.to_texture(X, Y)
        phase = self.p["phase"]
        shape = np.broadcast(x, y).shape
        Sx = np.zeros(shape)
        Sy = np.zeros(shape)
        if self.p["aa_phase"] == "sidebands" and self.p["aa"] != "none":
            return self.sideband_series(x, y, dx, dy, a, b)[:2]
        if self.p["aa_phase"] == "filter":
            # Jacobi-Anger: sin(a + b sin t) keeps its carrier J0(b) sin a
            # where the modulation is filtered: wc C [g sin(a + P) +
            # (1 - g) J0 sin a].
            J = bessel_j0(phase)
            fx, fy = self.filter_weights(dx, dy, a, b)
            for t, (wc, g) in zip(self.terms, fx):
                a = t.FX * x + t.psix
                PX = phase * np.sin(t.FY * y / 2 + t.phiy)      # eq. 6
                Sx = Sx + wc * t.C * (g * np.sin(a + PX)
                                      + (1 - g) * J * np.sin(a))
            for t, (wc, g) in zip(self.terms, fy):
                a = t.FY * y + t.psiy
                PY = phase * np.sin(t.FX * x / 2 + t.phix)      # eq. 6
                Sy = Sy + wc * t.C * (g * np.sin(a + PY)
                                      + (1 - g) * J * np.sin(a))
            return Sx, Sy
        wx, wy = self.weights(dx, dy)
        for t, w in zip(self.terms, wx):
            PX = phase * np.sin(t.FY * y / 2 + t.phiy)          # eq. 6
            Sx = Sx + w * t.C * np.sin(t.FX * x + PX + t.psix)
        for t, w in zip(self.terms, wy):
            PY = phase * np.sin(t.FX * x / 2 + t.phix)          # eq. 6
            Sy = Sy + w * t.C * np.sin(t.FY * y + PY + t.psiy)
        return Sx, Sy

    def sideband_series(self, x, y, dx, dy, a=None, b=None):
        """aa_phase=sidebands (2-D, model.md §5.2): (Sx, Sy, kx, ky), each
        term the sum over |n| <= 30 of J_n(phase) w(k_c + n k_1)
        sin(c + n theta), and kappa = sum J_n^2 w^2 its kept power (§5.5);
        a series stops at its first term whose weights are all 0
        (truncate: whose carrier's is)."""
        if a is None:
            a, b = (dx, 0.0), (0.0, dy)
        if not hasattr(self, "_J"):
            phase = self.p["phase"]
            self._J = {n: bessel_j(n, phase)
                       for n in range(-SIDEBANDS, SIDEBANDS + 1)}
        J = self._J
        shape = np.broadcast(x, y).shape
        out = []
        for axis in (0, 1):
            S, kappas = np.zeros(shape), []
            for t in self.terms:
                if axis == 0:   # carrier (FX, 0), theta = FY y/2 + phiy
                    kc, k1 = (t.FX, 0.0), (0.0, t.FY / 2)
                    c, th = t.FX * x + t.psix, t.FY * y / 2 + t.phiy
                else:
                    kc, k1 = (0.0, t.FY), (t.FX / 2, 0.0)
                    c, th = t.FY * y + t.psiy, t.FX * x / 2 + t.phix
                if (self.p["aa"] == "truncate"
                        and self.weight_of(kc, a, b) == 0):
                    break
                ns, jw, kappa = [], [], 0.0
                for n, j in J.items():
                    w = self.weight_of((kc[0] + n * k1[0], kc[1] + n * k1[1]),
                                       a, b)
                    if w != 0:  # a sideband of weight 0 adds nothing
                        ns.append(n)
                        jw.append(j * w)
                    kappa += j * j * w * w
                if kappa == 0:
                    break
                if shape == ():  # one sample: every sideband at once
                    term = np.dot(jw, np.sin(c + np.asarray(ns) * th))
                else:
                    term = np.zeros(shape)
                    for n, v in zip(ns, jw):
                        term = term + v * np.sin(c + n * th)
                S = S + t.C * term
                kappas.append(kappa)
            out.append((S, kappas))
        return out[0][0], out[1][0], out[0][1], out[1][1]

    def filter_weights(self, dx, dy, a=None, b=None):
        """aa_phase=filter (2-D, model.md §5.2): per term (carrier weight,
        modulation weight) for each series, each list cut at the first zero
        carrier weight.  x: carrier (FX, 0), modulation (0, FY/2); y:
        (0, FY), (FX/2, 0); the plane view's footprint a = (dx, 0),
        b = (0, dy) (model.md §5.6)."""
        if a is None:
            a, b = (dx, 0.0), (0.0, dy)
        fx, fy = [], []
        x_done = y_done = False
        for t in self.terms:
            if not x_done:
                wc = self.weight_of((t.FX, 0.0), a, b)
                if wc == 0:
                    x_done = True
                else:
                    fx.append((wc, self.weight_of((0.0, t.FY / 2), a, b)))
            if not y_done:
                wc = self.weight_of((0.0, t.FY), a, b)
                if wc == 0:
                    y_done = True
                else:
                    fy.append((wc, self.weight_of((t.FX / 2, 0.0), a, b)))
        return fx, fy

    def removed_variance(self, dx, dy, a=None, b=None):
        """aa_widen's sigma^2: the variance of T over the terms the weights
        remove, averaged over the kept ones.  A term is a sinusoid of
        variance C^2/2; with removed variances Rx = sum C^2 (1 - wx^2)/2,
        Ry, and kept ones Vx = sum C^2 wx^2/2, Vy, the variance of
        K (Sx + T0)(Sy + T0)'s removed part is
        K^2 ((T0^2 + Vy) Rx + (T0^2 + Vx) Ry + Rx Ry)."""
        if self.p["aa_phase"] == "sidebands" and self.p["aa"] != "none":
            kx, ky = self.sideband_series(0.0, 0.0, dx, dy, a, b)[2:]
        elif self.p["aa_phase"] == "filter":
            # The carrier keeps J0^2 of the power, the sidebands 1 - J0^2.
            J2 = bessel_j0(self.p["phase"]) ** 2
            fx, fy = self.filter_weights(dx, dy, a, b)
            kx = [wc * wc * (J2 + g * g * (1 - J2)) for wc, g in fx]
            ky = [wc * wc * (J2 + g * g * (1 - J2)) for wc, g in fy]
        else:
            wx, wy = self.weights(dx, dy)
            kx = [w * w for w in wx]
            ky = [w * w for w in wy]
        kx = kx + [0.0] * (len(self.terms) - len(kx))
        ky = ky + [0.0] * (len(self.terms) - len(ky))
        c2 = [t.C * t.C / 2.0 for t in self.terms]
        Vx = sum(c * k for c, k in zip(c2, kx))
        Vy = sum(c * k for c, k in zip(c2, ky))
        Rx = sum(c * (1.0 - k) for c, k in zip(c2, kx))
        Ry = sum(c * (1.0 - k) for c, k in zip(c2, ky))
        T02 = self.T0 * self.T0
        return self.K ** 2 * ((T02 + Vy) * Rx + (T02 + Vx) * Ry + Rx * Ry)

    def T(self, X, Y, dx=0.0, dy=0.0, a=None, b=None):
        """eq. 3: T = clamp(K (Sx + T0)(Sy + T0), 0, 1)."""
        Sx, Sy = self.series(X, Y, dx, dy, a, b)
        return np.clip(self.K * (Sx + self.T0) * (Sy + self.T0), 0.0, 1.0)

    def TR(self, T, T1, dx=0.0, dy=0.0, a=None, b=None):
        """eq. 9 of the filtered T at the footprint (model.md §5.5):
        aa_ramp=expect, the ramp's expectation over the removed variance
        sigma^2; widen, D widened by aa_widen, D' = sqrt(D^2 + k sigma^2)
        about the midpoint T1 + D/2; none, eq. 9 itself."""
        D, k = self.p["d"], self.p["aa_widen"]
        if self.p["aa_ramp"] == "expect":
            return ramp_expectation(T, T1, D,
                                    self.removed_variance(dx, dy, a, b))
        if self.p["aa_ramp"] == "none":
            return translucency(T, T1, D)
        if k > 0:
            Dw = math.sqrt(D * D + k * self.removed_variance(dx, dy, a, b))
            return np.clip(0.5 - (np.asarray(T, dtype=np.float64) - T1
                                  - D / 2) / Dw, 0.0, 1.0)
        return translucency(T, T1, D)


SIDEBANDS = 30  # model.md §5.2: |n| <= 30


def bessel_j(n, x):
    """J_n(x) = sum_k (-1)^k (x/2)^(2k+|n|) / (k! (|n|+k)!), and
    J_-n = (-1)^n J_n."""
    m = abs(n)
    term = (x / 2.0) ** m / math.factorial(m)
    total = term
    for k in range(1, 80):
        term *= -(x / 2.0) ** 2 / (k * (m + k))
        total += term
    return -total if n < 0 and m % 2 else total


def ramp_expectation(T, thr, D, s2):
    """aa_ramp=expect (model.md §5.5): 1 - (s/D)(G((T - thr)/s) -
    G((T - thr - D)/s)), G(z) = z Phi(z) + phi(z); s = 0 is eq. 9."""
    if not s2 > 0:
        return translucency(T, thr, D)
    s = math.sqrt(s2)
    erfc = np.frompyfunc(math.erfc, 1, 1)

    def G(z):
        # asarray: frompyfunc gives a Python float for a scalar z.
        Phi = 0.5 * np.asarray(erfc(-z / math.sqrt(2.0)), dtype=np.float64)
        return z * Phi + np.exp(-0.5 * z * z) / math.sqrt(2.0 * math.pi)
    z = (np.asarray(T, dtype=np.float64) - thr) / s
    return np.clip(1.0 - (s / D) * (G(z) - G(z - D / s)), 0.0, 1.0)


def bessel_j0(x):
    """J0(x) = sum_k (-1)^k (x/2)^(2k) / (k!)^2 (the series converges for
    every x; 60 terms are ample for the phases used)."""
    term, total, q = 1.0, 1.0, x * x / 4.0
    for k in range(1, 60):
        term *= -q / (k * k)
        total += term
    return total


def shade(Id, Is, It, a, t, s, sun=1.0, terms="all"):
    """eq. 8 under the sun's transmittance `sun` (SPEC §6.1):
    terms "all" (revision 2): I = (1-a)·S·((1-t)·((1-s)·Id + s·Is) + t·It) + a;
    terms "direct" (revision 1): S on Id and Is only."""
    if terms == "direct":
        return (1 - a) * ((1 - t) * ((1 - s) * Id * sun + s * Is * sun)
                          + t * It) + a
    return (1 - a) * sun * ((1 - t) * ((1 - s) * Id + s * Is) + t * It) + a


def translucency(T, T1, D):
    """eq. 9: TR = clamp(1 - (T - T1)/D, 0, 1)."""
    return np.clip(1.0 - (np.asarray(T, dtype=np.float64) - T1) / D, 0.0, 1.0)


# --------------------------------------------------------------------------
# model.md §8: the plane view
# --------------------------------------------------------------------------

def default_window(width, height):
    return (0.0, 0.0, width / height, 1.0)


def pixel_grid(width, height, window=None):
    """Pixel centres (X of shape (1, W), Y of shape (H, 1)) and (dx, dy)."""
    x0, y0, x1, y1 = window if window is not None else default_window(
        width, height)
    i = np.arange(width, dtype=np.float64)
    j = np.arange(height, dtype=np.float64)
    X = x0 + (i + 0.5) * (x1 - x0) / width
    Y = y0 + (j + 0.5) * (y1 - y0) / height
    dx = abs(x1 - x0) / width
    dy = abs(y1 - y0) / height
    return X[np.newaxis, :], Y[:, np.newaxis], dx, dy


def plane_image(width, height, params=None, window=None, T1=None):
    """The plug-in's image per the model: (T, TR), float64 arrays (H, W).

    Row 0 is the first scanline.  `T1` overrides the model's t1 (for
    `coverage`, whose T1 is solved by an implementation-defined estimator).
    """
    m = Model(params)
    X, Y, dx, dy = pixel_grid(width, height, window)
    T = m.T(X, Y, dx, dy)
    if T1 is None:
        T1 = m.p["t1"]
    # eq. 9 of the filtered T, as aa_ramp says (model.md §5.5).
    return T, m.TR(T, T1, dx, dy)


def parse_name(name):
    """Split a `gardner:` name into (width, height, window, params).

    Only the forms the tests use: ':'-separated pairs, and ',' followed by
    key= also separates.  Values stay strings except where the model needs
    numbers.
    """
    import re
    assert name.startswith("gardner:")
    body = name[len("gardner:"):]
    pieces = re.split(r":|,(?=[A-Za-z_][A-Za-z0-9_]*=)", body)
    width, height, window, params = 1024, 1024, None, {}
    for piece in pieces:
        if not piece.strip():
            continue
        k, v = piece.split("=", 1)
        k, v = k.strip(), v.strip()
        if k == "res":
            w, h = v.split("x")
            width, height = int(w), int(h)
        elif k == "window":
            window = tuple(float(c) for c in v.split(","))
        elif k in ("offset", "wind"):
            params[k] = tuple(float(c) for c in v.split(","))
        elif k in ("aa", "aa_phase", "aa_ramp"):
            params[k] = v
        elif k in ("terms", "t0") and v == "auto":
            params[k] = "auto"
        elif k in ("terms", "seed"):
            params[k] = int(v)
        else:
            params[k] = float(v)
    return width, height, window, params


def image_for_name(name, T1=None):
    """plane_image() for a `gardner:` name."""
    width, height, window, params = parse_name(name)
    params.pop("coverage", None)
    return plane_image(width, height, params, window, T1)
