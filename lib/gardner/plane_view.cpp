// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/plane_view.h"

#include "gardner/shading.h"
#include "gardner/util/math.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gardner {

namespace {

    /// What the row kernel (plane_view_kernel.inc) needs of one row of a block.
    struct PlaneRowArgs {
        const float *sinA, *cosA, *sinPY, *cosPY;  ///< PlaneColumns' tables
        size_t cw;                                 ///< their stride
        size_t off;                                ///< the block's first column
        const float *a, *b, *c, *d;                ///< PlaneRows' coefficients
        float sy0;                                 ///< Sy's row constant
        int nx, ny;
        float K, T0, T1, invD;
        bool double_ramp;  ///< eq. 9 in double, with T1d and Dd
        double T1d, Dd;
    };

    using PlaneRowKernel = void (*)(const PlaneRowArgs&, int, float*, float*,
                                    float*, float*, std::ptrdiff_t);

}  // namespace

#define GARDNER_ISA_KERNEL "plane_view_kernel.inc"
#include "isa_builds.inc"
#undef GARDNER_ISA_KERNEL

namespace {

    /// The row kernel for `isa`, never one this CPU lacks.
    PlaneRowKernel row_kernel_of(PacketIsa isa)
    {
        switch (packet_isa_resolve(isa)) {
        case PacketIsa::AVX512: return avx512::plane_row;
        case PacketIsa::AVX2: return avx2::plane_row;
        default: return sse2::plane_row;
        }
    }

    /// One row by `kernel`, its TR then the ramp's expectation over
    /// N(T, s2) (model.md §5.6, aa_ramp=expect): the kernel's eq. 9 is that
    /// to 1e-18 where T is 9 s or more from both ends of the ramp, and
    /// ramp_expectation() is taken elsewhere.
    void expect_row(const PlaneRowArgs& r, PlaneRowKernel kernel, double T1,
                    double D, double s2, int w, float* sx, float* sy, float* T,
                    float* TR, std::ptrdiff_t xstride)
    {
        alignas(64) float t[PlaneView::kBlock], tr[PlaneView::kBlock];
        kernel(r, w, sx, sy, t, tr, 1);
        const double band = 9 * std::sqrt(s2);
        for (int k = 0; k < w; ++k) {
            const double tk = t[k];
            if (s2 > 0
                && (std::fabs(tk - T1) < band || std::fabs(tk - T1 - D) < band))
                tr[k] = float(ramp_expectation(tk, T1, D, s2));
            if (T)
                T[k * xstride] = t[k];
            if (TR)
                TR[k * xstride] = tr[k];
        }
    }

}  // namespace



PlaneView::PlaneView(const GardnerTexture& texture, double T1, double D,
                     int width, int height, const Window& window,
                     double aa_widen, AARamp aa_ramp)
    : m_texture(texture)
    , m_T1(T1)
    , m_D(D)
    , m_width(width)
    , m_height(height)
    , m_window(window)
{
    // model.md §5.6: a = (Δx, 0, 0), b = (0, Δy, 0).
    m_footprint = Footprint(std::fabs(window.x1 - window.x0) / width,
                            std::fabs(window.y1 - window.y0) / height, 0.0);
    // The footprint is the same at every pixel, and so are the weights.
    m_filter = texture.params().aa_phase == AAPhase::Filter;
    if (m_filter) {
        FilterWeights fw;
        texture.filter_weights(m_footprint, false, fw);
        m_nx = fw.nx;
        m_ny = fw.ny;
        for (int i = 0; i < kAutoMaxTerms; ++i) {
            m_wx[i] = i < m_nx ? fw.wcx[i] : 0;
            m_gx[i] = i < m_nx ? fw.gx[i] : 0;
            m_wy[i] = i < m_ny ? fw.wcy[i] : 0;
            m_gy[i] = i < m_ny ? fw.gy[i] : 0;
        }
    } else {
        texture.weights(m_footprint, false, m_wx, &m_nx, m_wy, &m_ny);
    }
    m_sidebands = texture.params().aa_phase == AAPhase::Sidebands
                  && texture.params().aa != AAMode::None;
    if (m_sidebands)
        sideband_weights();
    m_expect = aa_ramp == AARamp::Expect;
    if (m_expect)
        m_s2 = texture.removed_variance(m_footprint, false);
    if (aa_ramp != AARamp::Widen)
        aa_widen = 0;
    Ramp ramp      = widen_ramp(Ramp { T1, T1, D }, aa_widen,
                           aa_widen > 0
                                    ? texture.removed_variance(m_footprint, false)
                                    : 0.0);
    m_T1           = ramp.T1;
    m_D            = ramp.D;
    const double K = texture.K();
    if (!(K >= 1e-30 && K <= 1e30) && K > 0 && std::isfinite(K))
        m_scale = std::sqrt(K);
    const double aT1 = std::fabs(m_T1), aD = std::fabs(m_D);
    m_double_ramp = !(aT1 <= 1e30) || (aT1 != 0 && aT1 < 1e-30)
                    || !(aD >= 1e-30 && aD <= 1e30);
}



