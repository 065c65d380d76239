// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// An experiment for the lead, not the SPEC: filtering eq. 6-7's phase
/// modulation instead of the whole term.
///
/// SPEC §5.2 counts a term's phase modulation in its rate (Carson's
/// bound), so at grazing angles, where Δy ≫ Δx, a term of the x series is
/// removed because its phase wobbles along y, although its carrier along x
/// is resolved.  But a phase-modulated sinusoid is a carrier plus sidebands
/// (Jacobi-Anger):
///     sin(a + β sin θ) = Σ_n J_n(β) sin(a + nθ),
/// and a box filter longer than the modulation's period keeps the carrier,
/// J_0(β) sin a, and removes only the sidebands.  So each term here is
///     w_c · C · [g · sin(a + β sin θ) + (1 - g) · J_0(β) · sin a]
/// with w_c = w(carrier rate) (FX_i·Δx for the x series, FY_i·Δy for the
/// y series) and g = w(modulation rate) (FY_i/2·Δy for PX_i, FX_i/2·Δx for
/// PY_i), w the mode's weight of SPEC §5.3.  The carrier term keeps the
/// mean of the whole modulated term, so g only moves energy out of the
/// sidebands.  In 3-D the zphase modulation (eq. 7, rate FX_i/2·Δz) is
/// filtered the same way, independently of the first: the four products of
/// (g, 1 - g) for the two modulations, each with its J_0.

#include "shaders.h"

namespace gardner::aa {

class PhaseFilteredShader final : public Shader {
public:
    PhaseFilteredShader(const GardnerTexture& texture, const Translucency& tr,
                        const Widen& widen = Widen());
    void plane(const glm::dvec3& P, const glm::dvec3& dPdu,
               const glm::dvec3& dPdv, double& T, double& TR) const override;
    void ellipsoid(const glm::dvec3& P, const glm::dvec3& dPdu,
                   const glm::dvec3& dPdv, double g, double& T,
                   double& TR) const override;

    /// T at world point P with footprint fp; the variance of T its weights
    /// removed (as removed_variance()) in *removed when not null.
    double eval(const glm::dvec3& P, const Footprint& fp, bool three_d,
                double* removed) const;

private:
    double translucency(double T, double thr, double removed) const;

    const GardnerTexture& m_texture;
    Translucency m_tr;
    Widen m_widen;
    double m_J0  = 1; ///< J_0(phase): the carrier left by eq. 6's modulation
    double m_J0z = 1; ///< J_0(zphase), eq. 7's
};

} // namespace gardner::aa
