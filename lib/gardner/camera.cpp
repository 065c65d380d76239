// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/camera.h"

#include "gardner/util/math.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace gardner {

namespace {

    Status make_basis(const glm::dvec3& forward, const glm::dvec3& up,
                      glm::dvec3& f, glm::dvec3& r, glm::dvec3& u)
    {
        double lf = glm::length(forward);
        if (!(lf > 0) || !std::isfinite(lf))
            return Status::error("the view direction is zero or not finite");
        f            = forward / lf;
        glm::dvec3 x = glm::cross(f, up);
        double lx    = glm::length(x);
        if (!(lx > 1e-9 * glm::length(up)))
            return Status::error(
                "the up vector is zero or parallel to the view direction");
        r = x / lx;
        u = glm::cross(r, f);
        return {};
    }

    Status check_resolution(int width, int height)
    {
        if (width >= 1 && height >= 1)
            return {};
        return Status::error("the resolution must be at least 1x1");
    }

}  // namespace



Expected<Camera>
Camera::pinhole(const glm::dvec3& position, const glm::dvec3& forward,
                const glm::dvec3& up, double vfov_deg, int width, int height)
{
    Camera c;
    if (Status s = make_basis(forward, up, c.m_forward, c.m_right, c.m_up);
        !s.ok())
        return s;
    if (Status s = check_resolution(width, height); !s.ok())
        return s;
    if (!(vfov_deg > 0 && vfov_deg < 180)) {
        return Status::error(
            "the vertical field of view must be in (0, 180) degrees");
    }
    c.m_position = position;
    c.m_width    = width;
    c.m_height   = height;
    c.m_half_h   = std::tan(vfov_deg * kPi / 360);
    c.m_half_w   = c.m_half_h * double(width) / double(height);
    return c;
}



Expected<Camera>
Camera::orthographic(const glm::dvec3& position, const glm::dvec3& forward,
                     const glm::dvec3& up, double view_height, int width,
                     int height)
{
    Camera c;
    if (Status s = make_basis(forward, up, c.m_forward, c.m_right, c.m_up);
        !s.ok())
        return s;
    if (Status s = check_resolution(width, height); !s.ok())
        return s;
    if (!(view_height > 0) || !std::isfinite(view_height)) {
        return Status::error("the orthographic view height must be > 0");
    }
    c.m_orthographic = true;
    c.m_position     = position;
    c.m_width        = width;
    c.m_height       = height;
    c.m_half_h       = view_height / 2;
    c.m_half_w       = c.m_half_h * double(width) / double(height);
    return c;
}



void
Camera::orientation(double heading_deg, double pitch_deg, double roll_deg,
                    glm::dvec3& forward, glm::dvec3& up)
{
    double h = heading_deg * kPi / 180, p = pitch_deg * kPi / 180,
           r = roll_deg * kPi / 180;
    forward  = { std::sin(h) * std::cos(p), std::cos(h) * std::cos(p),
                 std::sin(p) };
    // Up with no roll: the world's +Z made orthogonal to forward.
    glm::dvec3 up0 = { -std::sin(h) * std::sin(p), -std::cos(h) * std::sin(p),
                       std::cos(p) };
    glm::dvec3 right0 = glm::cross(forward, up0);
    // Banking right: up turns towards right.
    up = std::cos(r) * up0 + std::sin(r) * right0;
}



Ray
Camera::generate_ray(double px, double py) const
{
    // Normalised device coordinates in [-1, 1], +y up.
    double sx     = 2 * px / m_width - 1;
    double sy     = 1 - 2 * py / m_height;
    glm::dvec3 du = m_right * (2 * m_half_w / m_width);
    glm::dvec3 dv = -m_up * (2 * m_half_h / m_height);
    Ray ray;
    if (m_orthographic) {
        ray.o = m_position + m_right * (sx * m_half_w) + m_up * (sy * m_half_h);
        ray.d = m_forward;
        ray.dodu = du;
        ray.dodv = dv;
    } else {
        ray.o = m_position;
        ray.d = m_forward + m_right * (sx * m_half_w) + m_up * (sy * m_half_h);
        ray.dddu = du;
        ray.dddv = dv;
    }
    return ray;
}



RayRows::RayRows(const Camera& camera, int xbegin, int xend)
    : m_camera(camera)
    , m_base(camera.generate_ray(0.5, 0.5))
    , m_column(size_t(std::max(xend - xbegin, 0)))
    , m_orthographic(camera.m_orthographic)
{
    const Camera& c       = camera;
    const glm::dvec3 base = c.m_orthographic ? c.m_position : c.m_forward;
    for (int i = xbegin; i < xend; ++i) {
        double sx            = 2 * (i + 0.5) / c.m_width - 1;
        m_column[i - xbegin] = base + c.m_right * (sx * c.m_half_w);
    }
}



void
RayRows::set_row(int j)
{
    const Camera& c = m_camera;
    double sy       = 1 - 2 * (j + 0.5) / c.m_height;
    m_row           = c.m_up * (sy * c.m_half_h);
}



void
hit_differentials(const Ray& ray, double s, const glm::dvec3& N,
                  glm::dvec3& dPdu, glm::dvec3& dPdv)
{
    double Nd    = glm::dot(N, ray.d);
    glm::dvec3 a = ray.dodu + s * ray.dddu;
    glm::dvec3 b = ray.dodv + s * ray.dddv;
    dPdu         = a - (glm::dot(N, a) / Nd) * ray.d;
    dPdv         = b - (glm::dot(N, b) / Nd) * ray.d;
}

}  // namespace gardner
