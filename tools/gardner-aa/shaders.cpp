// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "shaders.h"

#include "gardner/plane_view.h"
#include "gardner/shading.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace gardner::aa {

double
GardnerShader::translucency(double T, double sigma2,
                            const LimbSample* limb) const
{
    // model.md §5.6, the library's: eq. 9 or 11 under the row's aa_ramp.
    LimbSample l;
    if (limb) {
        l = *limb;
        if (!m_ramp.limb_term)
            l.g_u = l.g_v = 0;  // s² = σ² alone
    }
    return filtered_translucency(T, { m_tr.T1, m_tr.T2, m_tr.D },
                                 m_ramp.aa_ramp, m_ramp.aa_widen, sigma2,
                                 limb ? &l : nullptr);
}

void
GardnerShader::plane(const glm::dvec3& P, const glm::dvec3& dPdu,
                     const glm::dvec3& dPdv, double& T, double& TR) const
{
    Footprint fp = footprint_from_derivatives(dPdu, dPdv);
    double s2    = 0;  // σ² from the same weights, as the library's views
    T  = m_texture.eval2d(P.x, P.y, fp, wants_sigma2() ? &s2 : nullptr);
    TR = translucency(T, s2, nullptr);
}

void
GardnerShader::ellipsoid(const glm::dvec3& P, const glm::dvec3& dPdu,
                         const glm::dvec3& dPdv, const LimbSample& limb,
                         double& T, double& TR) const
{
    Footprint fp = footprint_from_derivatives(dPdu, dPdv);
    double s2    = 0;
    T            = m_texture.eval3d(P, fp, wants_sigma2() ? &s2 : nullptr);
    TR           = translucency(T, s2, &limb);
}

void
GardnerShader::plane_batch(int n, const glm::dvec3* P, const glm::dvec3* dPdu,
                           const glm::dvec3* dPdv, double* T, double* TR) const
{
    thread_local std::vector<Footprint> fp;
    thread_local std::vector<double> s2;
    fp.resize(size_t(n));
    s2.assign(size_t(n), 0.0);
    for (int k = 0; k < n; ++k)
        fp[k] = footprint_from_derivatives(dPdu[k], dPdv[k]);
    // eval2d_packet's arrays of X and Y, here from P (z ignored, as plane()).
    thread_local std::vector<double> X, Y;
    X.resize(size_t(n));
    Y.resize(size_t(n));
    for (int k = 0; k < n; ++k)
        X[k] = P[k].x, Y[k] = P[k].y;
    m_texture.eval2d_packet(X.data(), Y.data(), fp.data(), n, T,
                            wants_sigma2() ? s2.data() : nullptr);
    for (int k = 0; k < n; ++k)
        TR[k] = translucency(T[k], s2[k], nullptr);
}

void
GardnerShader::ellipsoid_batch(int n, const glm::dvec3* P,
                               const glm::dvec3* dPdu, const glm::dvec3* dPdv,
                               const LimbSample* limb, double* T,
                               double* TR) const
{
    thread_local std::vector<Footprint> fp;
    thread_local std::vector<double> s2;
    fp.resize(size_t(n));
    s2.assign(size_t(n), 0.0);
    for (int k = 0; k < n; ++k)
        fp[k] = footprint_from_derivatives(dPdu[k], dPdv[k]);
    m_texture.eval3d_packet(P, fp.data(), n, T,
                            wants_sigma2() ? s2.data() : nullptr);
    for (int k = 0; k < n; ++k)
        TR[k] = translucency(T[k], s2[k], &limb[k]);
}

SidebandShader::SidebandShader(const GardnerTexture& texture,
                               const Translucency& tr, double widen_k)
    : m_texture(texture)
    , m_tr(tr)
    , m_k(widen_k)
{
    for (int n = -kN; n <= kN; ++n) {
        double sign = (n < 0 && (-n) % 2) ? -1.0 : 1.0;  // J_-n = (-1)^n J_n
        m_J[n + kN] = sign
                      * std::cyl_bessel_j(double(std::abs(n)),
                                          texture.params().phase);
        m_Jz[n + kN] = sign
                       * std::cyl_bessel_j(double(std::abs(n)),
                                           texture.params().zphase);
    }
}

double
SidebandShader::eval(const glm::dvec3& P, const Footprint& fp,
                     bool three_d) const
{
    constexpr double kTwoPi = 6.283185307179586476925;
    auto sinc               = [](double v) {
        return std::fabs(v) < 1e-8 ? 1.0 : std::sin(v) / v;
    };
    auto box = [&](const glm::dvec3& k) {
        return sinc(glm::dot(k, fp.a) / 2) * sinc(glm::dot(k, fp.b) / 2);
    };
    const glm::dvec3 p = m_texture.to_texture_space(P);
    const int nz       = three_d ? kN : 0;
    double Sx = 0, Sy = 0;
    for (const auto& t : m_texture.terms()) {
        const double FX = kTwoPi * t.fx, FY = kTwoPi * t.fy;
        const double thz = FX * p.z / 2;  // eq. 7's modulation, along z
        for (int axis = 0; axis < 2; ++axis) {
            // x series: carrier along x, eq. 6's modulation along y.
            glm::dvec3 kc = axis == 0 ? glm::dvec3(FX, 0, 0)
                                      : glm::dvec3(0, FY, 0);
            glm::dvec3 km = axis == 0 ? glm::dvec3(0, FY / 2, 0)
                                      : glm::dvec3(FX / 2, 0, 0);
            glm::dvec3 kz(0, 0, FX / 2);
            double c   = axis == 0 ? FX * p.x + kTwoPi * t.psix
                                   : FY * p.y + kTwoPi * t.psiy;
            double th  = axis == 0 ? FY * p.y / 2 + kTwoPi * t.phiy
                                   : FX * p.x / 2 + kTwoPi * t.phix;
            double sum = 0;
            for (int n = -kN; n <= kN; ++n)
                for (int m = -nz; m <= nz; ++m) {
                    double j = m_J[n + kN] * (three_d ? m_Jz[m + kN] : 1.0);
                    if (std::fabs(j) < 1e-12)
                        continue;
                    sum += j * box(kc + double(n) * km + double(m) * kz)
                           * std::sin(c + n * th + m * thz);
                }
            (axis == 0 ? Sx : Sy) += t.C * sum;
        }
    }
    double T = m_texture.K() * (Sx + m_texture.T0()) * (Sy + m_texture.T0());
    return std::clamp(T, 0.0, 1.0);  // eq. 3
}

