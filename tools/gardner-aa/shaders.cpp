// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "shaders.h"

#include "gardner/planeview.h"
#include "gardner/shading.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace gardner::aa {

double
GardnerShader::translucency(double T, double thr, const Footprint& fp,
                            bool three_d) const
{
    const double D = m_tr.D;
    if (!m_widen.on)
        return std::clamp(1 - (T - thr) / D, 0.0, 1.0); // eq. 9 / 11
    // The library's aa_widen: the same ramp with moved thresholds.
    Ramp r = widen_ramp({thr, thr, D}, m_widen.k,
                        m_texture.removed_variance(fp, three_d));
    return translucency_plane(T, r.T1, r.D);
}

void
GardnerShader::plane(const glm::dvec3& P, const glm::dvec3& dPdu,
                     const glm::dvec3& dPdv, double& T, double& TR) const
{
    Footprint fp = footprint_from_derivatives(dPdu, dPdv);
    T            = m_texture.eval2d(P.x, P.y, fp);
    TR           = translucency(T, m_tr.T1, fp, false);
}

void
GardnerShader::ellipsoid(const glm::dvec3& P, const glm::dvec3& dPdu,
                         const glm::dvec3& dPdv, double g, double& T,
                         double& TR) const
{
    Footprint fp = footprint_from_derivatives(dPdu, dPdv);
    T            = m_texture.eval3d(P, fp);
    // eq. 11: the threshold rises from T1 at the centre to T2 at the limb.
    TR = translucency(T, m_tr.T1 + (m_tr.T2 - m_tr.T1) * (1 - g), fp, true);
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

std::string
bake_texture(const GardnerTexture& texture, const Translucency& tr,
             double period, int N, const std::string& path)
{
    OIIO::ImageSpec spec(N, N, 2, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"T", "TR"};
    OIIO::ImageBuf src(spec);
    PlaneView view(texture, tr.T1, tr.D, N, N,
                   Window {0.0, 0.0, period, period});
    auto* px = static_cast<float*>(src.localpixels());
    view.render(0, N, 0, N, px, px + 1, 2, std::ptrdiff_t(2) * N);

    OIIO::ImageSpec config;
    config.tile_width  = 64; // maketx's defaults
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
        return "maketx (ImageBufAlgo::make_texture) failed for '" + path
               + "': " + OIIO::geterror() + log.str();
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
    float out[2]         = {0, 1};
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

} // namespace gardner::aa
