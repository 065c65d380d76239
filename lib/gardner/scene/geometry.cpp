// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/scene/geometry.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace gardner::scene {

namespace {

    /// tan(vfov/2)·aspect and tan(vfov/2) (pinhole), or half the view's width
    /// and height (orthographic), from the camera's own ray differentials.
    void half_extents(const Camera& camera, double& half_w, double& half_h)
    {
        Ray r  = camera.generate_ray(0, 0);
        bool o = camera.is_orthographic();
        half_w = glm::length(o ? r.dodu : r.dddu) * camera.width() / 2;
        half_h = glm::length(o ? r.dodv : r.dddv) * camera.height() / 2;
    }

    /// [lo, hi] in image-plane units to a pixel range along an axis of `n`
    /// pixels, one pixel of margin either side.
    void to_pixels(double lo, double hi, int n, int& p0, int& p1)
    {
        lo = std::max(lo, -1.0);
        hi = std::min(hi, double(n) + 1);
        if (!(lo <= hi)) {
            p0 = p1 = 0;
            return;
        }
        p0 = std::max(0, int(std::floor(lo)) - 1);
        p1 = std::min(n, int(std::floor(hi)) + 2);
    }

}  // namespace

PixelRect
screen_bounds(const Ellipsoid& e, const Camera& camera)
{
    const int W = camera.width(), H = camera.height();
    PixelRect all { 0, W, 0, H };
    double half_w, half_h;
    half_extents(camera, half_w, half_h);
    // The ellipsoid's support along a unit direction n is sqrt(nᵀ S n).
    glm::dvec3 c = e.center();
    glm::dmat3 S = e.shape();
    glm::dvec3 F = camera.forward(), R = camera.right(), U = camera.up();
    glm::dvec3 oc = c - camera.position();
    double cF = glm::dot(F, oc), cR = glm::dot(R, oc), cU = glm::dot(U, oc);
    double SFF = glm::dot(F, S * F), SRR = glm::dot(R, S * R),
           SUU = glm::dot(U, S * U);
    double aR0, aR1, aU0, aU1;  // image-plane extents along right and up
    if (camera.is_orthographic()) {
        aR0 = cR - std::sqrt(SRR);
        aR1 = cR + std::sqrt(SRR);
        aU0 = cU - std::sqrt(SUU);
        aU1 = cU + std::sqrt(SUU);
    } else {
        double reach = std::sqrt(SFF);
        if (cF + reach <= 0)
            return {};  // wholly behind the eye's plane: no ray meets it
        if (cF - reach <= 1e-9 * reach)
            return all;  // reaches behind the eye: no bounded silhouette
        // The plane through the eye containing the image column a = a0 has
        // normal n = R - a0·F; it touches the ellipsoid when
        // (n·(c-O))² = nᵀSn, a quadratic in a0 whose roots bound the
        // silhouette (likewise for rows with U).
        auto roots = [&](double cX, const glm::dvec3& X, double SXX, double& lo,
                         double& hi) {
            double SXF = glm::dot(X, S * F);
            double a2 = cF * cF - SFF, b = cX * cF - SXF, c0 = cX * cX - SXX;
            double disc = std::max(0.0, b * b - a2 * c0);
            lo          = (b - std::sqrt(disc)) / a2;
            hi          = (b + std::sqrt(disc)) / a2;
        };
        roots(cR, R, SRR, aR0, aR1);
        roots(cU, U, SUU, aU0, aU1);
    }
    // a = sx·half_w with px = (sx + 1)·W/2; b = sy·half_h, py = (1 - sy)·H/2.
    PixelRect r;
    to_pixels((aR0 / half_w + 1) * W / 2, (aR1 / half_w + 1) * W / 2, W, r.x0,
              r.x1);
    to_pixels((1 - aU1 / half_h) * H / 2, (1 - aU0 / half_h) * H / 2, H, r.y0,
              r.y1);
    if (!std::isfinite(aR0 + aR1 + aU0 + aU1))
        return all;
    return r.empty() ? PixelRect {} : r;
}

namespace {

    /// The part t > 0 of the line P + t·L inside `e`, [lo, hi]; false
    /// where there is none.  The line's two crossings, Q(P + t·L) = α t² +
    /// 2β t + γ = 0, wherever P is (Ellipsoid::intersect() wants P outside,
    /// and a point of a cluster is often inside a neighbour, or on its own
    /// surface).
    bool sun_chord(const Ellipsoid& e, const glm::dvec3& P, const glm::dvec3& L,
                   double& lo, double& hi)
    {
        const Quadric& Q = e.quadric();
        glm::dvec3 AL    = Q.A() * L;
        double alpha     = glm::dot(L, AL);
        double beta      = glm::dot(P, AL) + 0.5 * glm::dot(Q.b(), L);
        double gamma     = Q.eval(P);
        double disc      = beta * beta - alpha * gamma;
        if (!(disc > 0 && alpha > 0))
            return false;
        double root = std::sqrt(disc);
        lo          = std::max(0.0, (-beta - root) / alpha);
        hi          = (-beta + root) / alpha;
        return hi > lo;
    }

