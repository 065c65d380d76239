// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/shading.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gardner {

double
solve_t1_for_coverage(const TextureParams& texture, double coverage)
{
    TextureParams p = texture;
    p.aa            = AAMode::None;
    auto tex        = GardnerTexture::Create(p);
    if (!tex)
        return 0;
    constexpr int kSide = 256, kCount = kSide * kSide;
    constexpr double kGolden = 0.61803398874989484820;  // (√5 - 1)/2
    const double wx = 8 / p.fx, wy = 8 / p.fy;
    std::vector<double> samples(kCount);
    for (int k = 0; k < kCount; ++k) {
        // Rank-1 lattice (k/N, frac(k·φ)): evenly spread in both axes.
        double u = (k + 0.5) / kCount;
        double v = (k + 0.5) * kGolden;
        v -= std::floor(v);
        samples[k] = tex->eval2d(u * wx, v * wy, Footprint {});
    }
    std::sort(samples.begin(), samples.end());
    double pos = std::clamp(1 - coverage, 0.0, 1.0) * (kCount - 1);
    int lo     = int(std::floor(pos));
    int hi     = std::min(lo + 1, kCount - 1);
    double f   = pos - lo;
    double T1  = samples[lo] * (1 - f) + samples[hi] * f;
    if (coverage >= 1)
        T1 = std::nextafter(samples[0], -HUGE_VAL);
    return T1;
}



double
ramp_expectation(double T, double thr, double D, double s2)
{
    if (!(s2 > 0))
        return std::clamp(1 - (T - thr) / D, 0.0, 1.0);  // eq. 9 / 11
    const double s = std::sqrt(s2);
    auto G         = [](double z) {  // z·Φ(z) + φ(z)
        constexpr double kInvSqrt2   = 0.70710678118654752440;
        constexpr double kInvSqrt2Pi = 0.39894228040143267794;
        return z * 0.5 * std::erfc(-z * kInvSqrt2)
               + kInvSqrt2Pi * std::exp(-0.5 * z * z);
    };
    double r = s / D * (G((T - thr) / s) - G((T - thr - D) / s));
    return std::clamp(1 - r, 0.0, 1.0);
}



double
filtered_translucency(double T, const Ramp& ramp, AARamp mode, double widen,
                      double sigma2, const LimbSample* limb)
{
    if (mode == AARamp::Expect) {
        if (!limb)
            return ramp_expectation(T, ramp.T1, ramp.D, sigma2);
        return ramp_expectation(
            T, ramp.T1 + (ramp.T2 - ramp.T1) * (1 - limb->g), ramp.D,
            ramp_variance(sigma2, ramp.T1, ramp.T2, limb->g_u, limb->g_v));
    }
    // aa_ramp=none is the unwidened ramp: widen_ramp() with k = 0.
    const Ramp r = widen_ramp(ramp, mode == AARamp::Widen ? widen : 0.0,
                              sigma2);
    if (!limb)
        return translucency_plane(T, r.T1, r.D);                 // eq. 9
    return translucency_ellipsoid(T, limb->g, r.T1, r.T2, r.D);  // eq. 11
}



double
resolve_t1(const TextureParams& texture, const TranslucencyParams& p)
{
    return p.coverage ? solve_t1_for_coverage(texture, *p.coverage) : p.t1;
}

}  // namespace gardner
