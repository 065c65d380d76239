// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/quadric.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include <cmath>

namespace gardner {

double
Quadric::eval(const glm::dvec3& p) const
{
    const double x = p.x, y = p.y, z = p.z;
    return q[0] * x * x + q[1] * y * y + q[2] * z * z + q[3] * x * y
           + q[4] * y * z + q[5] * x * z + q[6] * x + q[7] * y + q[8] * z
           + q[9];
}



glm::dmat3
Quadric::A() const
{
    // glm is column-major; A is symmetric, so the order does not matter.
    return glm::dmat3(q[0], q[3] / 2, q[5] / 2,  //
                      q[3] / 2, q[1], q[4] / 2,  //
                      q[5] / 2, q[4] / 2, q[2]);
}



glm::dvec3
Quadric::b() const
{
    return { q[6], q[7], q[8] };
}



glm::dvec3
Quadric::gradient(const glm::dvec3& p) const
{
    return 2.0 * (A() * p) + b();
}



Expected<Ellipsoid>
Ellipsoid::from_coefficients(const std::array<double, 10>& q_in)
{
    for (double v : q_in)
        if (!std::isfinite(v)) {
            return Status::error("a coefficient is not a finite number");
        }
    Quadric Q { q_in };
    double scale = 0;
    for (int i = 0; i < 6; ++i)
        scale = std::max(scale, std::fabs(Q.q[i]));
    if (scale == 0) {
        return Status::error(
            "the quadratic part is zero: a plane, not an ellipsoid");
    }
    // eq. 2 is homogeneous: s·q is the same ellipsoid for any s != 0.  So q
    // is scaled by the power of two (exact) that brings the largest
    // quadratic coefficient into [1, 2), and every test below and every use
    // after (intersection, normals, the limb function's products of
    // coefficients, which under- or overflowed for s = 1e±100) sees the
    // same numbers whatever s was.
    const int exponent = std::ilogb(scale);
    for (double& v : Q.q)
        v = std::scalbn(v, -exponent);
    for (double v : Q.q)
        if (!std::isfinite(v)) {
            return Status::error(
                "the linear and constant coefficients are too large "
                "for the quadratic ones (beyond 1.8e308 times the "
                "largest of Q1..Q6): no finite ellipsoid");
        }
    // Sign normalisation: inside is where Q < 0, so a negative definite
    // quadratic part (the whole equation negated) is flipped.
    glm::dmat3 A = Q.A();
    if (A[0][0] + A[1][1] + A[2][2] < 0) {
        for (double& v : Q.q)
            v = -v;
        A = -A;
    }
    // Positive definite iff every pivot of A's Cholesky factorisation is
    // positive (Sylvester: the pivots are ratios of leading minors).  A
    // relative tolerance on the pivots keeps numerically flat (degenerate)
    // quadrics out while accepting axis ratios up to about 10⁶.
    const double eps = 1e-12;
    double m1        = A[0][0];
    double m2        = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    double m3        = glm::determinant(A);
    double p1 = m1, p2 = m1 > 0 ? m2 / m1 : m2, p3 = m2 > 0 ? m3 / m2 : m3;
    if (!(p1 > eps && p2 > eps && p3 > eps)) {
        bool degenerate = std::fabs(p1) <= eps || std::fabs(p2) <= eps
                          || std::fabs(p3) <= eps;
        return Status::error(
            degenerate ? "the quadratic part is singular: a cylinder, "
                         "paraboloid or pair of planes, not an ellipsoid"
                       : "the quadratic part is not positive definite: a "
                         "hyperboloid or cone, not an ellipsoid");
    }
    Ellipsoid e;
    e.m_quadric = Q;
    // Centre: ∇Q = 0 → p = -A⁻¹b/2.
    glm::dmat3 Ainv = glm::inverse(Q.A());
    e.m_center      = -0.5 * (Ainv * Q.b());
    double qc       = Q.eval(e.m_center);
    // Q(c) = Q0 + bᵀc + cᵀAc is a sum of terms that cancel; a value within
    // rounding of their size (about 50 ulps) is a single point, not an
    // ellipsoid; a small ellipsoid far from the origin stays well above it.
    glm::dvec3 c = e.m_center;
    double terms = std::fabs(Q.c()) + std::fabs(glm::dot(Q.b(), c))
                   + std::fabs(glm::dot(c, Q.A() * c));
    if (!(qc < -1e-14 * terms)) {
        return Status::error(
            qc > 1e-14 * terms
                ? "empty: Q is positive everywhere (no real points)"
                : "empty: the quadric is a single point");
    }
    // Points satisfy (p-c)ᵀ A (p-c) = -Q(c); the box half-extent along axis
    // k is sqrt(-Q(c)·(A⁻¹)_kk).
    for (int k = 0; k < 3; ++k)
        e.m_half_extent[k] = std::sqrt(-qc * Ainv[k][k]);
    return e;
}



Expected<Ellipsoid>
Ellipsoid::from_center_radii(const glm::dvec3& center, const glm::dvec3& radii,
                             const glm::dvec3& rotation_deg)
{
    for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(center[k]) || !std::isfinite(rotation_deg[k])
            || !std::isfinite(radii[k])) {
            return Status::error(
                "centre, radii and rotation must be finite numbers");
        }
        if (!(radii[k] > 0)) {
            return Status::error("every radius must be > 0");
        }
    }
    glm::dvec3 r = glm::radians(rotation_deg);
    glm::dmat4 I(1.0);
    // Z·Y·X: X is applied first.
    glm::dmat3 R = glm::dmat3(glm::rotate(I, r.z, glm::dvec3(0, 0, 1))
                              * glm::rotate(I, r.y, glm::dvec3(0, 1, 0))
                              * glm::rotate(I, r.x, glm::dvec3(1, 0, 0)));
    // (p-c)ᵀ R D⁻² Rᵀ (p-c) - 1 = 0.
    glm::dmat3 Dinv2(0.0);
    for (int k = 0; k < 3; ++k)
        Dinv2[k][k] = 1.0 / (radii[k] * radii[k]);
    glm::dmat3 A = R * Dinv2 * glm::transpose(R);
    glm::dvec3 b = -2.0 * (A * center);
    double c     = glm::dot(center, A * center) - 1.0;
    std::array<double, 10> q
        = { A[0][0],     A[1][1], A[2][2], 2 * A[1][0], 2 * A[2][1],
            2 * A[2][0], b.x,     b.y,     b.z,         c };
    return from_coefficients(q);
}