void
PlaneView::sideband_weights()
{
    // model.md §5.2 with a = (Δx, 0, 0), b = (0, Δy, 0): a sideband's weight
    // depends on the term and n alone, the same at every pixel.
    const GardnerTexture& tex = m_texture;
    const TextureParams& prm  = tex.params();
    const int N = tex.sidebands(), n = int(tex.terms().size());
    m_sb_stride = 2 * N + 1;
    m_wsx.assign(size_t(n) * m_sb_stride, 0.0);
    m_wsy.assign(size_t(n) * m_sb_stride, 0.0);
    m_nx = m_ny = n;
    bool x_on = true, y_on = true;
    for (int i = 0; i < n && (x_on || y_on); ++i) {
        const double FX = kTwoPi * tex.terms()[i].fx;
        const double FY = kTwoPi * tex.terms()[i].fy;
        // One series' weights; false where the series stops (§5.3).
        auto series = [&](const glm::dvec3& kc, const glm::dvec3& k1,
                          double* w) {
            if (prm.aa == AAMode::Truncate
                && aa_weight(prm.aa, prm.aa_cutoff, kc, m_footprint) == 0)
                return false;
            bool any = false;
            for (int k = -N; k <= N; ++k) {
                if (std::fabs(tex.Jn()[k]) < kSidebandJ)
                    continue;
                w[N + k] = aa_weight(prm.aa, prm.aa_cutoff, kc + double(k) * k1,
                                     m_footprint);
                any      = any || w[N + k] != 0;
            }
            return any;
        };
        double* wx = &m_wsx[size_t(i) * m_sb_stride];
        double* wy = &m_wsy[size_t(i) * m_sb_stride];
        if (x_on && !(x_on = series({ FX, 0, 0 }, { 0, FY / 2, 0 }, wx)))
            m_nx = i;
        if (y_on && !(y_on = series({ 0, FY, 0 }, { FX / 2, 0, 0 }, wy)))
            m_ny = i;
    }
}



void
PlaneView::sideband_phasor(int i, bool y, double theta, double& re,
                           double& im) const
{
    // Σ_n J_n·w_n·e^{inθ} (model.md §5.2): with every w_n 1 it is
    // e^{iβ sin θ}, eq. 6's cos PX + i sin PX.
    const int N     = m_texture.sidebands();
    const double* J = m_texture.Jn();
    const double* w = &(y ? m_wsy : m_wsx)[size_t(i) * m_sb_stride + N];
    // Past |θ| = 2⁵¹ cycles no fraction is left (reduce_cycles()): θ = 0.
    double r0       = reduce_cycles(theta);
    r0              = std::fabs(r0) <= 0.5 ? r0 : 0.0;
    const double c1 = cos2pi(r0), s1 = sin2pi_reduced(r0);
    double cr = 1, ci = 0;  // e^{inθ}
    re = J[0] * w[0];
    im = 0;
    for (int k = 1; k <= N; ++k) {
        const double r = cr * c1 - ci * s1;
        ci             = cr * s1 + ci * c1;
        cr             = r;
        // n = k and n = -k: J_-k·w_-k·e^{-ikθ}.
        const double jp = J[k] * w[k], jm = J[-k] * w[-k];
        re += (jp + jm) * cr;
        im += (jp - jm) * ci;
    }
}



double
PlaneView::x_center(int i) const
{
    return m_window.x0 + (i + 0.5) * (m_window.x1 - m_window.x0) / m_width;
}



double
PlaneView::y_center(int j) const
{
    return m_window.y0 + (j + 0.5) * (m_window.y1 - m_window.y0) / m_height;
}



double
PlaneView::plain_T(int i, int j) const
{
    return m_texture.eval2d(x_center(i), y_center(j), m_footprint);
}



