// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Gardner's texture function, the "poor man's Fourier series" (model.md §3,
/// eq. 3-7), with its antialiasing by series truncation against the sample
/// footprint (model.md §5).

#include "gardner/params.h"

#include <glm/vec3.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gardner {

/// model.md §5.1: one pixel step in texture space.  `a` = ∂p/∂u and
/// `b` = ∂p/∂v span the pixel's parallelogram footprint (the box filter of
/// model.md §5.3 and `aa_phase=filter`); Δx = max(|a_x|, |b_x|) and
/// likewise Δy, Δz are the first revision's extents (`aa_phase=carson`).
/// Texture space is world space translated (model.md §3), so world-space
/// derivatives serve as they are.
struct Footprint {
    glm::dvec3 a { 0.0 }, b { 0.0 };
    double dx = 0, dy = 0, dz = 0;

    Footprint() = default;
    /// The footprint of extents Δx, Δy, Δz whose steps lie along the axes:
    /// a = (Δx, 0, Δz), b = (0, Δy, 0), so every axis-aligned frequency has
    /// the same (ω_u, ω_v) up to sign as under one axis-aligned box (the
    /// plane view's a = (Δx, 0, 0), b = (0, Δy, 0), model.md §5.6).
    Footprint(double dx_, double dy_, double dz_)
        : a(dx_, 0.0, dz_)
        , b(0.0, dy_, 0.0)
        , dx(dx_)
        , dy(dy_)
        , dz(dz_)
    {
    }
};

/// model.md §5.1 from the world-space derivatives of a surface point:
/// a = dP/du, b = dP/dv and their extents.
Footprint
footprint_from_derivatives(const glm::dvec3& dPdu, const glm::dvec3& dPdv);

/// model.md §5.3: the weight of a term whose phase rate is `rho` (radians per
/// pixel step) under `mode` with cutoff q = `aa_cutoff`; for `box` the
/// one-dimensional sinc(ρ/2) (`aa_phase=carson`).
double
aa_weight(AAMode mode, double aa_cutoff, double rho);

/// model.md §5.3: the weight of a sinusoid of texture-space angular
/// frequency `k` (radians per unit) over footprint `fp`, from its
/// pixel-space frequency (ω_u, ω_v) = (k·a, k·b) and ρ = max(|ω_u|, |ω_v|);
/// `box` is sinc(ω_u/2)·sinc(ω_v/2), the parallelogram's box filter
/// exactly.  Under `aa_phase=filter` every weight is this one.
double
aa_weight(AAMode mode, double aa_cutoff, const glm::dvec3& k,
          const Footprint& fp);

/// `aa_phase=filter` (model.md §5.2, revision 2): the weights of a term's
/// carrier and of its phase modulations, per series.  A phase-modulated sinusoid
/// is a carrier plus sidebands (Jacobi-Anger,
/// sin(a + β sin θ) = Σ_n J_n(β) sin(a + nθ)), and a filter longer than
/// the modulation's period keeps the carrier J₀(β)·sin a and removes only
/// the sidebands.  So each x-series term is
///     wcx_i · C_i · [gx_i·sin(A + PX_i) + (1 - gx_i)·J₀(phase)·sin A],
/// A = FX_i·x + ψx_i, with wcx_i = w((FX_i, 0, 0)), the carrier's own
/// frequency, and gx_i = w((0, FY_i/2, 0)), the modulation's (PX_i varies
/// along y), w the mode's weight of model.md §5.3 of that frequency over the
/// footprint (aa_weight() with a vector); the y series likewise with
/// (0, FY_i, 0) and (FX_i/2, 0, 0).  In 3-D eq. 7's zphase modulation,
/// shared by both series, is filtered the same way and independently
/// (gz_i = w((0, 0, FX_i/2)), J₀(zphase)):
/// the four products of (g, 1 - g) and (gz, 1 - gz).  With every weight 1
/// this is the model's series exactly.  A series stops at its first zero
/// carrier weight.
struct FilterWeights {
    double wcx[kAutoMaxTerms], gx[kAutoMaxTerms];
    double wcy[kAutoMaxTerms], gy[kAutoMaxTerms];
    double gz[kAutoMaxTerms];  ///< 1 in 2-D
    int nx = 0, ny = 0;
};

/// `aa_phase=sidebands` (model.md §5.2, revision 3): the most sidebands
/// per modulation and side, |n| <= kMaxSideband; J_n(β) below
/// kSidebandJ is left out (far below 5.2's tolerance of 2e-4 in T).
constexpr int kMaxSideband  = 30;
constexpr double kSidebandJ = 1e-9;
/// The sideband sums (texture_sidebands.cpp, the plane view's bulk path)
/// stop at the |n| past which Σ|J_n| over both sides is at most
/// kSidebandTail: a term's sum then errs by under 6e-6·C_i at the default
/// phases, T by under 5e-6 (5.2's tolerance is 2e-4), and evaluators that
/// sum the whole series in closed form (eq. 6/7, the small-footprint
/// polynomial) agree with those that truncate it to well within 5.7's
/// 1e-5.
constexpr double kSidebandTail = 1e-6;

