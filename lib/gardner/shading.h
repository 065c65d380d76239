// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Shading (model.md §6, eq. 8) and translucency (model.md §7, eq. 9 and 11).

#include "gardner/params.h"
#include "gardner/texture.h"

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>

namespace gardner {

/// eq. 8: I = (1-a)·((1-t)·((1-s)·Id + s·Is) + t·It) + a.
inline double
shade(const ShadingParams& p, double Id, double Is, double It)
{
    double a = p.ambient, t = p.texmix, s = p.specmix;
    return (1 - a) * ((1 - t) * ((1 - s) * Id + s * Is) + t * It) + a;
}

/// What a sun transmittance τ = exp(-σℓ) (`shadow_density`, model.md
/// §10.9) multiplies in eq. 8.
enum class ShadowTerms {
    Direct,        ///< Id and Is: the ambient and texture terms stay
    DirectTexture  ///< Id, Is and It: only the ambient term stays
};

/// eq. 8 under a sun transmittance `sun` in [0, 1] (model.md §10.9):
/// Direct: I = (1-a)·((1-t)·((1-s)·Id·τ + s·Is·τ) + t·It) + a;
/// DirectTexture: I = (1-a)·τ·((1-t)·((1-s)·Id + s·Is) + t·It) + a.
/// τ = 1 is eq. 8 for either.
inline double
shade_shadowed(const ShadingParams& p, double Id, double Is, double It,
               double sun, ShadowTerms terms)
{
    if (terms == ShadowTerms::Direct)
        return shade(p, Id * sun, Is * sun, It);
    double a = p.ambient, t = p.texmix, s = p.specmix;
    return (1 - a) * sun * ((1 - t) * ((1 - s) * Id + s * Is) + t * It) + a;
}

/// Lambert's Id = max(0, N·L).  N, L unit; L points towards the light.
inline double
lambert(const glm::dvec3& N, const glm::dvec3& L)
{
    return std::max(0.0, glm::dot(N, L));
}

/// Phong's Is = max(0, R·V)^shininess, R = L mirrored about N, V towards
/// the eye.  All unit vectors.
inline double
phong(const glm::dvec3& N, const glm::dvec3& L, const glm::dvec3& V,
      double shininess)
{
    glm::dvec3 R = 2.0 * glm::dot(N, L) * N - L;
    return std::pow(std::max(0.0, glm::dot(R, V)), shininess);
}

/// eq. 8 at a surface point with unit normal N, unit vector V towards the
/// eye and unit vector L towards the light: Lambert's Id, Phong's Is.
inline double
shade_surface(const ShadingParams& p, const glm::dvec3& N, const glm::dvec3& V,
              const glm::dvec3& L, double It)
{
    return shade(p, lambert(N, L), phong(N, L, V, p.shininess), It);
}

/// eq. 9, the sky plane: TR = clamp(1 - (It - T1)/D, 0, 1).
inline double
translucency_plane(double It, double T1, double D)
{
    return std::clamp(1 - (It - T1) / D, 0.0, 1.0);
}

/// eq. 11, an ellipsoid with normalised limb value g (1 at the centre of the
/// silhouette, 0 on the limb):
/// TR = clamp(1 - (It - T1 - (T2 - T1)·(1 - g))/D, 0, 1).
inline double
translucency_ellipsoid(double It, double g, double T1, double T2, double D)
{
    return std::clamp(1 - (It - T1 - (T2 - T1) * (1 - g)) / D, 0.0, 1.0);
}

/// The thresholds of eq. 9 and 11 as one ramp: TR falls from 1 at
/// T = threshold to 0 at threshold + D, the threshold T1 on a plane and
/// T1 + (T2 - T1)(1 - g) on an ellipsoid.
struct Ramp {
    double T1, T2, D;
};

/// `aa_widen` (model.md §5.5, default 12; k = 0 is eq. 9/11): where the weights have
/// replaced part of T by its mean, the ramp of the mean is not the mean
/// of the ramp, and eq. 9's threshold re-sharpens what the weights
/// smoothed.  A ramp of width D smoothed by a spread of variance σ² has
/// the slope variance of a ramp of width D' = sqrt(D² + 12σ²), so with
/// `k` = 12 the ramp is widened to D' = sqrt(D² + k·σ²) about its midpoint:
///     TR = clamp(1/2 - (It - T1 - D/2)/D', 0, 1) = clamp(1 - (It - T1')/D')
/// with T1' = T1 + (D - D')/2, and T2' likewise: the same eq. 9 and 11
/// with moved thresholds.  σ² is GardnerTexture::removed_variance().
/// k = 0 or σ² = 0 returns the ramp unchanged, bit for bit.
inline Ramp
widen_ramp(const Ramp& r, double k, double sigma2)
{
    if (!(k > 0) || !(sigma2 > 0))
        return r;
    // hypot and the product of square roots: D² or k·σ² may overflow for
    // accepted D and k (d = 1e200), and inf - inf would make TR NaN.
    double Dw    = std::hypot(r.D, std::sqrt(k) * std::sqrt(sigma2));
    double shift = (r.D - Dw) / 2;
    return Ramp { r.T1 + shift, r.T2 + shift, Dw };
}

/// `aa_ramp=expect` (model.md §5.5): eq. 9/11's TR = 1 - clamp((T - thr)/D,
/// 0, 1) averaged over a normal distribution of T about the filtered `T`
/// with variance `s2`:
///     TR = 1 - (s/D)·(G((T - thr)/s) - G((T - thr - D)/s)),
///     G(z) = z·Φ(z) + φ(z).
/// s2 = 0 is eq. 9/11 exactly.
double
ramp_expectation(double T, double thr, double D, double s2);

/// model.md §5.5, the variance of `aa_ramp=expect` on an ellipsoid: σ² and
/// the threshold's variation across the footprint, (T2 - T1)²(g_u² + g_v²)/12,
/// g_u and g_v the limb value's change per pixel step.
inline double
ramp_variance(double sigma2, double T1, double T2, double g_u, double g_v)
{
    return sigma2 + (T2 - T1) * (T2 - T1) * (g_u * g_u + g_v * g_v) / 12;
}

/// The limb value g at a sample and its change per pixel step (g_u, g_v),
/// which eq. 11's threshold follows across an ellipsoid's footprint.
struct LimbSample {
    double g = 1, g_u = 0, g_v = 0;
};

/// TR of a filtered texture value `T` under `mode` (model.md §5.5): eq. 9
/// on the plane (`limb` null), eq. 11 on an ellipsoid, `sigma2` the
/// variance the weights removed (GardnerTexture::removed_variance()) and
/// `widen` aa_widen (used by AARamp::Widen only).  What the sky view, the
/// plug-in and the scene renderer all make translucent.
double
filtered_translucency(double T, const Ramp& ramp, AARamp mode, double widen,
                      double sigma2, const LimbSample* limb = nullptr);

/// model.md §7 `coverage`: the T1 at which that fraction of the plane is not
/// fully transparent, i.e. P(T > T1) = coverage.  Implementation-defined
/// estimator: T is sampled without antialiasing (`aa=none`: the texture's
/// own distribution, not a band-limited view of it) at 256 × 256 points of a
/// rank-1 lattice with the golden-ratio generator, spread over a window of
/// 8 × 8 base periods (8/fx × 8/fy units) at the texture's origin; T1 is the
/// (1 - coverage) quantile of those samples (linear interpolation between
/// order statistics); coverage 1 puts T1 just below the smallest sample so
/// that every sample stays visible.  Deterministic: same parameters, same
/// T1.  When t0 < ΣC_i, T is clamped to 0 over part of the plane and a
/// coverage above the fraction where T > 0 cannot be reached: T1 is then
/// 0, and that fraction is what is covered.
double
solve_t1_for_coverage(const TextureParams& texture, double coverage);

/// T1 as the model uses it: solved from `coverage` when that is set,
/// otherwise `t1`.
double
resolve_t1(const TextureParams& texture, const TranslucencyParams& p);

}  // namespace gardner
