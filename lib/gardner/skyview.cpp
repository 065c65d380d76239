// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/skyview.h"

#include "gardner/shading.h"

#include <glm/geometric.hpp>

#include <cmath>

namespace gardner {

std::optional<PlaneHit>
intersect_sky_plane(const Camera& camera, double altitude, double px,
                    double py)
{
    Ray ray  = camera.generate_ray(px, py);
    double s = (altitude - ray.o.z) / ray.d.z;  // eq. 1: Z - A = 0
    // Rays with d.z = 0 give ±inf or NaN and fail here, as do rays that
    // leave the plane behind them.
    if (!(s > 0) || !std::isfinite(s))
        return std::nullopt;
    PlaneHit hit;
    hit.P = ray.o + s * ray.d;
    // The plane's normal faces the camera; its sign does not change the
    // differentials.
    glm::dvec3 N(0.0, 0.0, ray.o.z < altitude ? -1.0 : 1.0);
    glm::dvec3 dPdu, dPdv;
    hit_differentials(ray, s, N, dPdu, dPdv);
    hit.footprint = footprint_from_derivatives(dPdu, dPdv);
    hit.distance  = s * glm::length(ray.d);
    hit.V         = -glm::normalize(ray.d);
    return hit;
}



SkyView::SkyView(const GardnerTexture& texture, double T1, double D,
                 const Camera& camera, double altitude,
                 const ShadingParams& shading, const glm::dvec3& sun,
                 double aa_widen)
    : m_texture(texture)
    , m_T1(T1)
    , m_D(D)
    , m_aa_widen(aa_widen)
    , m_camera(camera)
    , m_altitude(altitude)
    , m_shading(shading)
    , m_sun(sun)
{
}



void
SkyView::render(int xbegin, int xend, int ybegin, int yend, float* T,
                float* TR, float* I, std::ptrdiff_t xstride,
                std::ptrdiff_t ystride) const
{
    const glm::dvec3 N(0.0, 0.0,
                       m_camera.position().z < m_altitude ? -1.0 : 1.0);
    for (int j = ybegin; j < yend; ++j)
        for (int i = xbegin; i < xend; ++i) {
            double t = 0, tr = 1, in = 0;
            if (auto hit = intersect_sky_plane(m_camera, m_altitude, i + 0.5,
                                               j + 0.5)) {
                // One evaluation of the weights for T and σ² (model.md §5.5).
                double s2 = 0;
                t = m_texture.eval2d(hit->P.x, hit->P.y, hit->footprint,
                                     m_aa_widen > 0 ? &s2 : nullptr);
                if (m_aa_widen > 0) {
                    Ramp r = widen_ramp(Ramp { m_T1, m_T1, m_D }, m_aa_widen,
                                        s2);
                    tr     = translucency_plane(t, r.T1, r.D);
                } else {
                    tr = translucency_plane(t, m_T1, m_D);
                }
                if (I)
                    in = shade_surface(m_shading, N, hit->V, m_sun, t);
            }
            std::ptrdiff_t k = std::ptrdiff_t(j - ybegin) * ystride
                               + std::ptrdiff_t(i - xbegin) * xstride;
            if (T)
                T[k] = float(t);
            if (TR)
                TR[k] = float(tr);
            if (I)
                I[k] = float(in);
        }
}

}  // namespace gardner