double
PlaneView::plain_TR(int i, int j) const
{
    if (m_expect)
        return ramp_expectation(plain_T(i, j), m_T1, m_D, m_s2);
    return translucency_plane(plain_T(i, j), m_T1, m_D);
}



void
PlaneView::render(int xbegin, int xend, int ybegin, int yend, float* T,
                  float* TR, std::ptrdiff_t xstride,
                  std::ptrdiff_t ystride) const
{
    if (xend <= xbegin || yend <= ybegin)
        return;
    PlaneColumns cols;
    PlaneRows rows;
    columns(xbegin, xend, cols);
    this->rows(ybegin, yend, rows);
    render(cols, rows, xbegin, xend, ybegin, yend, T, TR, xstride, ystride);
}



void
PlaneView::columns(int begin, int end, PlaneColumns& out) const
{
    const int w        = std::max(0, end - begin);
    const auto& terms  = m_texture.terms();
    const double phase = m_texture.params().phase;
    const double shift = m_texture.to_texture_space(glm::dvec3(0.0)).x;
    const int nx = m_nx, ny = m_ny;
    out.begin = begin;
    out.end   = begin + w;
    out.sinA.resize(size_t(nx) * w);
    out.cosA.resize(size_t(nx) * w);
    out.sinPY.resize(size_t(ny) * w);
    out.cosPY.resize(size_t(ny) * w);
    // Term-major: sin/cos of A_i(x) (for Sx) and of PY_i(x) (for Sy).
    // Angles in cycles, reduced in double.
    for (int k = 0; k < w; ++k) {
        double x = x_center(begin + k) + shift;
        for (int i = 0; i < std::max(nx, ny); ++i) {
            const auto& t = terms[i];
            if (i < nx) {
                double a                    = reduce_cycles(t.fx * x + t.psix);
                out.sinA[size_t(i) * w + k] = float(sin2pi_reduced(a));
                out.cosA[size_t(i) * w + k] = float(cos2pi(a));
            }
            if (i < ny && m_sidebands) {
                double re, im;
                sideband_phasor(i, true, t.fx * x / 2 + t.phix, re, im);
                out.sinPY[size_t(i) * w + k] = float(im);
                out.cosPY[size_t(i) * w + k] = float(re);
            } else if (i < ny) {
                double PY = phase * sin2pi(t.fx * x / 2 + t.phix);  // eq. 6
                out.sinPY[size_t(i) * w + k] = float(std::sin(PY));
                out.cosPY[size_t(i) * w + k] = float(std::cos(PY));
            }
        }
    }
}



void
PlaneView::rows(int begin, int end, PlaneRows& out) const
{
    const int h        = std::max(0, end - begin);
    const auto& terms  = m_texture.terms();
    const double phase = m_texture.params().phase;
    const double shift = m_texture.to_texture_space(glm::dvec3(0.0)).y;
    const double J0    = m_texture.J0();
    const int nx = m_nx, ny = m_ny;
    out.begin = begin;
    out.end   = begin + h;
    out.coef.assign(size_t(h) * PlaneRows::kStride, 0.0f);
    for (int j = 0; j < h; ++j) {
        double y = y_center(begin + j) + shift;
        // Row coefficients: w·C·cos PX, w·C·sin PX, w·C·sin C, w·C·cos C.
        float* a = &out.coef[size_t(j) * PlaneRows::kStride];
        float* b = a + kAutoMaxTerms;
        float* c = b + kAutoMaxTerms;
        float* d = c + kAutoMaxTerms;
        // aa_phase=filter: the carrier's J₀ part of Sy has no column
        // dependence, a constant of the row.
        double sy0 = 0;
        for (int i = 0; i < std::max(nx, ny); ++i) {
            const auto& t = terms[i];
            if (i < nx && m_sidebands) {
                // C·Σ_n J_n·w_n·(cos nθ, sin nθ), θ = FY·y/2 + φy.
                double re, im;
                sideband_phasor(i, false, t.fy * y / 2 + t.phiy, re, im);
                a[i] = float(m_scale * t.C * re);
                b[i] = float(m_scale * t.C * im);
            } else if (i < nx) {
                double PX = phase * sin2pi(t.fy * y / 2 + t.phiy);  // eq. 6
                if (m_filter) {
                    // wc·C·[g·sin(A + PX) + (1 - g)·J₀·sin A] (texture.h).
                    double g = m_gx[i];
                    a[i]     = float(m_scale * m_wx[i] * t.C
                                 * (g * std::cos(PX) + (1 - g) * J0));
                    b[i] = float(m_scale * m_wx[i] * t.C * g * std::sin(PX));
                } else {
                    a[i] = float(m_scale * m_wx[i] * t.C * std::cos(PX));
                    b[i] = float(m_scale * m_wx[i] * t.C * std::sin(PX));
                }
            }
            if (i < ny) {
                double cy = reduce_cycles(t.fy * y + t.psiy);
                if (m_sidebands) {  // the weights are in the columns'
                    c[i] = float(m_scale * t.C * sin2pi_reduced(cy));
                    d[i] = float(m_scale * t.C * cos2pi(cy));
                } else if (m_filter) {
                    double g = m_gy[i], wc = m_wy[i] * t.C;
                    c[i] = float(m_scale * wc * g * sin2pi_reduced(cy));
                    d[i] = float(m_scale * wc * g * cos2pi(cy));
                    sy0 += wc * (1 - g) * J0 * sin2pi_reduced(cy);
                } else {
                    c[i] = float(m_scale * m_wy[i] * t.C * sin2pi_reduced(cy));
                    d[i] = float(m_scale * m_wy[i] * t.C * cos2pi(cy));
                }
            }
        }
        a[4 * kAutoMaxTerms] = float(m_scale * sy0);
    }
}