void
SidebandShader::plane(const glm::dvec3& P, const glm::dvec3& dPdu,
                      const glm::dvec3& dPdv, double& T, double& TR) const
{
    Footprint fp = footprint_from_derivatives(dPdu, dPdv);
    T            = eval(P, fp, false);
    Ramp r       = widen_ramp({ m_tr.T1, m_tr.T1, m_tr.D }, m_k,
                              m_texture.removed_variance(fp, false));
    TR           = translucency_plane(T, r.T1, r.D);
}

void
SidebandShader::ellipsoid(const glm::dvec3& P, const glm::dvec3& dPdu,
                          const glm::dvec3& dPdv, const LimbSample& limb,
                          double& T, double& TR) const
{
    Footprint fp = footprint_from_derivatives(dPdu, dPdv);
    T            = eval(P, fp, true);
    double thr   = m_tr.T1 + (m_tr.T2 - m_tr.T1) * (1 - limb.g);  // eq. 11
    Ramp r       = widen_ramp({ thr, thr, m_tr.D }, m_k,
                              m_texture.removed_variance(fp, true));
    TR           = translucency_plane(T, r.T1, r.D);
}

std::optional<double>
texture_period(const TextureParams& p)
{
    if (std::fabs(p.lacunarity - std::round(p.lacunarity)) > 1e-12)
        return std::nullopt;
    for (int k = 1; k <= 64; ++k) {
        double P    = 2.0 * k / p.fx;
        double half = p.fy * P / 2;
        if (std::fabs(half - std::round(half)) < 1e-9 && std::round(half) >= 1)
            return P;
    }
    return std::nullopt;
}

int
bake_resolution(const GardnerTexture& texture, double period, int max_side)
{
    const auto& t = texture.terms().back();
    double fmax   = 2 * std::max(t.fx, t.fy) * (1 + texture.params().phase / 2);
    double want   = 4 * fmax * period;
    int N         = 16;
    while (N < want && N < max_side)
        N *= 2;
    return std::min(N, max_side);
}

Status
bake_texture(const GardnerTexture& texture, const Translucency& tr,
             double period, int N, const std::string& path)
{
    OIIO::ImageSpec spec(N, N, 2, OIIO::TypeDesc::FLOAT);
    spec.channelnames = { "T", "TR" };
    OIIO::ImageBuf src(spec);
    PlaneView view(texture, tr.T1, tr.D, N, N,
                   Window { 0.0, 0.0, period, period });
    auto* px = static_cast<float*>(src.localpixels());
    view.render(0, N, 0, N, px, px + 1, 2, std::ptrdiff_t(2) * N);

    OIIO::ImageSpec config;
    config.tile_width  = 64;  // maketx's defaults
    config.tile_height = 64;
    config.tile_depth  = 1;
    config.attribute("maketx:filtername", "box");
    config.attribute("wrapmodes", "periodic,periodic");
    config.attribute("maketx:constant_color_detect", 0);
    config.attribute("maketx:monochrome_detect", 0);
    config.attribute("maketx:opaque_detect", 0);
    std::ostringstream log;
    if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture,
                                          src, path, config, &log))
        return Status::error("maketx (ImageBufAlgo::make_texture) failed for '"
                             + path + "': " + OIIO::geterror() + log.str());
    return {};
}

TextureSystemShader::TextureSystemShader(OIIO::TextureSystem* ts,
                                         const std::string& path, double period,
                                         OIIO::TextureOpt::MipMode mipmode)
    : m_ts(ts)
    , m_handle(ts->get_texture_handle(OIIO::ustring(path)))
    , m_period(period)
{
    m_opt.swrap   = OIIO::TextureOpt::WrapPeriodic;
    m_opt.twrap   = OIIO::TextureOpt::WrapPeriodic;
    m_opt.mipmode = mipmode;
    // Everything else as a renderer would leave it: smart bicubic, at
    // most 32 anisotropic probes, conservative filtering.
}

void
TextureSystemShader::plane(const glm::dvec3& P, const glm::dvec3& dPdu,
                           const glm::dvec3& dPdv, double& T, double& TR) const
{
    const double inv = 1 / m_period;
    // Reduce s, t to [0, 1) in double: float cannot hold a far hit's
    // coordinate to a texel, periodic wrap would only hide the loss.
    double s = P.x * inv, t = P.y * inv;
    s -= std::floor(s);
    t -= std::floor(t);
    float out[2]         = { 0, 1 };
    OIIO::TextureOpt opt = m_opt;
    m_ts->texture(m_handle, m_ts->get_perthread_info(), opt, float(s), float(t),
                  float(dPdu.x * inv), float(dPdu.y * inv), float(dPdv.x * inv),
                  float(dPdv.y * inv), 2, out);
    T  = out[0];
    TR = out[1];
}

std::string
TextureSystemShader::error() const
{
    return m_ts->geterror();
}

}  // namespace gardner::aa
