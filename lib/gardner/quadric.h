// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Ellipsoids as quadric surfaces (model.md §2, eq. 2), with validation, ray
/// intersection and normals.

#include "gardner/status.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <optional>
#include <string>

namespace gardner {

/// eq. 2: Q(X,Y,Z) = Q1 X² + Q2 Y² + Q3 Z² + Q4 XY + Q5 YZ + Q6 XZ
///                   + Q7 X + Q8 Y + Q9 Z + Q0,
/// coefficients stored in that order (Q1..Q9, then Q0).  In matrix form
/// Q(p) = pᵀ A p + bᵀ p + c.
struct Quadric {
    std::array<double, 10> q {};

    double eval(const glm::dvec3& p) const;
    glm::dvec3 gradient(const glm::dvec3& p) const;  ///< ∇Q = 2Ap + b
    glm::dmat3 A() const;              ///< symmetric quadratic part
    glm::dvec3 b() const;              ///< (Q7, Q8, Q9)
    double c() const { return q[9]; }  ///< Q0
};

/// Where a ray o + s·d meets an ellipsoid: entry and exit parameters.
struct QuadricHit {
    double s_entry;
    double s_exit;
};

/// A real, non-degenerate ellipsoid: inside where Q < 0.
class Ellipsoid {
public:
    /// From the ten coefficients (Q1..Q9, Q0).  The sign is normalised so
    /// that the quadratic part is positive definite; anything that is then
    /// not a real, non-empty ellipsoid is refused, the Status saying why: the
    /// quadratic part is zero (a plane), singular (a cylinder, paraboloid or
    /// pair of planes) or not positive definite (a hyperboloid or cone), or
    /// the quadric is empty (no real points, or a single point).
    static Expected<Ellipsoid>
    from_coefficients(const std::array<double, 10>& q);

    /// From centre, radii (all > 0) and rotation in degrees, applied as
    /// Z·Y·X Euler angles (X first): p = center + Rz·Ry·Rx·diag(radii)·u
    /// for unit vectors u.
    static Expected<Ellipsoid>
    from_center_radii(const glm::dvec3& center, const glm::dvec3& radii,
                      const glm::dvec3& rotation_deg);

    /// The same ellipsoid moved by `t`: Q'(p) = Q(p - t), so A is kept,
    /// b' = b - 2At and Q0' = Q0 - bᵀt + tᵀAt.
    Expected<Ellipsoid> translated(const glm::dvec3& t) const;

    /// The coefficients as used: those given, times the positive or
    /// negative power of two that makes the quadratic part positive
    /// definite with its largest coefficient in [1, 2) (eq. 2 is
    /// homogeneous, so this is the same ellipsoid at any scale).
    const Quadric& quadric() const { return m_quadric; }
    glm::dvec3 center() const { return m_center; }
    /// The shape matrix S of {p : (p - c)ᵀ S⁻¹ (p - c) <= 1}: S = -Q(c)·A⁻¹
    /// (eq. 2 about the centre), R·diag(radii²)·Rᵀ for an ellipsoid of
    /// from_center_radii().
    glm::dmat3 shape() const;
    /// Half-extents of the axis-aligned bounding box.
    glm::dvec3 half_extent() const { return m_half_extent; }

    bool contains(const glm::dvec3& p) const { return m_quadric.eval(p) < 0; }

    /// The ray o + s·d (d need not be unit).  Returns the entry and exit
    /// parameters when the ray's line crosses the surface at two points
    /// and the entry lies ahead (s_entry > 0).  A ray that starts inside
    /// returns nothing: model.md §7.1, a camera inside an ellipsoid sees that
    /// ellipsoid as absent.
    std::optional<QuadricHit> intersect(const glm::dvec3& o,
                                        const glm::dvec3& d) const;

    /// The outward unit normal at a surface point, ∇Q/|∇Q|.
    glm::dvec3 normal(const glm::dvec3& p) const;

private:
    Quadric m_quadric;
    glm::dvec3 m_center { 0.0 };
    glm::dvec3 m_half_extent { 0.0 };
};

}  // namespace gardner
