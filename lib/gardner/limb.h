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

/// f = β² - α·γ, the quarter-discriminant of Q along a ray (eq. 10): zero
/// on the silhouette, positive inside it, negative outside; g = f / max f
/// is 1 at the silhouette's centre and 0 on the limb (model.md §7.1,
/// revision 2).
class LimbFunction {
public:
    /// A pinhole camera at `eye`.  f is taken for the unit ray direction,
    /// f(d) = dᵀMd/|d|² with M = w·wᵀ - γ·A, w = A·eye + b/2, γ = Q(eye),
    /// and its maximum over all directions is M's largest eigenvalue (the
    /// silhouette cone's axis), so g depends on the ray alone, not on how
    /// the camera is turned about its eye.  Returns nothing when the eye
    /// is inside the ellipsoid (γ ≤ 0: it is then absent).
    static std::optional<LimbFunction> perspective(const Ellipsoid& e,
                                                   const glm::dvec3& eye);

    /// Orthographic projection along `dir`: the ray origin varies over a
    /// plane perpendicular to `dir`, d is fixed, and f itself, a quadratic
    /// polynomial on that plane, is normalised by its maximum
    /// (model.md §7.1).
    static std::optional<LimbFunction> orthographic(const Ellipsoid& e,
                                                    const glm::dvec3& dir);

    /// The camera's limb function for `e`: perspective() at the camera's
    /// eye, whatever its orientation, or orthographic() along its forward
    /// axis.
    static std::optional<LimbFunction> for_camera(const Ellipsoid& e,
                                                  const Camera& camera);

    /// f and g for the ray o + s·d (d need not be unit; a pinhole camera's
    /// o is its eye).  f is even in d: a ray whose line meets the ellipsoid
    /// behind the eye has the g of the opposite ray, and no caller asks for
    /// it, since the ray does not hit.
    double f(const glm::dvec3& o, const glm::dvec3& d) const;
    double g(const glm::dvec3& o, const glm::dvec3& d) const
    {
        return f(o, d) / m_fmax;
    }
    /// The maximum of f: λ_max(M) for a pinhole camera, the maximum of the
    /// plane polynomial for an orthographic one.
    double fmax() const { return m_fmax; }

    /// Orthographic cameras only (zero for a pinhole camera): the plane
    /// polynomial f(x) = f0 + 2·gᵀx + xᵀHx, x the ray origin's 2-D
    /// coordinates on the plane through the centre perpendicular to `dir`.
    double f0() const { return m_f0; }
    glm::dvec2 g_vec() const { return m_g; }
    glm::dmat2 H() const { return m_H; }

private:
    /// Find the maximum of the plane polynomial; false if it has none.
    bool finish();
    /// β² - αγ for the ray o + s·d.
    double quarter_discriminant(const glm::dvec3& o, const glm::dvec3& d) const;

    bool m_orthographic = false;
    glm::dvec3 m_eye { 0.0 };  ///< pinhole eye
    glm::dvec3 m_dir { 0.0 };  ///< orthographic direction (unit)
    Quadric m_q;
    double m_f0 = 0;  ///< orthographic plane polynomial
    glm::dvec2 m_g { 0.0 };
    glm::dmat2 m_H { 0.0 };
    double m_fmax = 1;
};

}  // namespace gardner