    /// The length of P + t·L, t > 0, inside `e`.
    double sun_chord_length(const Ellipsoid& e, const glm::dvec3& P,
                            const glm::dvec3& L)
    {
        double lo = 0, hi = 0;
        return sun_chord(e, P, L, lo, hi) ? hi - lo : 0.0;
    }

}  // namespace

double
sun_path_length(const Ellipsoid* const* ellipsoids, size_t n,
                const glm::dvec3& P, const glm::dvec3& L)
{
    // The chords [max(0, entry), exit], sorted and merged: the length of
    // their union.  A handful per cluster, so a small sort.
    thread_local std::vector<std::pair<double, double>> chords;
    chords.clear();
    for (size_t k = 0; k < n; ++k) {
        double lo = 0, hi = 0;
        if (sun_chord(*ellipsoids[k], P, L, lo, hi))
            chords.emplace_back(lo, hi);
    }
    std::sort(chords.begin(), chords.end());
    double length = 0, end = -HUGE_VAL;
    for (const auto& [lo, hi] : chords) {
        if (hi <= end)
            continue;
        length += hi - std::max(lo, end);
        end = hi;
    }
    return length;
}

double
sun_transmittance(const Ellipsoid* const* ellipsoids, size_t n,
                  const Ellipsoid& own, const glm::dvec3& P,
                  const glm::dvec3& L, const glm::dvec3& d, double chord,
                  double sigma, int samples)
{
    // The depths s_k = -ln(1 - u_k·(1 - e^(-σc)))/σ, u_k = (k + 1/2)/K: the
    // light the eye receives from behind P comes from depth s with weight
    // σe^(-σs) (model.md §10.9), here within the eye's chord c through own.
    const double keep = -std::expm1(-sigma * std::max(0.0, chord));
    double sum        = 0;
    for (int k = 0; k < samples; ++k) {
        double u     = (k + 0.5) / samples;
        double s     = keep > 0 ? -std::log1p(-u * keep) / sigma : 0.0;
        glm::dvec3 X = P + s * d;
        // The union's path outside own: own lies inside the union.
        double others = sun_path_length(ellipsoids, n, X, L)
                        - sun_chord_length(own, X, L);
        sum += std::exp(-sigma * std::max(0.0, others));
    }
    return std::exp(-sigma * sun_chord_length(own, P, L)) * sum / samples;
}

GroundShadowGrid::GroundShadowGrid(const glm::dvec3& L)
    : m_L(L)
{
}

void
GroundShadowGrid::add(const Ellipsoid& e)
{
    // The shadow is the ellipsoid's image under the projection along L onto
    // Z = 0, p -> (p.x - p.z·Lx/Lz, p.y - p.z·Ly/Lz): the ellipse of centre
    // A·c and shape A·S·Aᵀ, whose half-extents are sqrt(aᵀ S a), a A's rows.
    glm::dvec3 ax(1, 0, -m_L.x / m_L.z), ay(0, 1, -m_L.y / m_L.z);
    glm::dvec3 c = e.center();
    glm::dmat3 S = e.shape();
    double cx = glm::dot(ax, c), cy = glm::dot(ay, c);
    double hx = std::sqrt(std::max(0.0, glm::dot(ax, S * ax)));
    double hy = std::sqrt(std::max(0.0, glm::dot(ay, S * ay)));
    m_bounds.push_back({ cx - hx, cx + hx, cy - hy, cy + hy });
}

