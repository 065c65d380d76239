// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// `aa_phase=sidebands` (model.md §5.2, revision 3) per sample: each term's
/// Jacobi-Anger sidebands, each weighted by its own wave vector, summed
/// within §5.2's tolerance by the cheapest of three ways:
///
/// * every significant sideband's weight 1 (`truncate`, `fade` below qπ):
///   eq. 6/7 itself, sin(c + β1 sin θ1 + β2 sin θ2);
/// * a small footprint (`box`, every significant sideband's |ω| below
///   the Taylor remainder's bound within kSmallTolerance): the weight's
///   Taylor polynomial in (n, m) to degree 4,
///   whose sums against J_n·e^{inθ} are the derivatives of e^{iβ sin θ}
///   (moment_phasors()), and the kept power κ from Σ n^k J_n² likewise;
/// * otherwise the sum itself (texture_sidebands_kernel.inc, vectorised
///   along n and built for each instruction set), over the sidebands below
///   the cutoff only (an interval of n per m) and up to |n|, |m| past which
///   the J's left out sum to kSidebandTail, the sines of each sideband's
///   phase and weight from tables in n and m made by rotation.

#include "gardner/texture.h"

#include "gardner/util/math.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <complex>

namespace gardner {

namespace {

    using cplx = std::complex<double>;

    /// The small-footprint sum's share of 5.2's tolerance, in T, for each
    /// term of each series: at most 48 of them (24 terms), 1e-4 in all.
    constexpr double kSmallTolerance = 2e-6;

    /// e^{2πi·t}, t in cycles.  Past |t| = 2⁵¹ a double holds no fraction
    /// of a cycle and reduce_cycles() none either: the angle is then 0, so
    /// that the rotations below stay on the unit circle.
    inline cplx phasor(double t)
    {
        double r = reduce_cycles(t);
        r        = std::fabs(r) <= 0.5 ? r : 0.0;
        return { sin2pi_reduced(reduce_cycles(r + 0.25)), sin2pi_reduced(r) };
    }

    /// One modulation of a term: its step (du, dv) in pixel-space frequency
    /// per sideband, θ (cycles), β, J_n at J[n] for |n| <= N, and the last
    /// significant n.
    struct Modulation {
        double du = 0, dv = 0, theta = 0, beta = 0;
        const double* J = nullptr;
        int N = 0, Ns = 0;
    };

    /// A term of one series: carrier (u0, v0) and phase c (cycles), two
    /// modulations (the second with N = 0, J = {1} in 2-D), the Minkowski
    /// constants of GardnerTexture::m_gate, and the error in the series'
    /// sum that kSmallTolerance allows this term.
    struct SeriesTerm {
        double u0, v0, c;
        Modulation m1, m2;
        const double* gate;
        double budget;
    };

    /// A bound on Σ_(n,m) |J_n·J_m|·|w - P| for the box weight w =
    /// sinc(u/2)·sinc(v/2) and P its Taylor polynomial of total degree 4
    /// (small_sum()).  With x = |u|/2, y = |v|/2, |w - P| <= 0.0016·(x⁶ +
    /// y⁶) + 1e-4·(x⁸ + y⁸): sinc's remainder x⁶/5040 (Lagrange) and the
    /// product's dropped x²y⁴/720 + x⁴y²/720 <= (x⁶ + y⁶)/720, the rest and
    /// P's growth where w is 0 (x >= π) under the x⁸ term.  Each sideband's
    /// x is at most a = (|u0| + |n|·|du1| + |m|·|du2|)/2, and by Minkowski's
    /// inequality Σ |J_n·J_m|·a^k <= (|u0|·g0 + |du1|·g1 + |du2|·g2)^k / 2^k,
    /// g the constants of m_gate for k = 6 (g[0..2]) and 8 (g[3..5]).
    double taylor_bound(const SeriesTerm& s)
    {
        const double* g = s.gate;
        auto power      = [&](double u0, double du1, double du2, int k) {
            const double a = 0.5
                             * (std::fabs(u0) * g[k] + std::fabs(du1) * g[k + 1]
                                + std::fabs(du2) * g[k + 2]);
            const double a2 = a * a, a6 = a2 * a2 * a2;
            return k == 0 ? a6 : a6 * a2;
        };
        return 0.0016
                   * (power(s.u0, s.m1.du, s.m2.du, 0)
                      + power(s.v0, s.m1.dv, s.m2.dv, 0))
               + 1e-4
                     * (power(s.u0, s.m1.du, s.m2.du, 3)
                        + power(s.v0, s.m1.dv, s.m2.dv, 3));
    }

