// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/texture.h"

#include "gardner/util/hash.h"
#include "gardner/util/math.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

namespace gardner {

Footprint
footprint_from_derivatives(const glm::dvec3& dPdu, const glm::dvec3& dPdv)
{
    Footprint fp;
    fp.a  = dPdu;
    fp.b  = dPdv;
    fp.dx = std::max(std::fabs(dPdu.x), std::fabs(dPdv.x));
    fp.dy = std::max(std::fabs(dPdu.y), std::fabs(dPdv.y));
    fp.dz = std::max(std::fabs(dPdu.z), std::fabs(dPdv.z));
    return fp;
}



namespace {

    inline double weight(AAMode mode, double q, double rho)
    {
        switch (mode) {
        case AAMode::None: return 1.0;
        case AAMode::Truncate: return rho <= q * kPi ? 1.0 : 0.0;
        case AAMode::Fade: return 1.0 - smoothstep(q * kPi, 2 * q * kPi, rho);
        case AAMode::Box: return rho < kTwoPi * q ? sinc(rho / 2) : 0.0;
        }
        return 1.0;
    }

    /// model.md §5.3: the weight of a sinusoid of pixel-space frequency
    /// (ω_u, ω_v).
    inline double weight_of_omega(AAMode mode, double q, double wu, double wv)
    {
        double rho = std::max(std::fabs(wu), std::fabs(wv));
        if (mode != AAMode::Box)
            return weight(mode, q, rho);
        // The box filter of sin(k·p + c) over p + s·a + t·b, s, t in
        // [-1/2, 1/2]: sinc(ω_u/2)·sinc(ω_v/2).  Past 2π·q it stops, as the
        // one-dimensional box does.
        return rho < kTwoPi * q ? sinc(wu / 2) * sinc(wv / 2) : 0.0;
    }

