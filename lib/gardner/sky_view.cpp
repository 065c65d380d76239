// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/sky_view.h"

#include "gardner/shading.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace gardner {

std::optional<double>
sky_plane_distance(const Ray& ray, double altitude)
{
    double s = (altitude - ray.o.z) / ray.d.z;  // eq. 1: Z - A = 0
    // Rays with d.z = 0 give ±inf or NaN and fail here, as do rays that
    // leave the plane behind them.
    if (!(s > 0) || !std::isfinite(s))
        return std::nullopt;
    return s;
}



PlaneSurface
sky_plane_surface(const Ray& ray, double s)
{
    PlaneSurface p;
    p.P = ray.o + s * ray.d;
    p.N = glm::dvec3(0.0, 0.0, ray.d.z > 0 ? -1.0 : 1.0);
    hit_differentials(ray, s, p.N, p.dPdu, p.dPdv);
    return p;
}



bool
camera_sees_plane(const Camera& camera, double altitude)
{
    // Some ray meets the plane ahead iff (A - o.z)·d.z > 0 at a corner
    // pixel: both factors are linear over the image.
    const double W = camera.width(), H = camera.height();
    for (double py : { 0.5, H - 0.5 })
        for (double px : { 0.5, W - 0.5 }) {
            Ray ray = camera.generate_ray(px, py);
            if ((altitude - ray.o.z) * ray.d.z > 0)
                return true;
        }
    return false;
}



std::optional<PlaneHit>
intersect_sky_plane(const Camera& camera, double altitude, double px, double py)
{
    Ray ray                 = camera.generate_ray(px, py);
    std::optional<double> s = sky_plane_distance(ray, altitude);
    if (!s)
        return std::nullopt;
    PlaneSurface surface = sky_plane_surface(ray, *s);
    PlaneHit hit;
    hit.P         = surface.P;
    hit.footprint = footprint_from_derivatives(surface.dPdu, surface.dPdv);
    hit.distance  = *s * glm::length(ray.d);
    hit.V         = -glm::normalize(ray.d);
    return hit;
}



SkyView::SkyView(const GardnerTexture& texture, double T1, double D,
                 const Camera& camera, double altitude,
                 const ShadingParams& shading, const glm::dvec3& sun,
                 double aa_widen, AARamp aa_ramp)
    : m_texture(texture)
    , m_T1(T1)
    , m_D(D)
    , m_aa_widen(aa_ramp == AARamp::Widen ? aa_widen : 0.0)
    , m_expect(aa_ramp == AARamp::Expect)
    , m_camera(camera)
    , m_altitude(altitude)
    , m_shading(shading)
    , m_sun(sun)
{
}



namespace {

    /// One row's hits on the plane, in column order: what the packets take.
    /// The rays are intersect_sky_plane()'s, from RayRows.
    struct RowHits {
        int n = 0;
        RayRows rays;
        std::vector<int> column;
        std::vector<double> X, Y;
        std::vector<Footprint> fp;
        std::vector<glm::dvec3> V;  ///< when I is wanted

        RowHits(const Camera& camera, int xbegin, int xend, bool want_V)
            : rays(camera, xbegin, xend)
        {
            const int width = std::max(xend - xbegin, 0);
            column.resize(width);
            X.resize(width);
            Y.resize(width);
            fp.resize(width);
            V.resize(want_V ? width : 0);
        }

        /// The hits of pixels [xbegin, xend) of row j.
        void find(double altitude, int xbegin, int xend, int j)
        {
            n = 0;
            rays.set_row(j);
            for (int i = xbegin; i < xend; ++i) {
                const Ray ray           = rays.ray(i - xbegin);
                std::optional<double> s = sky_plane_distance(ray, altitude);
                if (!s)
                    continue;
                const PlaneSurface P = sky_plane_surface(ray, *s);
                fp[n] = footprint_from_derivatives(P.dPdu, P.dPdv);
                if (!V.empty())
                    V[n] = -glm::normalize(ray.d);  // as intersect_sky_plane()
                column[n] = i;
                X[n]      = P.P.x;
                Y[n]      = P.P.y;
                ++n;
            }
        }
    };

}  // namespace



double
SkyView::translucency_at(double t, double s2) const
{
    // aa_widen is 0 unless aa_ramp=widen, which then leaves eq. 9 as it is.
    return filtered_translucency(t, Ramp { m_T1, m_T1, m_D },
                                 m_expect ? AARamp::Expect : AARamp::Widen,
                                 m_aa_widen, s2);
}



void
SkyView::render(int xbegin, int xend, int ybegin, int yend, float* T, float* TR,
                float* I, std::ptrdiff_t xstride, std::ptrdiff_t ystride) const
{
    const glm::dvec3 N(0.0, 0.0,
                       m_camera.position().z < m_altitude ? -1.0 : 1.0);
    // A row at a time: its hits, then their T (and σ² from the same
    // weights, model.md §5.5) in packets, then its pixels.
    const int width = std::max(xend - xbegin, 0);
    RowHits hits(m_camera, xbegin, xend, I != nullptr);
    std::vector<double> t(width), s2(width, 0.0);
    for (int j = ybegin; j < yend; ++j) {
        hits.find(m_altitude, xbegin, xend, j);
        m_texture.eval2d_packet(hits.X.data(), hits.Y.data(), hits.fp.data(),
                                hits.n, t.data(),
                                m_aa_widen > 0 || m_expect ? s2.data()
                                                           : nullptr);
        const std::ptrdiff_t row = std::ptrdiff_t(j - ybegin) * ystride;
        // Pixels whose ray meets no plane: T = 0, TR = 1, I = 0.
        for (int i = 0; i < width; ++i) {
            std::ptrdiff_t k = row + std::ptrdiff_t(i) * xstride;
            if (T)
                T[k] = 0.0f;
            if (TR)
                TR[k] = 1.0f;
            if (I)
                I[k] = 0.0f;
        }
        for (int h = 0; h < hits.n; ++h) {
            std::ptrdiff_t k
                = row + std::ptrdiff_t(hits.column[h] - xbegin) * xstride;
            if (T)
                T[k] = float(t[h]);
            if (TR)
                TR[k] = float(translucency_at(t[h], s2[h]));
            if (I)
                I[k] = float(
                    shade_surface(m_shading, N, hits.V[h], m_sun, t[h]));
        }
    }
}



void
SkyView::render_plain(int xbegin, int xend, int ybegin, int yend, float* T,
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
                t         = m_texture.eval2d(hit->P.x, hit->P.y, hit->footprint,
                                     m_aa_widen > 0 || m_expect ? &s2
                                                                        : nullptr);
                tr        = translucency_at(t, s2);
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
