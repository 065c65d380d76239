// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The plane view (model.md §8): an image looking straight at the sky plane,
/// and its bulk evaluator.
///
/// The planar texture is separable.  PX_i depends only on y and PY_i only
/// on x (eq. 6), so with A_i(x) = FX_i·x + ψx_i and C_i(y) = FY_i·y + ψy_i,
///     sin(A_i + PX_i) = sin A_i · cos PX_i + cos A_i · sin PX_i,
///     sin(C_i + PY_i) = sin C_i · cos PY_i + cos C_i · sin PY_i.
/// The sines and cosines of A_i and PY_i are tabulated once per column and
/// those of C_i and PX_i once per row; each pixel is then a dot product of
/// 4·n terms, which g++ vectorises at -O3: plane_view.cpp builds that loop
/// for SSE2, AVX2 and AVX-512 and takes the best the CPU runs, with the
/// same bits from each.
/// A pixel's value depends only on its column and row, never on the region
/// rendered, so every tile layout gives the same bits.

#include "gardner/texture.h"

#include <cstddef>
#include <vector>

namespace gardner {

/// The column tables of a plane view for columns [begin, end): sin and cos
/// of A_i(x) and of PY_i(x), term-major with a stride of end - begin.  They
/// depend only on the view and the columns, so a host computes them once
/// and renders any rows and any sub-range of the columns from them.
struct PlaneColumns {
    int begin = 0, end = 0;
    std::vector<float> sinA, cosA, sinPY, cosPY;
    size_t bytes() const
    {
        return sizeof(float)
               * (sinA.size() + cosA.size() + sinPY.size() + cosPY.size());
    }
};

/// The row coefficients of a plane view for rows [begin, end): per row,
/// w·C·cos PX, w·C·sin PX, w·C·sin C, w·C·cos C (kAutoMaxTerms each) and
/// the row constant of Sy (aa_phase=filter's J₀ part; 0 otherwise).
struct PlaneRows {
    /// Floats per row.
    static constexpr int kStride = 4 * kAutoMaxTerms + 1;
    int begin = 0, end = 0;
    std::vector<float> coef;
    size_t bytes() const { return sizeof(float) * coef.size(); }
};

/// The part of the plane an image covers, in world units on the plane.
struct Window {
    double x0 = 0, y0 = 0, x1 = 1, y1 = 1;
};

class PlaneView {
public:
    /// A `width` × `height` image of `window`.  `T1` is the resolved
    /// threshold (resolve_t1()) and `D` the range of eq. 9, widened by
    /// `aa_widen` (shading.h, widen_ramp(); 0: eq. 9 as the model has it)
    /// under `aa_ramp=widen`; `aa_ramp=expect` (the default) is the ramp's expectation
    /// (ramp_expectation(), model.md §5.5) and ignores `aa_widen`.
    /// Under `aa_phase=sidebands` the sideband sums are separable: per row
    /// and per column, Σ_n J_n·w_n·(cos nθ, sin nθ) stand where eq. 6's
    /// cos PX, sin PX (and PY's) were.
    PlaneView(const GardnerTexture& texture, double T1, double D, int width,
              int height, const Window& window, double aa_widen = 0,
              AARamp aa_ramp = AARamp::Expect);

    /// model.md §8: x = x0 + (i + 0.5)·(x1 - x0)/W, y = y0 + (j + 0.5)·(y1 - y0)/H.
    double x_center(int i) const;
    double y_center(int j) const;
    /// model.md §8: Δx = |x1 - x0|/W, Δy = |y1 - y0|/H, Δz = 0, and
    /// (model.md §5.6) a = (Δx, 0, 0), b = (0, Δy, 0).
    Footprint footprint() const { return m_footprint; }

