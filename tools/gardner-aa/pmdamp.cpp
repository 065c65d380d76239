// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "pmdamp.h"

#include "gardner/shading.h"
#include "gardner/util/math.h"

#include <algorithm>
#include <cmath>

namespace gardner::aa {

namespace {

/// One series' term: the carrier a (cycles), modulations β1·sin θ1 and
/// β2·sin θ2 (θ in cycles) with sideband weights g1, g2 and J_0(β1),
/// J_0(β2).
double
filtered_term(double a, double b1, double th1, double g1, double j1, double b2,
              double th2, double g2, double j2)
{
    constexpr double inv = 1 / kTwoPi;
    double s1 = b1 * sin2pi(th1) * inv, s2 = b2 * sin2pi(th2) * inv;
    double v = g1 * g2 * sin2pi(a + s1 + s2);
    if (g1 < 1)
        v += (1 - g1) * g2 * j1 * sin2pi(a + s2);
    if (g2 < 1)
        v += g1 * (1 - g2) * j2 * sin2pi(a + s1);
    if (g1 < 1 && g2 < 1)
        v += (1 - g1) * (1 - g2) * j1 * j2 * sin2pi(a);
    return v;
}

} // namespace

PhaseFilteredShader::PhaseFilteredShader(const GardnerTexture& texture,
                                         const Translucency& tr,
                                         const Widen& widen)
    : m_texture(texture)
    , m_tr(tr)
    , m_widen(widen)
    , m_J0(std::cyl_bessel_j(0.0, texture.params().phase))
    , m_J0z(std::cyl_bessel_j(0.0, texture.params().zphase))
{
}

double
PhaseFilteredShader::eval(const glm::dvec3& P, const Footprint& fp,
                          bool three_d, double* removed) const
{
    const TextureParams& prm = m_texture.params();
    const auto& terms        = m_texture.terms();
    const glm::dvec3 p       = m_texture.to_texture_space(P);
    const double beta = prm.phase, zbeta = three_d ? prm.zphase : 0.0;
    const double J0 = m_J0, J0z = three_d ? m_J0z : 1.0;
    auto w = [&](double rho) { return aa_weight(prm.aa, prm.aa_cutoff, rho); };
    double Sx = 0, Sy = 0, Vx = 0, Vy = 0, Rx = 0, Ry = 0;
    bool x_on = true, y_on = true;
    for (const auto& t : terms) {
        const double FX = kTwoPi * t.fx, FY = kTwoPi * t.fy;
        const double c2 = t.C * t.C / 2;
        // The zphase modulation (eq. 7) is shared by both series.
        double gz  = three_d ? w(FX / 2 * fp.dz) : 1.0;
        double thz = t.fx * (0.5 * p.z);
        auto kept  = [&](double wc, double g) {
            // Carrier J0² and sidebands (1 - J0²), each at its weight.
            double e1 = J0 * J0 + g * g * (1 - J0 * J0);
            double e2 = J0z * J0z + gz * gz * (1 - J0z * J0z);
            return wc * wc * e1 * e2;
        };
        double wcx = x_on ? w(FX * fp.dx) : 0.0;
        if (wcx == 0)
            x_on = false;
        double gx = w(FY / 2 * fp.dy); // PX_i varies along y (eq. 6)
        if (x_on)
            Sx += wcx * t.C
                  * filtered_term(t.fx * p.x + t.psix, beta,
                                  t.fy * (0.5 * p.y) + t.phiy, gx, J0, zbeta,
                                  thz, gz, J0z);
        double kx = x_on ? kept(wcx, gx) : 0.0;
        Vx += c2 * kx;
        Rx += c2 * (1 - kx);

        double wcy = y_on ? w(FY * fp.dy) : 0.0;
        if (wcy == 0)
            y_on = false;
        double gy = w(FX / 2 * fp.dx); // PY_i varies along x
        if (y_on)
            Sy += wcy * t.C
                  * filtered_term(t.fy * p.y + t.psiy, beta,
                                  t.fx * (0.5 * p.x) + t.phix, gy, J0, zbeta,
                                  thz, gz, J0z);
        double ky = y_on ? kept(wcy, gy) : 0.0;
        Vy += c2 * ky;
        Ry += c2 * (1 - ky);
    }
    const double K = m_texture.K(), T0 = m_texture.T0();
    if (removed)
        *removed
            = K * K * ((T0 * T0 + Vy) * Rx + (T0 * T0 + Vx) * Ry + Rx * Ry);
    return clamp01(K * (Sx + T0) * (Sy + T0)); // eq. 3
}

double
PhaseFilteredShader::translucency(double T, double thr, double removed) const
{
    const double D = m_tr.D;
    if (!m_widen.on)
        return std::clamp(1 - (T - thr) / D, 0.0, 1.0);
    Ramp r = widen_ramp({thr, thr, D}, m_widen.k, removed);
    return translucency_plane(T, r.T1, r.D);
}

void
PhaseFilteredShader::plane(const glm::dvec3& P, const glm::dvec3& dPdu,
                           const glm::dvec3& dPdv, double& T, double& TR) const
{
    double removed;
    T  = eval(P, footprint_from_derivatives(dPdu, dPdv), false, &removed);
    TR = translucency(T, m_tr.T1, removed);
}

void
PhaseFilteredShader::ellipsoid(const glm::dvec3& P, const glm::dvec3& dPdu,
                               const glm::dvec3& dPdv, double g, double& T,
                               double& TR) const
{
    double removed;
    T  = eval(P, footprint_from_derivatives(dPdu, dPdv), true, &removed);
    TR = translucency(T, m_tr.T1 + (m_tr.T2 - m_tr.T1) * (1 - g), removed);
}

} // namespace gardner::aa