void
GroundShadowGrid::build()
{
    const size_t n = m_bounds.size();
    if (n == 0)
        return;
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    for (const Bounds& b : m_bounds) {
        x0 = std::min(x0, b.x0);
        x1 = std::max(x1, b.x1);
        y0 = std::min(y0, b.y0);
        y1 = std::max(y1, b.y1);
    }
    // Square cells, about one per ellipsoid, at most 1024 along a side.
    constexpr int kMaxCells = 1024;
    double w = std::max(x1 - x0, 1e-9), h = std::max(y1 - y0, 1e-9);
    m_cell = std::max(
        { std::sqrt(w * h / double(n)), w / kMaxCells, h / kMaxCells });
    m_x0      = x0;
    m_y0      = y0;
    m_nx      = std::clamp(int(std::ceil(w / m_cell)), 1, kMaxCells);
    m_ny      = std::clamp(int(std::ceil(h / m_cell)), 1, kMaxCells);
    auto cell = [&](double v, double origin, int cells) {
        return std::clamp(int(std::floor((v - origin) / m_cell)), 0, cells - 1);
    };
    // Two passes: count each cell's ellipsoids, then lay them out.
    m_start.assign(size_t(m_nx) * m_ny + 1, 0);
    std::vector<size_t> fill;
    for (int pass = 0; pass < 2; ++pass) {
        if (pass == 1) {
            for (size_t c = 1; c < m_start.size(); ++c)
                m_start[c] += m_start[c - 1];
            m_index.resize(m_start.back());
            fill.assign(m_start.begin(), m_start.end() - 1);
        }
        for (size_t k = 0; k < n; ++k) {
            const Bounds& b = m_bounds[k];
            for (int cy = cell(b.y0, m_y0, m_ny); cy <= cell(b.y1, m_y0, m_ny);
                 ++cy)
                for (int cx = cell(b.x0, m_x0, m_nx);
                     cx <= cell(b.x1, m_x0, m_nx); ++cx) {
                    size_t c = size_t(cy) * m_nx + cx;
                    if (pass == 0)
                        ++m_start[c + 1];
                    else
                        m_index[fill[c]++] = int(k);
                }
        }
    }
}

void
GroundShadowGrid::find(double X, double Y, std::vector<int>& out) const
{
    if (m_start.empty())
        return;
    double fx = std::floor((X - m_x0) / m_cell),
           fy = std::floor((Y - m_y0) / m_cell);
    if (!(fx >= 0 && fx < m_nx && fy >= 0 && fy < m_ny))
        return;
    size_t c = size_t(fy) * m_nx + size_t(fx);
    for (size_t k = m_start[c]; k < m_start[c + 1]; ++k) {
        const Bounds& b = m_bounds[size_t(m_index[k])];
        if (X >= b.x0 && X <= b.x1 && Y >= b.y0 && Y <= b.y1)
            out.push_back(m_index[k]);
    }
}

glm::dmat3
texture_rotation_matrix(const glm::dvec3& degrees)
{
    glm::dvec3 r = glm::radians(degrees);
    glm::dmat4 I(1.0);
    return glm::dmat3(glm::rotate(I, r.z, glm::dvec3(0, 0, 1))
                      * glm::rotate(I, r.y, glm::dvec3(0, 1, 0))
                      * glm::rotate(I, r.x, glm::dvec3(1, 0, 0)));
}

void
apply_haze(double distance, double visibility, const glm::dvec3& color,
           double* rgba)
{
    double tau = std::exp(-distance / visibility);  // Koschmieder
    for (int k = 0; k < 3; ++k)
        rgba[k] = rgba[k] * tau + color[k] * rgba[3] * (1 - tau);
}

std::vector<std::vector<int>>
sun_candidates(const std::vector<const Ellipsoid*>& group, const glm::dvec3& L)
{
    const size_t n = group.size();
    glm::dvec3 e1  = glm::normalize(glm::cross(L, std::fabs(L.z) < 0.9
                                                      ? glm::dvec3(0, 0, 1)
                                                      : glm::dvec3(1, 0, 0)));
    glm::dvec3 e2  = glm::cross(L, e1);
    std::vector<double> u(n), v(n), a(n), r(n), h(n);
    double cell = 0;
    for (size_t k = 0; k < n; ++k) {
        glm::dvec3 c = group[k]->center();
        glm::dmat3 S = group[k]->shape();
        u[k]         = glm::dot(c, e1);
        v[k]         = glm::dot(c, e2);
        a[k]         = glm::dot(c, L);
        r[k]         = std::sqrt(std::max(0.0, S[0][0] + S[1][1] + S[2][2]));
        h[k]         = std::sqrt(std::max(0.0, glm::dot(L, S * L)));
        cell         = std::max(cell, 2 * r[k]);
    }
    std::map<std::pair<int64_t, int64_t>, std::vector<int>> grid;
    auto at = [&](double x) { return int64_t(std::floor(x / cell)); };
    for (size_t k = 0; k < n; ++k)
        grid[{ at(u[k]), at(v[k]) }].push_back(int(k));
    std::vector<std::vector<int>> out(n);
    for (size_t i = 0; i < n; ++i) {
        int64_t cu = at(u[i]), cv = at(v[i]);
        for (int64_t du = -1; du <= 1; ++du)
            for (int64_t dv = -1; dv <= 1; ++dv) {
                auto found = grid.find({ cu + du, cv + dv });
                if (found == grid.end())
                    continue;
                for (int j : found->second) {
                    double dx = u[j] - u[i], dy = v[j] - v[i], rr = r[i] + r[j];
                    if (dx * dx + dy * dy <= rr * rr
                        && a[j] + h[j] >= a[i] - h[i])
                        out[i].push_back(j);
                }
            }
        std::sort(out[i].begin(), out[i].end());
    }
    return out;
}

}  // namespace gardner::scene