/// The instruction sets of the packet evaluator (GardnerTexture::eval2d_packet()),
/// each a build of the same source: `Best` is the widest this CPU runs.
enum class PacketIsa { Best, SSE2, AVX2, AVX512 };

/// True when this CPU runs `isa` (SSE2 and Best always).
bool
packet_isa_supported(PacketIsa isa);

/// The instruction set a kernel runs on when asked for `isa`: `isa` itself
/// when this CPU runs it, else (and for Best) the widest it runs.
PacketIsa
packet_isa_resolve(PacketIsa isa);

/// "sse2", "avx2", "avx512f"; for Best, the name of the one it stands for.
const char*
packet_isa_name(PacketIsa isa);

/// The packet evaluator's bound on |T_packet - T_plain| and on the same
/// difference of the removed variance, under `aa=box` with
/// `aa_phase=filter` (every other combination is equal bit for bit): its
/// weights take the sinc of model.md §5.3 from a polynomial of its own
/// (absolute error below 1e-15), the plain path from std::sin, and T is
/// a sum of at most ΣC_i·(weight error), scaled by K(S + T0) < 1.  Over
/// 800 000 random samples the differences stayed below 4e-16 and no T
/// rounded to float differed.
constexpr double kPacketTolerance = 1e-14;

/// The texture function of one parameter set, with its per-term constants
/// precomputed.  Thread-safe: every method is const.
class GardnerTexture {
public:
    /// One term of the two series.  Frequencies and phases are kept in
    /// cycles (the model's radians divided by 2π) so that arguments can be
    /// reduced exactly in double before the sine is taken.
    struct Term {
        double fx;    ///< FX_i / 2π, cycles per unit (eq. 4)
        double fy;    ///< FY_i / 2π
        double C;     ///< C_i (eq. 5)
        double phix;  ///< φx_i / 2π, in PY_i (eq. 6)
        double phiy;  ///< φy_i / 2π, in PX_i
        double psix;  ///< ψx_i / 2π, in Sx, including evolve·time (model.md §4),
                      ///< reduced to [-1/2, 1/2] (the same angle mod 2π)
        double psiy;  ///< ψy_i / 2π, in Sy, likewise
    };

    /// Validate `params` (the ranges of set_param()) and build the texture;
    /// or say why not.
    static Expected<GardnerTexture> Create(const TextureParams& params);

    /// The terms the series may use: n, or 24 for `terms=auto`.
    const std::vector<Term>& terms() const { return m_terms; }
    double K() const { return m_K; }    ///< 1/(ΣC_i + T0)², eq. 3
    double T0() const { return m_T0; }  ///< contrast offset, resolved
    const TextureParams& params() const { return m_params; }

    /// World space to texture space: (X,Y,Z) - offset - wind·time.
    glm::dvec3 to_texture_space(const glm::dvec3& P) const;

    /// model.md §5.2-5.3, `aa_phase=carson`: the weights of the x and y
    /// series at footprint `fp`, from the extents Δx, Δy, Δz.
    /// Writes w^x_i for i < *nx and w^y_i for i < *ny, where *nx and *ny
    /// count the terms up to the first whose weight is 0 (the evaluator
    /// stops there).  `three_d` adds the zphase term of the rate.
    void weights(const Footprint& fp, bool three_d, double* wx, int* nx,
                 double* wy, int* ny) const;

    /// `aa_phase=filter`: the carrier and modulation weights at `fp`.
    void filter_weights(const Footprint& fp, bool three_d,
                        FilterWeights& w) const;
    /// `aa_phase=sidebands`: J_n(phase) for n in [-sidebands(), sidebands()],
    /// at Jn()[n + kMaxSideband]; Jzn() likewise of zphase.
    const double* Jn() const { return m_Jn + kMaxSideband; }
    const double* Jzn() const { return m_Jzn + kMaxSideband; }
    int sidebands() const { return m_N; }
    int zsidebands() const { return m_Nz; }
    double J0() const { return m_J0; }    ///< J₀(phase), eq. 6's carrier
    double J0z() const { return m_J0z; }  ///< J₀(zphase), eq. 7's