    /// model.md §5.1, §5.3: the weight of the sinusoid of angular frequency k
    /// over the parallelogram spanned by a and b.
    inline double weight(AAMode mode, double q, const glm::dvec3& k,
                         const Footprint& fp)
    {
        return weight_of_omega(mode, q, glm::dot(k, fp.a), glm::dot(k, fp.b));
    }

}  // namespace



double
aa_weight(AAMode mode, double q, double rho)
{
    return weight(mode, q, rho);
}



double
aa_weight(AAMode mode, double q, const glm::dvec3& k, const Footprint& fp)
{
    return weight(mode, q, k, fp);
}



Expected<GardnerTexture>
GardnerTexture::Create(const TextureParams& params)
{
    ModelParams mp;
    mp.texture = params;
    if (Status s = validate(mp); !s.ok())
        return s;

    GardnerTexture tex;
    tex.m_params = params;
    bool is_auto = params.terms == 0;
    int n        = is_auto ? kAutoMaxTerms : params.terms;
    int n_K      = is_auto ? kAutoKTerms : params.terms;

    double sumC = 0;
    for (int i = 1; i <= n; ++i) {
        Term t;
        double scale = std::pow(params.lacunarity, i - 1);
        t.fx         = params.fx * scale;  // eq. 4: FX_i = 2π·fx·lac^(i-1)
        t.fy         = params.fy * scale;
        t.C          = params.c1 * std::pow(params.gain, i - 1);  // eq. 5
        if (i <= n_K)
            sumC += t.C;
        // model.md §3: seed 0 is the paper's texture, every phase 0.
        bool seeded = params.seed != 0;
        t.phix      = seeded
                          ? hash_to_unit(phase_hash(params.seed, i, PhaseSlot::PhiX))
                          : 0;
        t.phiy      = seeded
                          ? hash_to_unit(phase_hash(params.seed, i, PhaseSlot::PhiY))
                          : 0;
        t.psix      = seeded
                          ? hash_to_unit(phase_hash(params.seed, i, PhaseSlot::PsiX))
                          : 0;
        t.psiy      = seeded
                          ? hash_to_unit(phase_hash(params.seed, i, PhaseSlot::PsiY))
                          : 0;
        // model.md §4, implementation-defined rate: term i's ψ advance
        // evolve·time·lac^((i-1)/2) radians.  It grows more slowly than the
        // frequency (lac^(i-1)), so evolution is not a translation: small
        // detail changes faster than the large forms, as in real clouds.
        double advance = params.evolve * params.time
                         * std::pow(params.lacunarity, 0.5 * (i - 1)) / kTwoPi;
        t.psix = reduce_cycles(t.psix + advance);
        t.psiy = reduce_cycles(t.psiy + advance);
        tex.m_terms.push_back(t);
    }
    tex.m_T0 = params.t0 ? *params.t0 : sumC;  // t0 = auto: ΣC_i
    // aa_phase=filter's carriers (libstdc++'s C++17 special functions).
    tex.m_J0  = std::cyl_bessel_j(0.0, params.phase);
    tex.m_J0z = std::cyl_bessel_j(0.0, params.zphase);
    tex.m_K   = 1.0 / ((sumC + tex.m_T0) * (sumC + tex.m_T0));  // eq. 3
    // aa_phase=sidebands: J_n for |n| <= kMaxSideband, J_-n = (-1)^n J_n.
    auto bessels = [](double beta, double* J) {
        for (int k = 0; k <= kMaxSideband; ++k) {
            double j            = std::cyl_bessel_j(double(k), beta);
            J[kMaxSideband + k] = j;
            J[kMaxSideband - k] = k % 2 ? -j : j;
        }
    };
    bessels(params.phase, tex.m_Jn);
    bessels(params.zphase, tex.m_Jzn);
    // The last n whose J_n the small-footprint sum must fit (texture_sidebands.cpp).
    auto significant = [](const double* J) {
        int Ns = 0;
        for (int k = 0; k <= kMaxSideband; ++k)
            if (std::fabs(J[kMaxSideband + k]) >= 1e-6)
                Ns = k;
        return Ns;
    };
    tex.m_Ns  = significant(tex.m_Jn);
    tex.m_Nzs = significant(tex.m_Jzn);
    // The sideband sums' last n: the tail past it, both sides, within
    // kSidebandTail.
    auto tail_end = [](const double* J) {
        double tail = 0;
        int N       = kMaxSideband;
        while (N > 0
               && tail + 2 * std::fabs(J[kMaxSideband + N]) <= kSidebandTail)
            tail += 2 * std::fabs(J[kMaxSideband + N--]);
        return N;
    };
    tex.m_N  = tail_end(tex.m_Jn);
    tex.m_Nz = tail_end(tex.m_Jzn);
    // The small-footprint sum's Minkowski constants (texture.h, m_gate).
    auto moment = [](const double* J, int k) {
        double a = 0;
        for (int n = -kMaxSideband; n <= kMaxSideband; ++n)
            a += std::fabs(J[kMaxSideband + n]) * std::pow(std::abs(n), k);
        return a;
    };
    const double S1 = moment(tex.m_Jn, 0), S2 = moment(tex.m_Jzn, 0);
    for (int g = 0; g < 2; ++g) {
        const int k     = g == 0 ? 6 : 8;
        const double A1 = moment(tex.m_Jn, k), A2 = moment(tex.m_Jzn, k);
        tex.m_gate[0][3 * g]     = std::pow(S1, 1.0 / k);
        tex.m_gate[0][3 * g + 1] = std::pow(A1, 1.0 / k);
        tex.m_gate[1][3 * g]     = std::pow(S1 * S2, 1.0 / k);
        tex.m_gate[1][3 * g + 1] = std::pow(A1 * S2, 1.0 / k);
        tex.m_gate[1][3 * g + 2] = std::pow(S1 * A2, 1.0 / k);
    }
    // Each value is in range alone, but their products may not be: the
    // highest term's frequency fx·lacunarity^(n-1) and the amplitudes'
    // sum must stay finite, and K positive.
    for (size_t i = 0; i < tex.m_terms.size(); ++i) {
        const Term& t = tex.m_terms[i];
        if (!std::isfinite(t.fx) || !std::isfinite(t.fy)) {
            return Status::error(
                "key 'lacunarity': term " + std::to_string(i + 1)
                + "'s frequency fx·lacunarity^" + std::to_string(i)
                + " (or fy's) is not a finite number; expected "
                  "fx, fy and lacunarity whose products stay "
                  "below 1.8e308");
        }
    }
    // The rule: an accepted value never yields a non-finite pixel.  The
    // phase advance of model.md §4, the translation wind·time and the
    // texture coordinates of the origin times the highest frequency are
    // products of accepted values: each must stay finite (a sine of an
    // infinite argument is NaN).
    const Term& top          = tex.m_terms.back();
    const double f_max       = std::max(top.fx, top.fy);
    const double advance_max = params.evolve * params.time
                               * std::pow(params.lacunarity, 0.5 * (n - 1));
    const glm::dvec3 shift = params.offset + params.wind * params.time;
    std::string derived;
    if (!std::isfinite(advance_max))
        derived = "key 'evolve': the phase advance evolve·time·"
                  "lacunarity^((n-1)/2) (model.md §4) is not a finite "
                  "number; expected evolve and time whose product stays "
                  "below 1.8e308";
    for (int k = 0; k < 3 && derived.empty(); ++k) {
        if (!std::isfinite(params.wind[k] * params.time))
            derived = "key 'time': wind·time is not a finite number; "
                      "expected wind and time whose product stays below "
                      "1.8e308";
        else if (!std::isfinite(shift[k] * f_max))
            derived = "key 'offset': the texture coordinates offset + "
                      "wind·time times the highest frequency "
                      "fx·lacunarity^(n-1) are not finite; expected a "
                      "product below 1.8e308";
    }
    if (!derived.empty())
        return Status::error(derived);
    if (!(tex.m_K > 0) || !std::isfinite(tex.m_K))
        return Status::error("key 'c1': the amplitudes' sum ΣC_i + T0 is not "
                             "a positive finite number; expected c1 and t0 "
                             "whose sum over the terms stays finite");
    return tex;
}



glm::dvec3
GardnerTexture::to_texture_space(const glm::dvec3& P) const
{
    return P - m_params.offset - m_params.wind * m_params.time;
}



void
GardnerTexture::weights(const Footprint& fp, bool three_d, double* wx, int* nx,
                        double* wy, int* ny) const
{
    const double phase = m_params.phase, zphase = m_params.zphase;
    int n = int(m_terms.size());
    *nx = *ny   = n;
    bool x_done = false, y_done = false;
    for (int i = 0; i < n; ++i) {
        const Term& t = m_terms[i];
        double FX = kTwoPi * t.fx, FY = kTwoPi * t.fy;
        // model.md §5.2: the most each term's phase moves over one pixel step.
        double rho_x = FX * fp.dx + phase * (FY / 2) * fp.dy;
        double rho_y = FY * fp.dy + phase * (FX / 2) * fp.dx;
        if (three_d) {
            rho_x += zphase * (FX / 2) * fp.dz;
            rho_y += zphase * (FX / 2) * fp.dz;
        }
        if (!x_done) {
            wx[i] = weight(m_params.aa, m_params.aa_cutoff, rho_x);
            if (wx[i] == 0) {
                *nx    = i;
                x_done = true;
            }
        }
        if (!y_done) {
            wy[i] = weight(m_params.aa, m_params.aa_cutoff, rho_y);
            if (wy[i] == 0) {
                *ny    = i;
                y_done = true;
            }
        }
        if (x_done && y_done)
            break;
    }
}



double
GardnerTexture::eval(const glm::dvec3& p, bool three_d, const double* wx,
                     int nx, const double* wy, int ny) const
{
    // Term by term, as loops over the terms that g++ vectorises: the phase
    // terms of eq. 6 (and 7) first, then the sines of the two series.
    const double phase = m_params.phase, zphase = m_params.zphase;
    const int n   = std::max(nx, ny);
    const Term* t = m_terms.data();
    double PX[kAutoMaxTerms], PY[kAutoMaxTerms];
    for (int i = 0; i < n; ++i) {
        PX[i] = phase * sin2pi(t[i].fy * (0.5 * p.y) + t[i].phiy);  // eq. 6
        PY[i] = phase * sin2pi(t[i].fx * (0.5 * p.x) + t[i].phix);
    }
    if (three_d)
        for (int i = 0; i < n; ++i) {
            // eq. 7 as printed: both series take zphase·sin(FX_i·z/2).
            double Pz = zphase * sin2pi(t[i].fx * (0.5 * p.z));
            PX[i] += Pz;
            PY[i] += Pz;
        }
    constexpr double kInvTwoPi = 1.0 / kTwoPi;
    double Sx = 0, Sy = 0;
    for (int i = 0; i < nx; ++i)
        Sx += wx[i] * t[i].C
              * sin2pi(t[i].fx * p.x + PX[i] * kInvTwoPi + t[i].psix);
    for (int i = 0; i < ny; ++i)
        Sy += wy[i] * t[i].C
              * sin2pi(t[i].fy * p.y + PY[i] * kInvTwoPi + t[i].psiy);
    return clamp01(m_K * (Sx + m_T0) * (Sy + m_T0));  // eq. 3
}



void
GardnerTexture::filter_weights(const Footprint& fp, bool three_d,
                               FilterWeights& w) const
{
    // model.md §5.2: every weight is that of one sinusoid's frequency
    // vector over the footprint (§5.3).
    auto weight_of = [this, &fp](double kx, double ky, double kz) {
        return weight(m_params.aa, m_params.aa_cutoff, glm::dvec3(kx, ky, kz),
                      fp);
    };
    const int n = int(m_terms.size());
    w.nx = w.ny = n;
    bool x_done = false, y_done = false;
    for (int i = 0; i < n; ++i) {
        const Term& t = m_terms[i];
        double FX = kTwoPi * t.fx, FY = kTwoPi * t.fy;
        w.gz[i] = three_d ? weight_of(0, 0, FX / 2) : 1.0;  // eq. 7, along z
        if (!x_done) {
            w.wcx[i] = weight_of(FX, 0, 0);      // the carrier along x
            w.gx[i]  = weight_of(0, FY / 2, 0);  // PX_i varies along y
            if (w.wcx[i] == 0) {
                w.nx   = i;
                x_done = true;
            }
        }
        if (!y_done) {
            w.wcy[i] = weight_of(0, FY, 0);
            w.gy[i]  = weight_of(FX / 2, 0, 0);  // PY_i varies along x
            if (w.wcy[i] == 0) {
                w.ny   = i;
                y_done = true;
            }
        }
        if (x_done && y_done)
            break;
    }
}



namespace {

