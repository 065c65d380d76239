// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/limb.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <cmath>

namespace gardner {

namespace {

    /// Any unit vector orthogonal to unit `n`, and the third of the frame.
    void plane_frame(const glm::dvec3& n, glm::dvec3& e1, glm::dvec3& e2)
    {
        glm::dvec3 a = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0)
                                            : glm::dvec3(0, 1, 0);
        e1           = glm::normalize(glm::cross(n, a));
        e2           = glm::cross(n, e1);
    }

    /// Eigenvalues of a symmetric 3×3 matrix by cyclic Jacobi rotations: a
    /// fixed sequence of operations, so the same on every run.
    glm::dvec3 symmetric_eigenvalues(glm::dmat3 M)
    {
        for (int sweep = 0; sweep < 50; ++sweep) {
            double off = M[0][1] * M[0][1] + M[0][2] * M[0][2]
                         + M[1][2] * M[1][2];
            if (off < 1e-30
                          * (M[0][0] * M[0][0] + M[1][1] * M[1][1]
                             + M[2][2] * M[2][2]))
                break;
            for (int p = 0; p < 2; ++p)
                for (int q = p + 1; q < 3; ++q) {
                    if (M[p][q] == 0)
                        continue;
                    double theta = (M[q][q] - M[p][p]) / (2 * M[p][q]);
                    double t     = std::copysign(1.0, theta)
                               / (std::fabs(theta)
                                  + std::sqrt(theta * theta + 1));
                    double c = 1 / std::sqrt(t * t + 1), s = t * c;
                    glm::dmat3 J(1.0);
                    J[p][p] = c;
                    J[q][q] = c;
                    J[q][p] = s;   // column q, row p
                    J[p][q] = -s;  // column p, row q
                    M       = glm::transpose(J) * M * J;
                }
        }
        return { M[0][0], M[1][1], M[2][2] };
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
LimbFunction::perspective(const Ellipsoid& e, const glm::dvec3& eye)
{
    const Quadric& Q = e.quadric();
    double gamma     = Q.eval(eye);
    if (!(gamma > 0))
        return std::nullopt;  // eye inside: the ellipsoid is absent
    // f(d) = (d·w)² - γ·dᵀAd = dᵀMd (eq. 10 along O + s·d); its maximum
    // over unit d is M's largest eigenvalue, which is positive, and the
    // only positive one, for an eye outside (model.md §7.1, revision 2).
    glm::dvec3 w      = Q.A() * eye + 0.5 * Q.b();
    glm::dmat3 M      = glm::outerProduct(w, w) - gamma * Q.A();
    glm::dvec3 lambda = symmetric_eigenvalues(M);
    double lmax       = std::fmax(lambda[0], std::fmax(lambda[1], lambda[2]));
    if (!(lmax > 0))
        return std::nullopt;
    LimbFunction L;
    L.m_q    = Q;
    L.m_eye  = eye;
    L.m_fmax = lmax;
    return L;
}



std::optional<LimbFunction>
LimbFunction::orthographic(const Ellipsoid& e, const glm::dvec3& dir)
{
    LimbFunction L;
    const Quadric& Q   = e.quadric();
    L.m_q              = Q;
    L.m_orthographic   = true;
    L.m_dir            = glm::normalize(dir);
    const glm::dvec3 c = e.center();
    glm::dvec3 e1, e2;
    plane_frame(L.m_dir, e1, e2);
    // o = c + x1·e1 + x2·e2, d fixed: β = β0 + uᵀx, γ = Q(c) + (∇Q(c)=0)
    // + xᵀ(EᵀAE)x, α constant; f = β² - αγ.
    glm::dmat3 A  = Q.A();
    glm::dvec3 d  = L.m_dir;
    double alpha  = glm::dot(d, A * d);
    double beta0  = glm::dot(d, A * c) + 0.5 * glm::dot(Q.b(), d);
    glm::dvec3 Ad = A * d;
    glm::dvec2 u  = { glm::dot(e1, Ad), glm::dot(e2, Ad) };
    glm::dvec3 gQ = Q.gradient(c);
    L.m_f0        = beta0 * beta0 - alpha * Q.eval(c);
    L.m_g         = beta0 * u
            - 0.5 * alpha * glm::dvec2(glm::dot(e1, gQ), glm::dot(e2, gQ));
    glm::dvec3 Ae1 = A * e1, Ae2 = A * e2;
    double a12 = glm::dot(e1, Ae2);
    glm::dmat2 EAE(glm::dot(e1, Ae1), a12, a12, glm::dot(e2, Ae2));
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
    return perspective(e, camera.position());
}



double
LimbFunction::f(const glm::dvec3& o, const glm::dvec3& d) const
{
    if (m_orthographic)
        return quarter_discriminant(o, m_dir);
    // f is homogeneous of degree 2 in d: divided by |d|², it is f for the
    // unit direction (model.md §7.1, revision 2).
    return quarter_discriminant(m_eye, d) / glm::dot(d, d);
}

}  // namespace gardner