Expected<Ellipsoid>
Ellipsoid::translated(const glm::dvec3& t) const
{
    glm::dmat3 A = m_quadric.A();
    glm::dvec3 b = m_quadric.b() - 2.0 * (A * t);
    double c = m_quadric.c() - glm::dot(m_quadric.b(), t) + glm::dot(t, A * t);
    std::array<double, 10> q = m_quadric.q;
    q[6] = b.x, q[7] = b.y, q[8] = b.z, q[9] = c;
    return from_coefficients(q);
}



std::optional<QuadricHit>
Ellipsoid::intersect(const glm::dvec3& o, const glm::dvec3& d) const
{
    // Q(o + s d) = α s² + 2β s + γ.
    glm::dmat3 A  = m_quadric.A();
    glm::dvec3 Ad = A * d;
    double alpha  = glm::dot(d, Ad);
    double beta   = glm::dot(o, Ad) + 0.5 * glm::dot(m_quadric.b(), d);
    double gamma  = m_quadric.eval(o);
    if (gamma <= 0)
        return std::nullopt;  // the ray starts inside (or on) the surface
    double disc = beta * beta - alpha * gamma;  // quarter discriminant
    if (disc <= 0 || alpha <= 0)
        return std::nullopt;
    double root = std::sqrt(disc);
    // Numerically stable pair: s0·s1 = γ/α.
    double qq = -(beta + std::copysign(root, beta));
    double s0 = qq / alpha, s1 = gamma / qq;
    QuadricHit hit { std::min(s0, s1), std::max(s0, s1) };
    if (!(hit.s_entry > 0))
        return std::nullopt;
    return hit;
}



glm::dvec3
Ellipsoid::normal(const glm::dvec3& p) const
{
    return glm::normalize(m_quadric.gradient(p));
}

glm::dmat3
Ellipsoid::shape() const
{
    return -m_quadric.eval(m_center) * glm::inverse(m_quadric.A());
}

}  // namespace gardner
