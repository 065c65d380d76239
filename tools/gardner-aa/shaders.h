// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// How a surface sample gets its texture T and translucency TR, the one
/// thing that differs between the renders gardner-aa compares:
///   GardnerShader        the series itself in one `aa` mode (model.md §5.3),
///                        made translucent by one `aa_ramp` (§5.6);
///   SidebandShader       the experiment box+sb;
///   TextureSystemShader  what a user would do instead: the texture baked
///                        over one period, made a MIP-mapped tiled texture
///                        by maketx's engine, filtered by OpenImageIO's
///                        TextureSystem from the same ray differentials.

#include "gardner/shading.h"
#include "gardner/status.h"
#include "gardner/texture.h"

#include <OpenImageIO/texture.h>

#include <glm/vec3.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gardner::aa {

/// The translucency constants of eq. 9 and 11: T1 resolved (resolve_t1()).
struct Translucency {
    double T1 = 0.25, T2 = 0.45, D = 0.25;
};

class Shader {
public:
    virtual ~Shader() = default;

    /// T (eq. 3) and TR (eq. 9) on the sky plane at world point P, whose
    /// derivatives per pixel step are dPdu and dPdv.
    virtual void plane(const glm::dvec3& P, const glm::dvec3& dPdu,
                       const glm::dvec3& dPdv, double& T, double& TR) const = 0;

    /// T (eq. 3, 7) and TR (eq. 11) on an ellipsoid: the limb value g and
    /// its change per pixel step, as the renderer computes them (model.md
    /// §7.1, §5.6).
    virtual void ellipsoid(const glm::dvec3& P, const glm::dvec3& dPdu,
                           const glm::dvec3& dPdv, const LimbSample& limb,
                           double& T, double& TR) const = 0;

    /// plane() at n samples (arrays of n); one call per row or block of
    /// samples lets a shader evaluate them together.  Each sample's T and
    /// TR are plane()'s at that sample alone, whatever n and its place.
    virtual void plane_batch(int n, const glm::dvec3* P, const glm::dvec3* dPdu,
                             const glm::dvec3* dPdv, double* T,
                             double* TR) const
    {
        for (int k = 0; k < n; ++k)
            plane(P[k], dPdu[k], dPdv[k], T[k], TR[k]);
    }

    /// ellipsoid() at n samples, as plane_batch().
    virtual void ellipsoid_batch(int n, const glm::dvec3* P,
                                 const glm::dvec3* dPdu, const glm::dvec3* dPdv,
                                 const LimbSample* limb, double* T,
                                 double* TR) const
    {
        for (int k = 0; k < n; ++k)
            ellipsoid(P[k], dPdu[k], dPdv[k], limb[k], T[k], TR[k]);
    }

    /// False when ellipsoid() cannot be served (a 2-D texture file).
    virtual bool serves_ellipsoids() const { return true; }
};

/// How a row makes its filtered T translucent: the model's `aa_ramp` and
/// `aa_widen` (model.md §5.6), through the library's
/// filtered_translucency(), as the plug-in and the renderer do.
struct RampKeys {
    AARamp aa_ramp  = AARamp::Expect;
    double aa_widen = 12;  ///< AARamp::Widen only
    /// AARamp::Expect on ellipsoids: false leaves eq. 11's threshold
    /// variation (T2 - T1)²(g_u² + g_v²)/12 out of s², σ² alone (the
    /// experiment box+erf, as it was measured against revision 2).
    bool limb_term = true;
};

/// The RampKeys of the model's keys.
inline RampKeys
ramp_keys(const TranslucencyParams& p)
{
    return { p.aa_ramp, p.aa_widen, true };
}

class GardnerShader final : public Shader {
public:
    GardnerShader(const GardnerTexture& texture, const Translucency& tr,
                  const RampKeys& ramp = RampKeys())
        : m_texture(texture)
        , m_tr(tr)
        , m_ramp(ramp)
    {
    }
    void plane(const glm::dvec3& P, const glm::dvec3& dPdu,
               const glm::dvec3& dPdv, double& T, double& TR) const override;
    void ellipsoid(const glm::dvec3& P, const glm::dvec3& dPdu,
                   const glm::dvec3& dPdv, const LimbSample& limb, double& T,
                   double& TR) const override;
    /// The library's packet evaluator (GardnerTexture::eval2d_packet()):
    /// plane()'s values within kPacketTolerance, bit for bit but under
    /// aa=box.
    void plane_batch(int n, const glm::dvec3* P, const glm::dvec3* dPdu,
                     const glm::dvec3* dPdv, double* T,
                     double* TR) const override;
    /// GardnerTexture::eval3d_packet(), as plane_batch().
    void ellipsoid_batch(int n, const glm::dvec3* P, const glm::dvec3* dPdu,
                         const glm::dvec3* dPdv, const LimbSample* limb,
                         double* T, double* TR) const override;

private:
    /// Whether TR needs σ², the variance the weights removed.
    bool wants_sigma2() const
    {
        return m_ramp.aa_ramp == AARamp::Expect
               || (m_ramp.aa_ramp == AARamp::Widen && m_ramp.aa_widen > 0);
    }
    /// filtered_translucency(): eq. 9 (`limb` null) or eq. 11 under the
    /// row's aa_ramp, σ² the removed variance at the sample's footprint.
    double translucency(double T, double sigma2, const LimbSample* limb) const;