    /// Polynomials in (n, m) of total degree <= 4: p[a][b] is n^a·m^b's.
    struct Poly {
        double p[5][5] = {};
    };

    /// The degree-2 square of u0 + du·n + dv·m.
    Poly square_linear(double u0, double du, double dv)
    {
        Poly s;
        s.p[0][0] = u0 * u0;
        s.p[1][0] = 2 * u0 * du;
        s.p[0][1] = 2 * u0 * dv;
        s.p[2][0] = du * du;
        s.p[1][1] = 2 * du * dv;
        s.p[0][2] = dv * dv;
        return s;
    }

    /// The product of two polynomials of degree <= 2.
    Poly multiply2(const Poly& x, const Poly& y)
    {
        Poly r;
        for (int a = 0; a <= 2; ++a)
            for (int b = 0; a + b <= 2; ++b)
                for (int c = 0; c <= 2; ++c)
                    for (int d = 0; c + d <= 2; ++d)
                        r.p[a + c][b + d] += x.p[a][b] * y.p[c][d];
        return r;
    }

    /// P_k(θ) with Σ_n n^k·J_n(β)·e^{inθ} = P_k·e^{iβ sin θ}, k = 0..4:
    /// P_(k+1) = f'·P_k - i·P_k', f = β sin θ (the k-th derivative of the
    /// generating function e^{iβ sin θ} = Σ J_n e^{inθ}, times (-i)^k).
    void moment_phasors(double beta, const cplx& e, cplx* P)
    {
        const double s = e.imag(), c = e.real();
        const double f1 = beta * c, f2 = -beta * s, f3 = -beta * c,
                     f4 = beta * s;
        P[0]            = 1.0;
        P[1]            = f1;
        P[2]            = cplx(f1 * f1, -f2);
        P[3]            = cplx(f1 * f1 * f1 - f3, -3 * f1 * f2);
        P[4]            = cplx(f1 * f1 * f1 * f1 - 4 * f1 * f3 - 3 * f2 * f2,
                               -(6 * f1 * f1 * f2 - f4));
    }

    /// Σ_n n^k·J_n(β)² for k = 0..4: 1, 0, β²/2, 0, 3β⁴/8 + β²/2.
    void power_moments(double beta, double* mu)
    {
        const double b2 = beta * beta;
        mu[0]           = 1;
        mu[1]           = 0;
        mu[2]           = b2 / 2;
        mu[3]           = 0;
        mu[4]           = 3 * b2 * b2 / 8 + b2 / 2;
    }

