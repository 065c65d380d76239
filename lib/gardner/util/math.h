// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Small numeric helpers shared by the model: angles measured in cycles,
/// smoothstep and sinc.  Everything here is branch-free so that g++ can
/// vectorise loops that call it at -O3 without -march=native.

#include <cmath>

namespace gardner {

constexpr double kPi    = 3.14159265358979323846;
constexpr double kTwoPi = 6.28318530717958647692;

/// Fractional part of `t` in cycles, in [-0.5, 0.5]: the argument reduction
/// that keeps sin accurate when t is large (model.md §3, coordinates to 1e5).
/// Rounds to the nearest integer by adding and subtracting 1.5·2⁵², exact
/// for |t| < 2⁵¹ (beyond that a double has no fraction left to keep) and
/// inline on baseline x86-64, where std::nearbyint is a library call.  The
/// ISO build (no -ffast-math, no contraction) keeps the two additions.
inline double
reduce_cycles(double t)
{
    constexpr double kRound = 6755399441055744.0;  // 1.5·2⁵²
    double n                = (t + kRound) - kRound;
    return t - n;
}

/// sin(2π·r) for r already reduced to [-0.5, 0.5].  The angle is folded to
/// [-π/2, π/2] and evaluated with the Taylor series to θ¹⁵ (error < 1e-12).
inline double
sin2pi_reduced(double r)
{
    // sin(π - θ) = sin θ: fold |r| > 1/4 back towards 0.
    double half = std::copysign(0.5, r);
    double u    = std::fabs(r) > 0.25 ? half - r : r;
    double x    = kTwoPi * u;
    double x2   = x * x;
    // Horner form of x - x³/3! + x⁵/5! - ... - x¹⁵/15!
    double p = -7.6471637318198164759e-13;
    p        = p * x2 + 1.6059043836821614599e-10;
    p        = p * x2 - 2.5052108385441718775e-8;
    p        = p * x2 + 2.7557319223985890653e-6;
    p        = p * x2 - 1.9841269841269841270e-4;
    p        = p * x2 + 8.3333333333333333333e-3;
    p        = p * x2 - 1.6666666666666666667e-1;
    return x + x * x2 * p;
}

/// sin(2π·t) for any t in cycles.
inline double
sin2pi(double t)
{
    return sin2pi_reduced(reduce_cycles(t));
}

/// cos(2π·t) = sin(2π·(t + 1/4)).
inline double
cos2pi(double t)
{
    return sin2pi_reduced(reduce_cycles(t + 0.25));
}

/// model.md §5.3: smoothstep(e0,e1,v) = t²(3-2t), t = clamp((v-e0)/(e1-e0),0,1).
inline double
smoothstep(double e0, double e1, double v)
{
    double t = (v - e0) / (e1 - e0);
    t        = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);  // inline, unlike fmin
    return t * t * (3.0 - 2.0 * t);
}

/// sin(x)/x, with its limit 1 at 0.
inline double
sinc(double x)
{
    return std::fabs(x) < 1e-8 ? 1.0 : std::sin(x) / x;
}

template<typename T>
inline T
clamp01(T v)
{
    return v < T(0) ? T(0) : (v > T(1) ? T(1) : v);
}

}  // namespace gardner
