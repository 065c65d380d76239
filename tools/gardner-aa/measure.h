// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The measurements of one render against the reference, accumulated over
/// frames: RMSE and maximum error over the image and per band, the aliased
/// energy from a 2-D FFT, the flicker of a frame sequence, and the error
/// profile against distance for the plot.

#include "sampling.h"

#include "gardner/status.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gardner::aa {

/// Distance bands by the footprint in base periods, ν (Sample::nu): how
/// far a sample is in the only sense aliasing knows.  With lacunarity 2
/// and 6 terms, near keeps every term below Nyquist except the last one or
/// two, middle loses the upper half of the series, far all but the base
/// terms, and at the horizon even the base period is under a pixel.
enum Band { kNear, kMiddle, kFar, kHorizon, kBands };
extern const char* const kBandNames[kBands];
extern const double kBandEdges[kBands - 1];  ///< 1/32, 1/4, 2
Band
band_of(double nu);

/// Logarithmic bins of a positive quantity (distance, or ν), for the plot.
struct Bins {
    std::string quantity;  ///< "distance" or "nu"
    double lo = 1, hi = 2;
    int count = 0;
    int bin(double x) const;
    double edge(int k) const;
};

struct ChannelStats {
    double sum2 = 0, max = 0;
    int64_t n = 0;
    std::array<double, kBands> band_sum2 {}, band_max {};
    std::array<int64_t, kBands> band_n {};
    double alias_power = 0, alias_weight = 0;  ///< see add_alias()
    bool has_alias = false;
    double flicker = 0, raw = 0, raw_ref = 0;  ///< sums, see FlickerMeter
    int64_t flicker_n = 0;
    double pop        = 0;
    int64_t pop_n     = 0;
    std::vector<double> profile_sum2;
    std::vector<int64_t> profile_n;

    double rmse() const;
    double band_rmse(int b) const;
    double alias_rms() const;     ///< NaN when not measured
    double mean_flicker() const;  ///< NaN when not measured
    double mean_raw() const;
    double mean_raw_ref() const;
    double mean_pop() const;  ///< NaN when not measured
};

/// The three channels of one render.
using Stats = std::array<ChannelStats, kChannels>;

/// Errors of `img` against the reference over the pixels whose reference
/// samples all saw one surface (ref.uniform), by band of ref.nu, and into
/// `bins` by ref.distance or ref.nu.
void
add_errors(Stats& st, const Frame& img, const Frame& ref, const Bins& bins);

/// Aliased energy: e = m - r on the fine grid, m the signal the 1-spp
/// render samples (render_fine()) and r the reference's box filter of one
/// pixel centred on each fine point (block sums of `ref`), weighted by a
/// Hann window and set to 0 where the window saw more than one surface;
/// the 2-D FFT's power at frequencies above the image's Nyquist
/// (|f| > 1/2 cycle per pixel on either axis), as a mean square over the
/// valid points.  That is the part of the 1-spp error the sampler folds
/// down from above Nyquist; alias_rms() is its square root.  The FFT is
/// dft2d()'s, on at most `threads` threads; its failure if it fails.
Status
add_alias(Stats& st, const Fine& m, const Supersampled& ref, int threads);

/// Flicker of a frame sequence, fed one frame (and its reference) at a
/// time.  With Δ = this frame - the previous one per pixel:
///   flicker  mean |Δ_render - Δ_reference|: change the reference does not
///            have (the metric);
///   raw      mean |Δ_render|, and raw_ref, mean |Δ_reference|;
///   pop      mean |(Δ_render - Δ_reference) - the same a frame earlier|:
///            the error's second difference in time, which a change spread
///            over frames keeps small and a jump (truncation switching a
///            term off) does not;
/// over pixels every reference frame involved measures.
class FlickerMeter {
public:
    void add(Stats& st, const Frame& img, const Frame& ref);

private:
    int m_frames = 0;
    Frame m_prev, m_prev_ref;
    std::array<std::vector<float>, kChannels> m_delta;  ///< last Δ error
    std::vector<uint8_t> m_delta_valid;
};

}  // namespace gardner::aa