    const GardnerTexture& m_texture;
    Translucency m_tr;
    RampKeys m_ramp;
};

/// An experiment (`--sidebands`): each term of eq. 6/7 expanded by
/// Jacobi-Anger into its sidebands J_n(phase)·J_m(zphase)·sin(c + n·θ +
/// m·θz), each weighted by the box filter of its own wave vector (carrier
/// + n·modulation + m·zphase modulation) over the footprint,
/// sinc(ω_u/2)·sinc(ω_v/2) with no cut-off, |n|, |m| up to 8: the exact box
/// filter of every term, at some 300 sines a term.  T only; TR is eq. 9/11
/// widened (`aa_widen`, revision 2's ramp) by the removed variance of
/// `texture`, revision 2's box (aa_phase=filter): the experiment as it was
/// measured against revision 2, which revision 3 made the model.
class SidebandShader final : public Shader {
public:
    SidebandShader(const GardnerTexture& texture, const Translucency& tr,
                   double widen_k);
    void plane(const glm::dvec3& P, const glm::dvec3& dPdu,
               const glm::dvec3& dPdv, double& T, double& TR) const override;
    void ellipsoid(const glm::dvec3& P, const glm::dvec3& dPdu,
                   const glm::dvec3& dPdv, const LimbSample& limb, double& T,
                   double& TR) const override;

private:
    double eval(const glm::dvec3& P, const Footprint& fp, bool three_d) const;
    const GardnerTexture& m_texture;
    Translucency m_tr;
    double m_k;
    static constexpr int kN = 8;
    double m_J[2 * kN + 1], m_Jz[2 * kN + 1];  ///< J_n, n = -kN..kN
};

/// The smallest P > 0 over which the planar texture repeats exactly, or
/// nothing.  Every sinusoid of eq. 3-6, including the half-frequency phase
/// terms, completes whole cycles over P when fx·P and fy·P are even
/// integers and the lacunarity is an integer; P = 2k/fx for the first
/// k in 1..64 that makes fy·P even.
std::optional<double>
texture_period(const TextureParams& p);

/// Texels per period for a bake that resolves the planar texture: four
/// per cycle of its highest frequency, 2·max(fx_n, fy_n)·(1 + phase/2)
/// (eq. 6's phase modulation widens each term, the product of eq. 3 adds
/// the two series' frequencies), as a power of two, at most `max_side`.
int
bake_resolution(const GardnerTexture& texture, double period, int max_side);

/// The sky plane over [0, P]² baked into `path`: the plane view (model.md §8)
/// at N × N, channels T and TR, through ImageBufAlgo::make_texture with
/// maketx's defaults (box filter for the MIP levels, tiles 64 × 64) and
/// periodic wrap, float texels.  `texture` should be the default aa=fade:
/// at this resolution it keeps every term the bake resolves.  maketx's
/// failure if it fails.
Status
bake_texture(const GardnerTexture& texture, const Translucency& tr,
             double period, int N, const std::string& path);

/// A texture file made by bake_texture() through one TextureSystem.
class TextureSystemShader final : public Shader {
public:
    /// `mipmode` TextureOpt::MipModeTrilinear or MipModeAniso; `ts` must
    /// outlive the shader.  World (X, Y) looks up (s, t) = (X, Y)/P with
    /// periodic wrap; derivatives per pixel step are dP/du and dP/dv over P.
    TextureSystemShader(OIIO::TextureSystem* ts, const std::string& path,
                        double period, OIIO::TextureOpt::MipMode mipmode);
    void plane(const glm::dvec3& P, const glm::dvec3& dPdu,
               const glm::dvec3& dPdv, double& T, double& TR) const override;
    void ellipsoid(const glm::dvec3&, const glm::dvec3&, const glm::dvec3&,
                   const LimbSample&, double& T, double& TR) const override
    {
        T  = 0;
        TR = 1;
    }
    bool serves_ellipsoids() const override { return false; }
    /// OpenImageIO's error, if a lookup failed.
    std::string error() const;

private:
    OIIO::TextureSystem* m_ts;
    OIIO::TextureSystem::TextureHandle* m_handle;
    double m_period;
    OIIO::TextureOpt m_opt;
};

}  // namespace gardner::aa