    /// The variance of T that the weights at `fp` remove, averaged over the
    /// terms they keep: with the removed variances Rx = Σ C_i²(1 - wx_i²)/2
    /// and Ry, and the kept ones Vx = Σ C_i² wx_i²/2 and Vy, the variance
    /// of K(Sx + T0)(Sy + T0) over the removed terms is
    /// K²·((T0² + Vy)·Rx + (T0² + Vx)·Ry + Rx·Ry).  0 where nothing is
    /// removed.  For `aa_widen` (shading.h).
    double removed_variance(const Footprint& fp, bool three_d) const;

    /// T on the sky plane at world (X, Y) (eq. 3-6).  With `removed`, also
    /// removed_variance(fp, false) from the same weights (bit for bit the
    /// same value, at the cost of one evaluation of the weights).
    double eval2d(double X, double Y, const Footprint& fp,
                  double* removed = nullptr) const;

    /// T on an ellipsoid surface at world point P (eq. 3-7); `removed` as
    /// for eval2d().
    double eval3d(const glm::dvec3& P, const Footprint& fp,
                  double* removed = nullptr) const;

    /// eval2d() of `n` samples, kPacketLanes at a time: T[k] =
    /// eval2d(X[k], Y[k], fp[k], &removed[k]) (`removed` may be null).
    /// Equal to eval2d() bit for bit but under `aa=box` with `aa_phase=filter`,
    /// where it is within kPacketTolerance (`aa_phase=carson` takes the
    /// plain path sample by sample, and so does `aa_phase=sidebands` for now).  A sample's value depends on the
    /// sample alone, not on n, its place in the arrays or the instruction
    /// set, so that tiles and threads cannot change a pixel.
    void eval2d_packet(const double* X, const double* Y, const Footprint* fp,
                       int n, double* T, double* removed = nullptr) const;

    /// eval3d() of `n` samples, as eval2d_packet().
    void eval3d_packet(const glm::dvec3* P, const Footprint* fp, int n,
                       double* T, double* removed = nullptr) const;

    /// eval2d_packet() (three_d false: X = P[k].x, Y = P[k].y) or
    /// eval3d_packet() on the instruction set `isa` (tests and gardner-bench
    /// compare them; one this CPU does not run stands for Best).
    void eval_packet(PacketIsa isa, bool three_d, const glm::dvec3* P,
                     const Footprint* fp, int n, double* T,
                     double* removed) const;

    /// Samples per packet: eight doubles, one AVX-512 register.
    static constexpr int kPacketLanes = 8;

    /// What was built: the resolved parameters and per-term constants.
    std::string to_string() const;

private:
    /// The two series at texture-space (x, y, z), weights given.
    double eval(const glm::dvec3& p, bool three_d, const double* wx, int nx,
                const double* wy, int ny) const;
    /// The same with `aa_phase=filter`'s weights.
    double eval_filtered(const glm::dvec3& p, bool three_d,
                         const FilterWeights& w) const;
    /// `aa_phase=sidebands`: T and, with `removed`, σ² of model.md §5.5
    /// (texture_sidebands.cpp), its full sums by `isa`'s build (every
    /// build gives the same bits).
    double eval_sidebands(const glm::dvec3& p, bool three_d,
                          const Footprint& fp, double* removed,
                          PacketIsa isa = PacketIsa::Best) const;
    /// removed_variance() from weights already computed.
    double removed_variance_of(const FilterWeights& w, bool three_d) const;
    double removed_variance_of(const double* wx, int nx, const double* wy,
                               int ny) const;
    /// Rx, Ry, Vx, Vy of removed_variance() from the kept fractions.
    double removed_variance_of(const double* kx, const double* ky) const;
    /// eval2d() and eval3d(); `isa` as eval_sidebands()'.
    double eval_at(const glm::dvec3& p, bool three_d, const Footprint& fp,
                   double* removed, PacketIsa isa = PacketIsa::Best) const;

    TextureParams m_params;
    std::vector<Term> m_terms;
    double m_K  = 1;
    double m_T0 = 0;
    double m_J0 = 1, m_J0z = 1;
    double m_Jn[2 * kMaxSideband + 1]  = {};
    double m_Jzn[2 * kMaxSideband + 1] = {};
    int m_N = 0, m_Nz = 0;    ///< the sideband sums' last n (kSidebandTail)
    int m_Ns = 0, m_Nzs = 0;  ///< the last n with |J_n| >= 1e-6
    /// texture_sidebands.cpp's taylor_bound(), 2-D and 3-D: for k = 6 and
    /// 8, (S1·S2)^(1/k), (A1_k·S2)^(1/k), (S1·A2_k)^(1/k), S = Σ_n |J_n|,
    /// A_k = Σ_n |J_n|·|n|^k of phase (1) and zphase (2; in 2-D S2 = 1,
    /// A2 = 0).
    double m_gate[2][6] = {};
};

}  // namespace gardner