    /// T (It, eq. 3) and TR (eq. 9) for pixels [xbegin, xend) × [ybegin,
    /// yend), written to `T` and `TR` (either may be null) with strides in
    /// floats between pixels and between rows.  Pixel (xbegin, ybegin) goes
    /// to T[0].
    void render(int xbegin, int xend, int ybegin, int yend, float* T, float* TR,
                std::ptrdiff_t xstride, std::ptrdiff_t ystride) const;

    /// The column tables for columns [begin, end) and the row coefficients
    /// for rows [begin, end), as render() computes them.
    void columns(int begin, int end, PlaneColumns& out) const;
    void rows(int begin, int end, PlaneRows& out) const;
    /// render() from tables computed before: `cols` must cover [xbegin,
    /// xend) and `rows` [ybegin, yend).  The same bits as render(), with no
    /// transcendental function and no allocation: the work is the 4·n-term
    /// dot product per pixel, in blocks of kBlock columns on the stack.
    void render(const PlaneColumns& cols, const PlaneRows& rows, int xbegin,
                int xend, int ybegin, int yend, float* T, float* TR,
                std::ptrdiff_t xstride, std::ptrdiff_t ystride) const;
    static constexpr int kBlock = 256;

    /// The instruction set of render()'s per-pixel sums (PacketIsa::Best,
    /// the default: the best this CPU runs; one it lacks is Best).  Each
    /// performs the same IEEE operations on each pixel: no bit changes.
    void set_isa(PacketIsa isa) { m_isa = isa; }

    /// The plain path: one pixel through GardnerTexture::eval2d().
    double plain_T(int i, int j) const;
    double plain_TR(int i, int j) const;

    int width() const { return m_width; }
    int height() const { return m_height; }
    const GardnerTexture& texture() const { return m_texture; }

private:
    /// m_wsx, m_wsy, m_nx and m_ny under aa_phase=sidebands.
    void sideband_weights();
    /// Σ_n J_n·w_n·e^{inθ} of term i's x (or y) series at θ (cycles).
    void sideband_phasor(int i, bool y, double theta, double& re,
                         double& im) const;
    /// render() by the plain path, pixel by pixel.
    void render_plain(int xbegin, int xend, int ybegin, int yend, float* T,
                      float* TR, std::ptrdiff_t xstride,
                      std::ptrdiff_t ystride) const;

    const GardnerTexture& m_texture;
    double m_T1, m_D;
    int m_width, m_height;
    Window m_window;
    Footprint m_footprint;
    bool m_filter = false;  ///< aa_phase=filter: m_wx, m_wy are carriers'
    bool m_expect = false;  ///< aa_ramp=expect, with σ² = m_s2 (model.md §5.5)
    bool m_sidebands = false;  ///< aa_phase=sidebands (model.md §5.2)
    /// Under aa_phase=sidebands, term i's weight of sideband n at
    /// m_wsx[i·m_sb_stride + N + n] (x series) and m_wsy (y series).
    std::vector<double> m_wsx, m_wsy;
    int m_sb_stride            = 0;
    double m_s2                = 0;
    double m_gx[kAutoMaxTerms] = {}, m_gy[kAutoMaxTerms] = {};
    double m_wx[kAutoMaxTerms], m_wy[kAutoMaxTerms];
    int m_nx = 0, m_ny = 0;
    /// The bulk path's float range (model.md §3 eq. 3 is homogeneous: T =
    /// K·(Sx + T0)·(Sy + T0) with K = 1/(ΣC_i + T0)²).  For ordinary
    /// amplitudes m_scale is 1 and the float path is exactly the one it has
    /// always been; when 1/√K leaves [1e-15, 1e15] the amplitudes and T0 are
    /// scaled by m_scale = √K (so K becomes 1) and stay finite in float.
    double m_scale = 1;
    /// T1 or D outside [1e-30, 1e30] in magnitude: eq. 9 in double per pixel,
    /// as float would give inf·0.
    bool m_double_ramp = false;
    PacketIsa m_isa    = PacketIsa::Best;
};

}  // namespace gardner
