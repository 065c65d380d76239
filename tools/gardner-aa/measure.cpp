// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "measure.h"

#include "fft.h"

#include <cmath>
#include <complex>
#include <limits>

namespace gardner::aa {

const char* const kBandNames[kBands] = { "near", "middle", "far", "horizon" };
const double kBandEdges[kBands - 1]  = { 1.0 / 32, 1.0 / 4, 2.0 };

namespace {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    constexpr double kPi  = 3.14159265358979323846;
}  // namespace

Band
band_of(double nu)
{
    int b = 0;
    while (b < kBands - 1 && nu >= kBandEdges[b])
        ++b;
    return Band(b);
}

int
Bins::bin(double x) const
{
    if (!(x > 0) || count <= 0)
        return -1;
    int k = int(std::floor(std::log(x / lo) / std::log(hi / lo) * count));
    return k < 0 || k >= count ? (x == hi ? count - 1 : -1) : k;
}

double
Bins::edge(int k) const
{
    return lo * std::pow(hi / lo, double(k) / count);
}

double
ChannelStats::rmse() const
{
    return n ? std::sqrt(sum2 / double(n)) : kNaN;
}

double
ChannelStats::band_rmse(int b) const
{
    return band_n[b] ? std::sqrt(band_sum2[b] / double(band_n[b])) : kNaN;
}

double
ChannelStats::alias_rms() const
{
    return has_alias && alias_weight > 0 ? std::sqrt(alias_power / alias_weight)
                                         : kNaN;
}

double
ChannelStats::mean_flicker() const
{
    return flicker_n ? flicker / double(flicker_n) : kNaN;
}

double
ChannelStats::mean_pop() const
{
    return pop_n ? pop / double(pop_n) : kNaN;
}

double
ChannelStats::mean_raw() const
{
    return flicker_n ? raw / double(flicker_n) : kNaN;
}

double
ChannelStats::mean_raw_ref() const
{
    return flicker_n ? raw_ref / double(flicker_n) : kNaN;
}

void
add_errors(Stats& st, const Frame& img, const Frame& ref, const Bins& bins)
{
    for (int c = 0; c < kChannels; ++c) {
        ChannelStats& cs = st[c];
        cs.profile_sum2.resize(size_t(bins.count), 0.0);
        cs.profile_n.resize(size_t(bins.count), 0);
        const auto& a = img.channel(c);
        const auto& b = ref.channel(c);
        for (size_t k = 0; k < ref.size(); ++k) {
            if (!ref.uniform[k])
                continue;
            double e  = double(a[k]) - double(b[k]);
            double e2 = e * e;
            cs.sum2 += e2;
            cs.max = std::max(cs.max, std::fabs(e));
            ++cs.n;
            int band = band_of(ref.nu[k]);
            cs.band_sum2[band] += e2;
            cs.band_max[band] = std::max(cs.band_max[band], std::fabs(e));
            ++cs.band_n[band];
            double x = bins.quantity == "nu" ? ref.nu[k] : ref.distance[k];
            int bin  = bins.bin(x);
            if (bin >= 0) {
                cs.profile_sum2[bin] += e2;
                ++cs.profile_n[bin];
            }
        }
    }
}

Status
add_alias(Stats& st, const Fine& m, const Supersampled& ref, int threads)
{
    const int W = m.width, H = m.height, s = m.s;
    const double inv = 1.0 / (double(ref.n) * ref.n);

    // Validity: the fine point and every block of its window saw one
    // surface.  The window of fine point (p, q) is blocks [p, p+s) ×
    // [q, q+s): one pixel, centred on it.
    std::vector<uint8_t> valid(size_t(W) * H, 0);
    int p0 = W, p1 = 0, q0 = H, q1 = 0;
    for (int q = 0; q < H; ++q)
        for (int p = 0; p < W; ++p) {
            size_t k = size_t(q) * W + p;
            int id   = m.id[k];
            bool ok  = id >= 0;
            for (int b = 0; b < s && ok; ++b)
                for (int a = 0; a < s && ok; ++a)
                    ok = ref.block_id[size_t(q + b) * ref.bw + (p + a)] == id;
            valid[k] = ok;
            if (ok) {
                p0 = std::min(p0, p);
                p1 = std::max(p1, p + 1);
                q0 = std::min(q0, q);
                q1 = std::max(q1, q + 1);
            }
        }
    if (p1 - p0 < 2 || q1 - q0 < 2)
        return {};
    // The transform covers the valid points' bounding box, under a Hann
    // window: for the planes that box is all valid (the sky's ends at the
    // horizon), so no edge of the mask leaks power across frequencies.
    // The ellipsoids' silhouettes are such edges: there the figure is an
    // upper bound.
    const int Wb = p1 - p0, Hb = q1 - q0;
    std::vector<double> wx(static_cast<size_t>(Wb)),
        wy(static_cast<size_t>(Hb));
    for (int p = 0; p < Wb; ++p)
        wx[p] = 0.5 - 0.5 * std::cos(2 * kPi * (p + 0.5) / Wb);
    for (int q = 0; q < Hb; ++q)
        wy[q] = 0.5 - 0.5 * std::cos(2 * kPi * (q + 0.5) / Hb);
    double weight = 0;
    for (int q = 0; q < Hb; ++q)
        for (int p = 0; p < Wb; ++p)
            if (valid[size_t(q + q0) * W + (p + p0)])
                weight += wx[p] * wx[p] * wy[q] * wy[q];

    std::vector<float> x(size_t(Wb) * Hb);
    std::vector<std::complex<float>> X;
    for (int c = 0; c < kChannels; ++c) {
        const std::vector<float>& blk = ref.block[c];
        for (int q = 0; q < Hb; ++q)
            for (int p = 0; p < Wb; ++p) {
                size_t k = size_t(q + q0) * W + (p + p0);
                size_t j = size_t(q) * Wb + p;
                if (!valid[k]) {
                    x[j] = 0;
                    continue;
                }
                double r = 0;
                for (int b = 0; b < s; ++b)
                    for (int a = 0; a < s; ++a)
                        r += blk[size_t(q + q0 + b) * ref.bw + (p + p0 + a)];
                x[j] = float((m.v[c][k] - r * inv) * wx[p] * wy[q]);
            }
        if (Status s = dft2d(x, Wb, Hb, X, threads); !s.ok())
            return s;
        double high = 0;
        for (int q = 0; q < Hb; ++q) {
            int kq    = q <= Hb / 2 ? q : q - Hb;   // signed frequency index
            bool hi_y = std::abs(kq) * 2 * s > Hb;  // |f| > 1/2 cycle/pixel
            for (int p = 0; p < Wb; ++p) {
                int kp = p <= Wb / 2 ? p : p - Wb;
                if (hi_y || std::abs(kp) * 2 * s > Wb) {
                    std::complex<double> v = X[size_t(q) * Wb + p];
                    high += std::norm(v);
                }
            }
        }
        // Parseval, the transform being unitary: Σ|X|² = Σ|x|²; the
        // window's Σw² over valid points turns the high band's windowed
        // energy into a mean square.
        st[c].alias_power += high;
        st[c].alias_weight += weight;
        st[c].has_alias = true;
    }
    return {};
}

void
FlickerMeter::add(Stats& st, const Frame& img, const Frame& ref)
{
    const size_t n = ref.size();
    if (m_frames > 0) {
        std::vector<uint8_t> valid(n);
        for (size_t k = 0; k < n; ++k)
            valid[k] = ref.uniform[k] && m_prev_ref.uniform[k];
        for (int c = 0; c < kChannels; ++c) {
            ChannelStats& cs = st[c];
            const auto &a0 = m_prev.channel(c), &a1 = img.channel(c);
            const auto &r0 = m_prev_ref.channel(c), &r1 = ref.channel(c);
            std::vector<float> delta(n, 0.f);
            for (size_t k = 0; k < n; ++k) {
                if (!valid[k])
                    continue;
                double dm = double(a1[k]) - a0[k], dr = double(r1[k]) - r0[k];
                delta[k] = float(dm - dr);
                cs.flicker += std::fabs(dm - dr);
                cs.raw += std::fabs(dm);
                cs.raw_ref += std::fabs(dr);
                ++cs.flicker_n;
                if (m_frames > 1 && m_delta_valid[k]) {
                    cs.pop += std::fabs(double(delta[k]) - m_delta[c][k]);
                    ++cs.pop_n;
                }
            }
            m_delta[c] = std::move(delta);
        }
        m_delta_valid = std::move(valid);
    }
    m_prev     = img;
    m_prev_ref = ref;
    ++m_frames;
}

}  // namespace gardner::aa