    /// The small-footprint way: w(n, m) = sinc(u/2)·sinc(v/2) to degree 4,
    /// 1 - (u² + v²)/24 + (u⁴ + v⁴)/1920 + u²v²/576, and
    /// w² = 1 - (u² + v²)/12 + (u⁴ + v⁴)/360 + u²v²/144.
    double small_sum(const SeriesTerm& s, bool three_d, double& kappa)
    {
        const Poly U2 = square_linear(s.u0, s.m1.du, s.m2.du);
        const Poly V2 = square_linear(s.v0, s.m1.dv, s.m2.dv);
        const Poly U4 = multiply2(U2, U2), V4 = multiply2(V2, V2);
        const Poly UV = multiply2(U2, V2);
        Poly W, W2;
        for (int a = 0; a <= 4; ++a)
            for (int b = 0; a + b <= 4; ++b) {
                const double d2 = U2.p[a][b] + V2.p[a][b];
                const double d4 = U4.p[a][b] + V4.p[a][b];
                W.p[a][b]       = -d2 / 24 + d4 / 1920 + UV.p[a][b] / 576;
                W2.p[a][b]      = -d2 / 12 + d4 / 360 + UV.p[a][b] / 144;
            }
        W.p[0][0] += 1;
        W2.p[0][0] += 1;
        const cplx e1 = phasor(s.m1.theta);
        cplx P1[5], P2[5]     = { 1.0, 0.0, 0.0, 0.0, 0.0 };
        double mu1[5], mu2[5] = { 1, 0, 0, 0, 0 };
        moment_phasors(s.m1.beta, e1, P1);
        power_moments(s.m1.beta, mu1);
        double mod  = s.m1.beta * e1.imag();
        const int B = three_d ? 4 : 0;
        if (three_d) {
            const cplx e2 = phasor(s.m2.theta);
            moment_phasors(s.m2.beta, e2, P2);
            power_moments(s.m2.beta, mu2);
            mod += s.m2.beta * e2.imag();
        }
        cplx sum  = 0.0;
        double k2 = 0;
        for (int a = 0; a <= 4; ++a)
            for (int b = 0; b <= B && a + b <= 4; ++b) {
                sum += W.p[a][b] * (P1[a] * P2[b]);
                k2 += W2.p[a][b] * mu1[a] * mu2[b];
            }
        kappa = std::clamp(k2, 0.0, 1.0);
        // e^{i(c + β1 sin θ1 + β2 sin θ2)}, whose imaginary part is eq. 6/7.
        return (phasor(s.c + mod / kTwoPi) * sum).imag();
    }

    /// The lanes of a row of the full sum: n = -N..N, padded to a whole
    /// number of the widest vector (8 doubles).
    constexpr int kGridLanes = (2 * kMaxSideband + 1 + 7) / 8 * 8;
    constexpr int kGridRows  = 2 * kMaxSideband + 1;

    /// One term's full sideband sum, laid out for sideband_grid_sum(): lane
    /// l is sideband n = l - N of the first modulation, row r one m of the
    /// second.  The sideband (n, m) has the pixel-space frequency
    /// (U_r + nu_l, V_r + nv_l), the weight's sines sin((U + n·du)/2) =
    /// sU·cu + cU·su (likewise v) and the phase's sine sC·ct + cC·st.
    struct SidebandGrid {
        AAMode mode;
        double q_pi, cut;
        int lanes, rows;
        double J[kGridLanes];                   ///< J_n(β1), 0 in the padding
        double nu[kGridLanes], nv[kGridLanes];  ///< n·du1, n·dv1
        double su[kGridLanes], cu[kGridLanes];  ///< sin, cos of n·du1/2
        double sv[kGridLanes], cv[kGridLanes];  ///< sin, cos of n·dv1/2
        double st[kGridLanes], ct[kGridLanes];  ///< sin, cos of n·θ1
        double Jm[kGridRows], U[kGridRows], V[kGridRows];
        double sU[kGridRows], cU[kGridRows], sV[kGridRows], cV[kGridRows];
        double sC[kGridRows], cC[kGridRows];     ///< sin, cos of c + m·θ2
        int first[kGridRows], last[kGridRows];   ///< the band's lanes
        double sum[kGridLanes], k2[kGridLanes];  ///< per lane, out
        long long any[kGridLanes];               ///< per lane, out
    };

}  // namespace

#define GARDNER_ISA_KERNEL "texture_sidebands_kernel.inc"
#include "isa_builds.inc"
#undef GARDNER_ISA_KERNEL

namespace {