void
PlaneView::render(const PlaneColumns& cols, const PlaneRows& rows, int xbegin,
                  int xend, int ybegin, int yend, float* T, float* TR,
                  std::ptrdiff_t xstride, std::ptrdiff_t ystride) const
{
    if (xend <= xbegin || yend <= ybegin)
        return;
    const PlaneRowKernel row_kernel = row_kernel_of(m_isa);
    PlaneRowArgs r;
    r.sinA  = cols.sinA.data();
    r.cosA  = cols.cosA.data();
    r.sinPY = cols.sinPY.data();
    r.cosPY = cols.cosPY.data();
    r.cw    = size_t(cols.end - cols.begin);
    r.nx    = m_nx;
    r.ny    = m_ny;
    // m_scale is 1 for ordinary values: K and T0 are then those of eq. 3.
    r.K           = float(m_texture.K() / (m_scale * m_scale));
    r.T0          = float(m_scale * m_texture.T0());
    r.T1          = float(m_T1);
    r.invD        = float(1.0 / m_D);
    r.double_ramp = m_double_ramp;
    r.T1d         = m_T1;
    r.Dd          = m_D;
    // Blocks of kBlock columns keep a block's tables (4·n·kBlock floats) in
    // cache across the rows; each pixel's sums run over the terms in the
    // same order whatever the block, so the bits do not depend on it.
    alignas(64) float sx[kBlock], sy[kBlock];
    for (int x0 = xbegin; x0 < xend; x0 += kBlock) {
        const int w = std::min(kBlock, xend - x0);
        r.off       = size_t(x0 - cols.begin);
        for (int j = ybegin; j < yend; ++j) {
            r.a   = &rows.coef[size_t(j - rows.begin) * PlaneRows::kStride];
            r.b   = r.a + kAutoMaxTerms;
            r.c   = r.b + kAutoMaxTerms;
            r.d   = r.c + kAutoMaxTerms;
            r.sy0 = r.a[4 * kAutoMaxTerms];
            const std::ptrdiff_t at = std::ptrdiff_t(j - ybegin) * ystride
                                      + std::ptrdiff_t(x0 - xbegin) * xstride;
            if (m_expect)
                expect_row(r, row_kernel, m_T1, m_D, m_s2, w, sx, sy,
                           T ? T + at : nullptr, TR ? TR + at : nullptr,
                           xstride);
            else
                row_kernel(r, w, sx, sy, T ? T + at : nullptr,
                           TR ? TR + at : nullptr, xstride);
        }
    }
}

void
PlaneView::render_plain(int xbegin, int xend, int ybegin, int yend, float* T,
                        float* TR, std::ptrdiff_t xstride,
                        std::ptrdiff_t ystride) const
{
    for (int j = ybegin; j < yend; ++j)
        for (int i = xbegin; i < xend; ++i) {
            const std::ptrdiff_t at = std::ptrdiff_t(j - ybegin) * ystride
                                      + std::ptrdiff_t(i - xbegin) * xstride;
            const double t = plain_T(i, j);
            if (T)
                T[at] = float(t);
            if (TR)
                TR[at] = float(m_expect ? ramp_expectation(t, m_T1, m_D, m_s2)
                                        : translucency_plane(t, m_T1, m_D));
        }
}

}  // namespace gardner
