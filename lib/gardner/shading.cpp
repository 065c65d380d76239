// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/shading.h"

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
resolve_t1(const TextureParams& texture, const TranslucencyParams& p)
{
    return p.coverage ? solve_t1_for_coverage(texture, *p.coverage) : p.t1;
}

}  // namespace gardner
