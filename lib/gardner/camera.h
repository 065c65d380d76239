// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Cameras and analytic ray differentials (model.md §5.1, §8): every ray
/// carries the derivatives of its origin and direction with respect to one
/// pixel step in each image direction, and hit_differentials() carries them
/// to the surface point the ray meets.

#include "gardner/status.h"

#include <glm/vec3.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gardner {

/// A ray o + s·d with its differentials.  For a pinhole camera d is the
/// point of the focal plane at distance 1 (not normalised: model.md §7.1), so
/// it is linear in the image coordinates and dd/du, dd/dv are constant.
struct Ray {
    glm::dvec3 o { 0.0 };
    glm::dvec3 d { 0.0, 0.0, 1.0 };
    glm::dvec3 dodu { 0.0 }, dodv { 0.0 };  ///< per pixel step
    glm::dvec3 dddu { 0.0 }, dddv { 0.0 };
};

/// Pinhole (perspective) or orthographic camera, image row 0 at the top.
class Camera {
public:
    /// Pinhole at `position` looking along `forward`, `up` fixing the roll
    /// (it need not be orthogonal to forward, only not parallel); vertical
    /// field of view in degrees, in (0, 180).
    static Expected<Camera> pinhole(const glm::dvec3& position,
                                    const glm::dvec3& forward,
                                    const glm::dvec3& up, double vfov_deg,
                                    int width, int height);

    /// Orthographic: parallel rays along `forward`; the image is
    /// `view_height` world units high.
    static Expected<Camera> orthographic(const glm::dvec3& position,
                                         const glm::dvec3& forward,
                                         const glm::dvec3& up,
                                         double view_height, int width,
                                         int height);

    /// Heading, pitch and roll in degrees, for Z-up worlds: heading 0 looks
    /// along +Y and 90 along +X (a compass bearing with +Y north, +X east);
    /// pitch > 0 looks up; roll > 0 banks the camera to its right (its up
    /// vector tilts towards its right, as an aircraft's in a right turn).
    /// Returns (forward, up).
    static void orientation(double heading_deg, double pitch_deg,
                            double roll_deg, glm::dvec3& forward,
                            glm::dvec3& up);

    /// The ray through continuous image position (px, py) in pixels; pixel
    /// (i, j)'s centre is (i + 0.5, j + 0.5).
    Ray generate_ray(double px, double py) const;

    bool is_orthographic() const { return m_orthographic; }
    glm::dvec3 position() const { return m_position; }
    glm::dvec3 forward() const { return m_forward; }
    glm::dvec3 right() const { return m_right; }
    glm::dvec3 up() const { return m_up; }
    int width() const { return m_width; }
    int height() const { return m_height; }

private:
    friend class RayRows;

    glm::dvec3 m_position { 0.0 };
    glm::dvec3 m_forward { 0.0, 1.0, 0.0 }, m_right { 1.0, 0.0, 0.0 },
        m_up { 0.0, 0.0, 1.0 };
    double m_half_h = 1;  ///< tan(vfov/2), or half the view height
    double m_half_w = 1;
    int m_width = 1, m_height = 1;
    bool m_orthographic = false;
};

/// Camera::generate_ray() at the pixel centres (i + 0.5, j + 0.5) of the
/// columns i in [xbegin, xend), a row at a time, bit for bit: the terms of
/// the camera, of each column and of the row are computed once (generate_ray()
/// sums them in this order), so a ray costs one vector addition and no
/// division.
class RayRows {
public:
    RayRows(const Camera& camera, int xbegin, int xend);

    /// Make row j the current row.
    void set_row(int j);

    /// The ray of pixel (xbegin + k, j), j the current row.
    Ray ray(int k) const
    {
        Ray r                        = m_base;
        (m_orthographic ? r.o : r.d) = m_column[k] + m_row;
        return r;
    }

private:
    const Camera& m_camera;
    Ray m_base;  ///< o or d (whichever is constant) and the differentials
    /// Per column: position (orthographic) or forward, plus right·(sx·half_w).
    std::vector<glm::dvec3> m_column;
    glm::dvec3 m_row { 0.0 };  ///< up·(sy·half_h) of the current row
    bool m_orthographic;
};

/// Carry a ray's differentials to the point P = o + s·d of a surface with
/// normal N (first order: the tangent plane at P):
/// ∂P/∂u = ∂o/∂u + s·∂d/∂u - (N·(∂o/∂u + s·∂d/∂u))/(N·d) · d.
void
hit_differentials(const Ray& ray, double s, const glm::dvec3& N,
                  glm::dvec3& dPdu, glm::dvec3& dPdv);

}  // namespace gardner