    /// sideband_grid_sum() of `isa`'s build (the widest this CPU runs for
    /// Best); every build gives the same bits.
    void grid_sum(SidebandGrid& g, PacketIsa isa)
    {
        switch (packet_isa_resolve(isa)) {
        case PacketIsa::AVX512: avx512::sideband_grid_sum(g); break;
        case PacketIsa::AVX2: avx2::sideband_grid_sum(g); break;
        default: sse2::sideband_grid_sum(g); break;
        }
    }

    /// a·e, written out (std::complex's product checks for NaN).
    inline cplx times(const cplx& a, const cplx& e)
    {
        return { a.real() * e.real() - a.imag() * e.imag(),
                 a.real() * e.imag() + a.imag() * e.real() };
    }

    /// sin and cos of 2π·k·step for k = -N..N, at s[k + N] and c[k + N], by
    /// rotation outward from k = 0.
    void rotations(double step, int N, double* s, double* c)
    {
        const cplx e = phasor(step);
        cplx p       = 1.0;
        s[N] = 0, c[N] = 1;
        for (int k = 1; k <= N; ++k) {
            p        = times(p, e);
            s[N + k] = p.imag(), c[N + k] = p.real();
            s[N - k] = -p.imag(), c[N - k] = p.real();
        }
    }

    /// The n with |a + n·d| <= L (d may be 0), widened by one each side and
    /// clipped to [-N, N]; the caller checks each n exactly.
    bool band(double a, double d, double L, int N, int& lo, int& hi)
    {
        if (d == 0) {
            lo = -N, hi = N;
            return std::fabs(a) <= L;  // truncate keeps ρ = qπ (§5.3)
        }
        double x0 = (-L - a) / d, x1 = (L - a) / d;
        if (x0 > x1)
            std::swap(x0, x1);
        lo = int(std::max(double(-N), std::floor(x0)));
        hi = int(std::min(double(N), std::ceil(x1)));
        return lo <= hi;
    }

