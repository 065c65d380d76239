// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The limb curve of an ellipsoid (model.md §7.1, eq. 10) and its normalised
/// limb function g, which drives the translucency of eq. 11.

#include "gardner/camera.h"
#include "gardner/quadric.h"

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <optional>

namespace gardner {

/// f(p) = β(p)² - α(p)·γ, the quarter-discriminant of Q along the ray of
/// image point p, as a quadratic polynomial on a plane:
/// f(x) = f0 + 2·gᵀx + xᵀHx, x the plane's 2-D coordinates.  It is zero on
/// the silhouette, positive inside it and has its one maximum at the
/// conic's centre; g(p) = f(p)/max f.
class LimbFunction {
public:
    /// A pinhole camera at `eye` whose image plane has unit normal `n` (its
    /// forward vector).  The the model's construction: d(p) is the point of the
    /// plane d·n = 1, linear in image coordinates.  Returns nothing when the
    /// eye is inside the ellipsoid (it is then absent) or when the
    /// silhouette on that plane is not an ellipse (the ellipsoid reaches
    /// behind the eye's plane); see `perspective_cone_axis()` for that case.
    static std::optional<LimbFunction>
    perspective(const Ellipsoid& e, const glm::dvec3& eye,
                const glm::dvec3& n);

    /// The same construction on the plane perpendicular to the axis of the
    /// silhouette cone (the eigenvector of the cone's matrix whose
    /// eigenvalue is positive), where the silhouette is always an ellipse.
    /// Used where the camera's own image plane cuts the cone in a
    /// hyperbola or parabola (an ellipsoid partly behind the camera), a case
    /// model.md §7.1 leaves open.
    static std::optional<LimbFunction>
    perspective_cone_axis(const Ellipsoid& e, const glm::dvec3& eye);

    /// Orthographic projection along `dir`: the ray origin varies over a
    /// plane perpendicular to `dir` and d is fixed (model.md §7.1).
    static std::optional<LimbFunction>
    orthographic(const Ellipsoid& e, const glm::dvec3& dir);

    /// The camera's limb function for `e`: perspective() or orthographic(),
    /// with perspective_cone_axis() where perspective() has no maximum.
    static std::optional<LimbFunction> for_camera(const Ellipsoid& e,
                                                  const Camera& camera);

    /// f and g for the ray o + s·d.
    double f(const glm::dvec3& o, const glm::dvec3& d) const;
    double g(const glm::dvec3& o, const glm::dvec3& d) const
    {
        return f(o, d) / m_fmax;
    }
    double fmax() const { return m_fmax; }

    /// The plane polynomial: f(x) = f0 + 2·gᵀx + xᵀHx.
    double f0() const { return m_f0; }
    glm::dvec2 g_vec() const { return m_g; }
    glm::dmat2 H() const { return m_H; }

private:
    /// Find the maximum of the plane polynomial; false if it has none.
    bool finish();
    /// β² - αγ for the ray o + s·d.
    double quarter_discriminant(const glm::dvec3& o,
                                const glm::dvec3& d) const;

    bool m_orthographic = false;
    glm::dvec3 m_origin { 0.0 };  ///< eye, or a point of the ortho plane
    glm::dvec3 m_n { 0.0 }, m_e1 { 0.0 }, m_e2 { 0.0 };  ///< plane frame
    glm::dvec3 m_dir { 0.0 };     ///< orthographic direction
    Quadric m_q;
    double m_f0 = 0;
    glm::dvec2 m_g { 0.0 };
    glm::dmat2 m_H { 0.0 };
    double m_fmax = 1;
};

}  // namespace gardner