    /// One filtered term (cycles): carrier `a`, modulations m1 = β1·sin θ1 and
    /// m2 = β2·sin θ2 already in cycles, sideband weights g1, g2 and carriers
    /// J₀(β1), J₀(β2).
    double filtered_term(double a, double m1, double g1, double j1, double m2,
                         double g2, double j2)
    {
        double v = g1 * g2 * sin2pi(a + m1 + m2);
        if (g1 < 1)
            v += (1 - g1) * g2 * j1 * sin2pi(a + m2);
        if (g2 < 1)
            v += g1 * (1 - g2) * j2 * sin2pi(a + m1);
        if (g1 < 1 && g2 < 1)
            v += (1 - g1) * (1 - g2) * j1 * j2 * sin2pi(a);
        return v;
    }

}  // namespace



double
GardnerTexture::eval_filtered(const glm::dvec3& p, bool three_d,
                              const FilterWeights& w) const
{
    constexpr double kInvTwoPi = 1.0 / kTwoPi;
    const double phase = m_params.phase, zphase = m_params.zphase;
    const Term* t = m_terms.data();
    double Sx = 0, Sy = 0;
    for (int i = 0; i < std::max(w.nx, w.ny); ++i) {
        // eq. 7's modulation, shared by both series (0 in 2-D).
        double mz = three_d ? zphase * sin2pi(t[i].fx * (0.5 * p.z)) * kInvTwoPi
                            : 0.0;
        if (i < w.nx) {
            double mx = phase * sin2pi(t[i].fy * (0.5 * p.y) + t[i].phiy)
                        * kInvTwoPi;  // eq. 6, PX_i
            Sx += w.wcx[i] * t[i].C
                  * filtered_term(t[i].fx * p.x + t[i].psix, mx, w.gx[i], m_J0,
                                  mz, w.gz[i], m_J0z);
        }
        if (i < w.ny) {
            double my = phase * sin2pi(t[i].fx * (0.5 * p.x) + t[i].phix)
                        * kInvTwoPi;  // eq. 6, PY_i
            Sy += w.wcy[i] * t[i].C
                  * filtered_term(t[i].fy * p.y + t[i].psiy, my, w.gy[i], m_J0,
                                  mz, w.gz[i], m_J0z);
        }
    }
    return clamp01(m_K * (Sx + m_T0) * (Sy + m_T0));  // eq. 3
}



double
GardnerTexture::removed_variance_of(const FilterWeights& w, bool three_d) const
{
    // kx_i, ky_i: the fraction of term i's variance C_i²/2 that is kept.
    // The carrier keeps J₀² of a modulated term's power and the sidebands
    // 1 - J₀², each at its own weight (model.md §5.5): J₀² + g²(1 - J₀²),
    // written 1 - (1 - g²)(1 - J₀²) so that it is 1 exactly where g is.
    double kx[kAutoMaxTerms] = {}, ky[kAutoMaxTerms] = {};
    const double sj = 1 - m_J0 * m_J0, sjz = 1 - m_J0z * m_J0z;
    for (int i = 0; i < std::max(w.nx, w.ny); ++i) {
        double ez = three_d ? 1 - (1 - w.gz[i] * w.gz[i]) * sjz : 1.0;
        if (i < w.nx)
            kx[i] = w.wcx[i] * w.wcx[i] * ez
                    * (1 - (1 - w.gx[i] * w.gx[i]) * sj);
        if (i < w.ny)
            ky[i] = w.wcy[i] * w.wcy[i] * ez
                    * (1 - (1 - w.gy[i] * w.gy[i]) * sj);
    }
    return removed_variance_of(kx, ky);
}



double
GardnerTexture::removed_variance_of(const double* wx, int nx, const double* wy,
                                    int ny) const
{
    double kx[kAutoMaxTerms] = {}, ky[kAutoMaxTerms] = {};
    for (int i = 0; i < nx; ++i)
        kx[i] = wx[i] * wx[i];
    for (int i = 0; i < ny; ++i)
        ky[i] = wy[i] * wy[i];
    return removed_variance_of(kx, ky);
}



double
GardnerTexture::removed_variance_of(const double* kx, const double* ky) const
{
    double Rx = 0, Ry = 0, Vx = 0, Vy = 0;
    for (int i = 0; i < int(m_terms.size()); ++i) {
        double c2 = m_terms[i].C * m_terms[i].C / 2;  // a sinusoid's variance
        Vx += c2 * kx[i];
        Vy += c2 * ky[i];
        Rx += c2 * (1 - kx[i]);
        Ry += c2 * (1 - ky[i]);
    }
    double T02 = m_T0 * m_T0;
    return m_K * m_K * ((T02 + Vy) * Rx + (T02 + Vx) * Ry + Rx * Ry);
}



double
GardnerTexture::removed_variance(const Footprint& fp, bool three_d) const
{
    if (m_params.aa_phase == AAPhase::Sidebands
        && m_params.aa != AAMode::None) {
        double removed = 0;
        eval_sidebands(glm::dvec3(0.0), three_d, fp, &removed);
        return removed;
    }
    if (m_params.aa_phase == AAPhase::Filter) {
        FilterWeights w;
        filter_weights(fp, three_d, w);
        return removed_variance_of(w, three_d);
    }
    double wx[kAutoMaxTerms], wy[kAutoMaxTerms];
    int nx = 0, ny = 0;
    weights(fp, three_d, wx, &nx, wy, &ny);
    return removed_variance_of(wx, nx, wy, ny);
}



double
GardnerTexture::eval_at(const glm::dvec3& p, bool three_d, const Footprint& fp,
                        double* removed, PacketIsa isa) const
{
    // aa=none: every weight 1, the closed form of eq. 6/7 (below).
    if (m_params.aa_phase == AAPhase::Sidebands && m_params.aa != AAMode::None)
        return eval_sidebands(p, three_d, fp, removed, isa);
    if (m_params.aa_phase == AAPhase::Filter) {
        FilterWeights w;
        filter_weights(fp, three_d, w);
        if (removed)
            *removed = removed_variance_of(w, three_d);
        return eval_filtered(p, three_d, w);
    }
    double wx[kAutoMaxTerms], wy[kAutoMaxTerms];
    int nx, ny;
    weights(fp, three_d, wx, &nx, wy, &ny);
    if (removed)
        *removed = removed_variance_of(wx, nx, wy, ny);
    return eval(p, three_d, wx, nx, wy, ny);
}



double
GardnerTexture::eval2d(double X, double Y, const Footprint& fp,
                       double* removed) const
{
    return eval_at(to_texture_space({ X, Y, 0.0 }), false, fp, removed);
}



double
GardnerTexture::eval3d(const glm::dvec3& P, const Footprint& fp,
                       double* removed) const
{
    return eval_at(to_texture_space(P), true, fp, removed);
}



std::string
GardnerTexture::to_string() const
{
    ModelParams mp;
    mp.texture    = m_params;
    std::string s = "GardnerTexture[";
    for (auto& kv : param_strings(mp)) {
        if (kv.first == "ambient")
            break;  // texture keys come first in the model's order
        s += " " + kv.first + "=" + kv.second;
    }
    char buf[160];
    std::snprintf(buf, sizeof(buf), " K=%.9g T0=%.9g terms:", m_K, m_T0);
    s += buf;
    for (const Term& t : m_terms) {
        std::snprintf(buf, sizeof(buf), " (fx=%.9g fy=%.9g C=%.9g)", t.fx, t.fy,
                      t.C);
        s += buf;
    }
    return s + " ]";
}

}  // namespace gardner