    /// Term i's Σ_n Σ_m J_n(β1)·J_m(β2)·w_(n,m)·sin(c + nθ1 + mθ2) (model.md
    /// §5.2) and its kept power κ = Σ J_n²·J_m²·w² (§5.5); `any` becomes
    /// whether some significant sideband's weight is not 0.
    double term_sum(AAMode mode, double q, const SeriesTerm& s, bool three_d,
                    PacketIsa isa, double& kappa, bool& any)
    {
        // Every significant sideband's largest |ω_u|, |ω_v|, and at least
        // the first's: the polynomial's coefficients must stay finite.
        const int N1s     = std::max(s.m1.Ns, 1);
        const int N2s     = three_d ? std::max(s.m2.Ns, 1) : 0;
        const double umax = std::fabs(s.u0) + N1s * std::fabs(s.m1.du)
                            + N2s * std::fabs(s.m2.du);
        const double vmax = std::fabs(s.v0) + N1s * std::fabs(s.m1.dv)
                            + N2s * std::fabs(s.m2.dv);
        // The moments of e^{iβ sin θ} are polynomials in β to β⁴: finite
        // for any β the sidebands hold (|n| <= kMaxSideband).
        if (mode == AAMode::Box && std::max(umax, vmax) < kTwoPi * q
            && s.m1.beta <= kMaxSideband && s.m2.beta <= kMaxSideband
            && taylor_bound(s) <= s.budget) {
            any = true;
            return small_sum(s, three_d, kappa);
        }
        if (mode != AAMode::Box && std::max(umax, vmax) <= q * kPi) {
            // Every weight 1: eq. 6/7 itself.
            any        = true;
            kappa      = 1;
            double mod = s.m1.beta * sin2pi(s.m1.theta);
            if (three_d)
                mod += s.m2.beta * sin2pi(s.m2.theta);
            return sin2pi(s.c + mod / kTwoPi);
        }
        // The sum itself, over the sidebands with ρ below the mode's cutoff.
        const double cut = mode == AAMode::Truncate
                               ? q * kPi
                               : (mode == AAMode::Fade ? 2 * q * kPi
                                                       : kTwoPi * q);
        const int N1 = s.m1.N, N2 = s.m2.N;
        // The rows m that can hold a sideband below the cutoff: |U_m| and
        // |V_m| below the cutoff plus the first modulation's widest reach.
        int m_lo, m_hi, v_lo, v_hi;
        if (!band(s.u0, s.m2.du, cut + N1 * std::fabs(s.m1.du), N2, m_lo, m_hi)
            || !band(s.v0, s.m2.dv, cut + N1 * std::fabs(s.m1.dv), N2, v_lo,
                     v_hi))
            return kappa = 0, 0.0;
        m_lo = std::max(m_lo, v_lo);
        m_hi = std::min(m_hi, v_hi);
        SidebandGrid g;
        g.mode  = mode;
        g.q_pi  = q * kPi;
        g.cut   = cut;
        g.lanes = (2 * N1 + 1 + 7) / 8 * 8;
        g.rows  = 0;
        // Each row's J_m, (U, V), band of lanes, and the sines of its
        // weights' half angles and of c + m·θ2, by rotation from m_lo's.
        const double t2 = reduce_cycles(s.m2.theta);
        cplx step_c, step_u, step_v;
        if (m_hi > m_lo) {
            step_c = phasor(t2);
            step_u = phasor(s.m2.du / (2 * kTwoPi));
            step_v = phasor(s.m2.dv / (2 * kTwoPi));
        }
        cplx pc = phasor(reduce_cycles(s.c) + m_lo * t2);
        cplx pu = phasor((s.u0 + m_lo * s.m2.du) / (2 * kTwoPi));
        cplx pv = phasor((s.v0 + m_lo * s.m2.dv) / (2 * kTwoPi));
        for (int m = m_lo; m <= m_hi; ++m) {
            if (m > m_lo) {
                pc = times(pc, step_c);
                pu = times(pu, step_u);
                pv = times(pv, step_v);
            }
            const double jm = s.m2.J[m];
            if (std::fabs(jm) < kSidebandJ)
                continue;
            const double U = s.u0 + m * s.m2.du, V = s.v0 + m * s.m2.dv;
            int lo_u, hi_u, lo_v, hi_v;
            if (!band(U, s.m1.du, cut, N1, lo_u, hi_u)
                || !band(V, s.m1.dv, cut, N1, lo_v, hi_v))
                continue;
            const int lo = std::max(lo_u, lo_v), hi = std::min(hi_u, hi_v);
            if (lo > hi)
                continue;
            const int r = g.rows++;
            g.Jm[r]     = jm;
            g.U[r]      = U;
            g.V[r]      = V;
            g.first[r]  = lo + N1;
            g.last[r]   = hi + N1;
            g.sC[r] = pc.imag(), g.cC[r] = pc.real();
            g.sU[r] = pu.imag(), g.cU[r] = pu.real();
            g.sV[r] = pv.imag(), g.cV[r] = pv.real();
        }
        if (g.rows == 0)
            return kappa = 0, 0.0;
        // The lanes: n·du1, n·dv1, and the rotations by n of θ1 and of the
        // weights' half angles (in cycles: ω/2 / 2π).
        for (int l = 0; l < g.lanes; ++l) {
            const int n = l - N1;
            g.J[l]      = n <= N1 ? s.m1.J[n] : 0.0;
            g.nu[l]     = n * s.m1.du;
            g.nv[l]     = n * s.m1.dv;
            g.sum[l] = g.k2[l] = 0;
            g.any[l]           = 0;
        }
        rotations(reduce_cycles(s.m1.theta), N1, g.st, g.ct);
        rotations(s.m1.du / (2 * kTwoPi), N1, g.su, g.cu);
        rotations(s.m1.dv / (2 * kTwoPi), N1, g.sv, g.cv);
        for (int l = 2 * N1 + 1; l < g.lanes; ++l)
            g.st[l] = g.ct[l] = g.su[l] = g.cu[l] = g.sv[l] = g.cv[l] = 0;
        grid_sum(g, isa);
        double sum = 0, k2 = 0;
        for (int l = 0; l < g.lanes; ++l) {
            sum += g.sum[l];
            k2 += g.k2[l];
            any = any || g.any[l] != 0;
        }
        kappa = std::min(k2, 1.0);
        return sum;
    }

}  // namespace



double
GardnerTexture::eval_sidebands(const glm::dvec3& p, bool three_d,
                               const Footprint& fp, double* removed,
                               PacketIsa isa) const
{
    // In 2-D there is no second modulation: one sideband m = 0, J = 1.
    static const double kOne = 1.0;
    const Term* t            = m_terms.data();
    const int n              = int(m_terms.size());
    double kx[kAutoMaxTerms] = {}, ky[kAutoMaxTerms] = {};
    double Sx = 0, Sy = 0;
    bool x_on = true, y_on = true;
    const double phase = m_params.phase, zphase = m_params.zphase;
    const double sqrt_K = std::sqrt(m_K);  // 1/(ΣC + T0): T's change per S
    for (int i = 0; i < n && (x_on || y_on); ++i) {
        const double FX = kTwoPi * t[i].fx, FY = kTwoPi * t[i].fy;
        // eq. 7's modulation θ2 = FX·z/2, k2 = (0, 0, FX/2), both series.
        Modulation m2;
        m2.J = &kOne;
        if (three_d) {
            m2.du    = (FX / 2) * fp.a.z;
            m2.dv    = (FX / 2) * fp.b.z;
            m2.theta = t[i].fx * (0.5 * p.z);
            m2.beta  = zphase;
            m2.J     = Jzn();
            m2.N     = m_Nz;
            m2.Ns    = m_Nzs;
        }
        // Truncate's carrier past its cut-off stops the series (§5.3); every
        // mode stops at a term whose weights are all 0.
        auto series = [&](double u0, double v0, double c, double du, double dv,
                          double th, double& kappa, bool& on) {
            if (m_params.aa == AAMode::Truncate
                && std::max(std::fabs(u0), std::fabs(v0))
                       > m_params.aa_cutoff * kPi) {
                on = false;
                return 0.0;
            }
            SeriesTerm s { u0,
                           v0,
                           c,
                           Modulation(),
                           m2,
                           m_gate[three_d],
                           kSmallTolerance / (t[i].C * sqrt_K) };
            s.m1.du    = du;
            s.m1.dv    = dv;
            s.m1.theta = th;
            s.m1.beta  = phase;
            s.m1.J     = Jn();
            s.m1.N     = m_N;
            s.m1.Ns    = m_Ns;
            bool any   = false;
            double v   = term_sum(m_params.aa, m_params.aa_cutoff, s, three_d,
                                  isa, kappa, any);
            on         = any;
            return v;
        };
        if (x_on)  // carrier (FX, 0, 0), eq. 6's θ1 = FY·y/2 + φy along y
            Sx += t[i].C
                  * series(FX * fp.a.x, FX * fp.b.x, t[i].fx * p.x + t[i].psix,
                           (FY / 2) * fp.a.y, (FY / 2) * fp.b.y,
                           t[i].fy * (0.5 * p.y) + t[i].phiy, kx[i], x_on);
        if (y_on)
            Sy += t[i].C
                  * series(FY * fp.a.y, FY * fp.b.y, t[i].fy * p.y + t[i].psiy,
                           (FX / 2) * fp.a.x, (FX / 2) * fp.b.x,
                           t[i].fx * (0.5 * p.x) + t[i].phix, ky[i], y_on);
    }
    if (removed)
        *removed = removed_variance_of(kx, ky);
    return clamp01(m_K * (Sx + m_T0) * (Sy + m_T0));  // eq. 3
}

}  // namespace gardner
