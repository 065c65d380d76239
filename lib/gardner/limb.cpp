// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/limb.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <utility>

namespace gardner {

namespace {

/// Any unit vector orthogonal to unit `n`, and the third of the frame.
void
plane_frame(const glm::dvec3& n, glm::dvec3& e1, glm::dvec3& e2)
{
    glm::dvec3 a = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0)
                                        : glm::dvec3(0, 1, 0);
    e1 = glm::normalize(glm::cross(n, a));
    e2 = glm::cross(n, e1);
}

/// Eigen-decomposition of a symmetric 3×3 matrix by cyclic Jacobi
/// rotations; columns of `V` are the eigenvectors of `w`.
void
symmetric_eigen(glm::dmat3 M, glm::dvec3& w, glm::dmat3& V)
{
    V = glm::dmat3(1.0);
    for (int sweep = 0; sweep < 50; ++sweep) {
        double off = M[0][1] * M[0][1] + M[0][2] * M[0][2] + M[1][2] * M[1][2];
        if (off < 1e-30 * (M[0][0] * M[0][0] + M[1][1] * M[1][1]
                           + M[2][2] * M[2][2]))
            break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                if (M[p][q] == 0)
                    continue;
                double theta = (M[q][q] - M[p][p]) / (2 * M[p][q]);
                double t     = std::copysign(1.0, theta)
                           / (std::fabs(theta) + std::sqrt(theta * theta + 1));
                double c = 1 / std::sqrt(t * t + 1), s = t * c;
                glm::dmat3 J(1.0);
                J[p][p] = c;
                J[q][q] = c;
                J[q][p] = s;   // column q, row p
                J[p][q] = -s;  // column p, row q
                M       = glm::transpose(J) * M * J;
                V       = V * J;
            }
    }
    w = { M[0][0], M[1][1], M[2][2] };
}

}  // namespace



double
LimbFunction::quarter_discriminant(const glm::dvec3& o,
                                   const glm::dvec3& d) const
{
    glm::dmat3 A = m_q.A();
    double alpha = glm::dot(d, A * d);
    double beta  = glm::dot(d, A * o) + 0.5 * glm::dot(m_q.b(), d);
    double gamma = m_q.eval(o);
    return beta * beta - alpha * gamma;
}



bool
LimbFunction::finish()
{
    // Maximum of f0 + 2gᵀx + xᵀHx: H negative definite, x* = -H⁻¹g.
    if (!(m_H[0][0] < 0 && glm::determinant(m_H) > 0))
        return false;
    glm::dvec2 xs = -(glm::inverse(m_H) * m_g);
    m_fmax        = m_f0 + glm::dot(m_g, xs);
    return m_fmax > 0;
}



std::optional<LimbFunction>
LimbFunction::perspective(const Ellipsoid& e, const glm::dvec3& eye,
                          const glm::dvec3& n_in)
{
    const Quadric& Q = e.quadric();
    double gamma     = Q.eval(eye);
    if (!(gamma > 0))
        return std::nullopt;  // eye inside: the ellipsoid is absent
    LimbFunction L;
    L.m_q      = Q;
    L.m_origin = eye;
    L.m_n      = glm::normalize(n_in);
    plane_frame(L.m_n, L.m_e1, L.m_e2);
    // f(d) = (d·w)² - γ·dᵀAd = dᵀMd with w = A·eye + b/2, M = wwᵀ - γA;
    // on the plane d = n + x1·e1 + x2·e2 it is f0 + 2gᵀx + xᵀHx.
    glm::dvec3 w = Q.A() * eye + 0.5 * Q.b();
    glm::dmat3 M = glm::outerProduct(w, w) - gamma * Q.A();
    glm::dvec3 Mn = M * L.m_n;
    L.m_f0        = glm::dot(L.m_n, Mn);
    L.m_g         = { glm::dot(L.m_e1, Mn), glm::dot(L.m_e2, Mn) };
    glm::dvec3 Me1 = M * L.m_e1, Me2 = M * L.m_e2;
    double h12     = glm::dot(L.m_e1, Me2);
    L.m_H = glm::dmat2(glm::dot(L.m_e1, Me1), h12, h12, glm::dot(L.m_e2, Me2));
    if (!L.finish())
        return std::nullopt;
    return L;
}



std::optional<LimbFunction>
LimbFunction::perspective_cone_axis(const Ellipsoid& e, const glm::dvec3& eye)
{
    const Quadric& Q = e.quadric();
    double gamma     = Q.eval(eye);
    if (!(gamma > 0))
        return std::nullopt;
    glm::dvec3 w = Q.A() * eye + 0.5 * Q.b();
    glm::dmat3 M = glm::outerProduct(w, w) - gamma * Q.A();
    glm::dvec3 lambda;
    glm::dmat3 V;
    symmetric_eigen(M, lambda, V);
    // Seen from outside, M has one positive eigenvalue: the cone's axis.
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (lambda[i] > lambda[k])
            k = i;
    glm::dvec3 axis = V[k];
    if (glm::dot(axis, e.center() - eye) < 0)
        axis = -axis;
    return perspective(e, eye, axis);
}



std::optional<LimbFunction>
LimbFunction::orthographic(const Ellipsoid& e, const glm::dvec3& dir)
{
    LimbFunction L;
    const Quadric& Q = e.quadric();
    L.m_q            = Q;
    L.m_orthographic = true;
    L.m_dir          = glm::normalize(dir);
    L.m_n            = L.m_dir;
    L.m_origin       = e.center();
    plane_frame(L.m_n, L.m_e1, L.m_e2);
    // o = c + x1·e1 + x2·e2, d fixed: β = β0 + uᵀx, γ = Q(c) + (∇Q(c)=0)
    // + xᵀ(EᵀAE)x, α constant; f = β² - αγ.
    glm::dmat3 A = Q.A();
    glm::dvec3 d = L.m_dir;
    double alpha = glm::dot(d, A * d);
    double beta0 = glm::dot(d, A * L.m_origin) + 0.5 * glm::dot(Q.b(), d);
    glm::dvec3 Ad = A * d;
    glm::dvec2 u  = { glm::dot(L.m_e1, Ad), glm::dot(L.m_e2, Ad) };
    glm::dvec3 gQ = Q.gradient(L.m_origin);
    L.m_f0        = beta0 * beta0 - alpha * Q.eval(L.m_origin);
    L.m_g         = beta0 * u
            - 0.5 * alpha
                  * glm::dvec2(glm::dot(L.m_e1, gQ), glm::dot(L.m_e2, gQ));
    glm::dvec3 Ae1 = A * L.m_e1, Ae2 = A * L.m_e2;
    double a12     = glm::dot(L.m_e1, Ae2);
    glm::dmat2 EAE(glm::dot(L.m_e1, Ae1), a12, a12, glm::dot(L.m_e2, Ae2));
    L.m_H = glm::outerProduct(u, u) - alpha * EAE;
    if (!L.finish())
        return std::nullopt;
    return L;
}



std::optional<LimbFunction>
LimbFunction::for_camera(const Ellipsoid& e, const Camera& camera)
{
    if (camera.is_orthographic())
        return orthographic(e, camera.forward());
    if (auto L = perspective(e, camera.position(), camera.forward()))
        return L;
    return perspective_cone_axis(e, camera.position());
}



double
LimbFunction::f(const glm::dvec3& o, const glm::dvec3& d) const
{
    if (m_orthographic)
        return quarter_discriminant(o, m_dir);
    // The the model's d(p): the ray's point on the image plane d·n = 1.
    return quarter_discriminant(m_origin, d / glm::dot(d, m_n));
}

}  // namespace gardner
