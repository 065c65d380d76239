// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The limb function g (model.md §7.1, eq. 10, revision 2).  The test
// computes f = β² - αγ itself from its own description of each ellipsoid,
// finds silhouette rays by bisection on that discriminant and the maximum of
// f (over unit directions for a pinhole camera, over the image plane for an
// orthographic one) by a dense grid search with refinement, and checks
// LimbFunction against them.

#include "gardner/camera.h"
#include "gardner/limb.h"
#include "gardner/quadric.h"
#include "gardner/util/math.h"
#include "test_support.h"

#include "test_matrix.h"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

using gardner::Camera;
using gardner::Ellipsoid;
using gardner::LimbFunction;
using gardner::Ray;
using gardner_test::M3;
using glm::dvec3;

namespace {

using gardner::kPi;

/// splitmix64: a portable, deterministic source of test directions.
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed)
        : s(seed)
    {
    }
    double uniform(double a, double b)
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z          = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z          = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z          = z ^ (z >> 31);
        return a + (b - a) * (double(z >> 11) * 0x1.0p-53);
    }
    dvec3 unit()
    {
        for (;;) {
            double x = uniform(-1, 1), y = uniform(-1, 1), z = uniform(-1, 1);
            dvec3 v(x, y, z);
            double l = glm::length(v);
            if (l > 0.1 && l <= 1)
                return v / l;
        }
    }
};

/// Rz(c)·Ry(b)·Rx(a), angles in degrees (model.md §2: X applied first).
M3
rotation_zyx(const dvec3& deg)
{
    double a = deg.x * kPi / 180, b = deg.y * kPi / 180, c = deg.z * kPi / 180;
    M3 Rx { { { 1, 0, 0 },
              { 0, std::cos(a), -std::sin(a) },
              { 0, std::sin(a), std::cos(a) } } };
    M3 Ry { { { std::cos(b), 0, std::sin(b) },
              { 0, 1, 0 },
              { -std::sin(b), 0, std::cos(b) } } };
    M3 Rz { { { std::cos(c), -std::sin(c), 0 },
              { std::sin(c), std::cos(c), 0 },
              { 0, 0, 1 } } };
    return Rz * Ry * Rx;
}

/// The test's own ellipsoid: Q(p) = |D⁻¹Rᵀ(p - c)|² - 1.
struct TestEllipsoid {
    dvec3 c, r;
    M3 R, Rt;
    TestEllipsoid(const dvec3& c_, const dvec3& r_, const dvec3& rot_deg)
        : c(c_)
        , r(r_)
        , R(rotation_zyx(rot_deg))
        , Rt(R.transposed())
    {
    }
    dvec3 local_dir(const dvec3& v) const { return (Rt * v) / r; }
    double Q(const dvec3& p) const
    {
        dvec3 u = local_dir(p - c);
        return glm::dot(u, u) - 1;
    }
    /// Q(o + s d) = α s² + 2β s + γ.
    void abg(const dvec3& o, const dvec3& d, double& alpha, double& beta,
             double& gamma) const
    {
        dvec3 a = local_dir(o - c), b = local_dir(d);
        alpha = glm::dot(b, b);
        beta  = glm::dot(a, b);
        gamma = glm::dot(a, a) - 1;
    }
    /// The quarter-discriminant f = β² - αγ (model.md §7.1).
    double f(const dvec3& o, const dvec3& d) const
    {
        double al, be, ga;
        abg(o, d, al, be, ga);
        return (be * be - al * ga) * library_scale2();
    }
    /// The library keeps eq. 2's coefficients times the power of two 2^-e
    /// that puts the largest of Q1..Q6 in [1, 2) (quadric.h; eq. 2 is
    /// homogeneous), so its f, quadratic in Q, is this f times 2^-2e.
    double library_scale2() const
    {
        auto q   = coefficients();
        double m = 0;
        for (int i = 0; i < 6; ++i)
            m = std::max(m, std::fabs(q[i]));
        double s = std::ldexp(1.0, -std::ilogb(m));
        return s * s;
    }
    /// The ray meets the surface at s > 0 (the origin being outside).
    bool hits(const dvec3& o, const dvec3& d) const
    {
        double al, be, ga;
        abg(o, d, al, be, ga);
        return be * be - al * ga > 0 && -be / al > 0;
    }
    /// Half-width of the ellipsoid along unit n: |D Rᵀ n|.
    double half_width(const dvec3& n) const
    {
        return glm::length((Rt * n) * r);
    }
    double max_radius() const { return std::max(r.x, std::max(r.y, r.z)); }
    /// The same Q as eq. 2 coefficients (A = R D⁻² Rᵀ), so that the
    /// library's f has the test's scale.
    std::array<double, 10> coefficients() const
    {
        M3 D {};
        for (int k = 0; k < 3; ++k)
            D.m[k][k] = 1 / (r[k] * r[k]);
        M3 A     = R * D * Rt;
        dvec3 Ac = A * c;
        return { A.m[0][0],     A.m[1][1],          A.m[2][2], 2 * A.m[0][1],
                 2 * A.m[1][2], 2 * A.m[0][2],      -2 * Ac.x, -2 * Ac.y,
                 -2 * Ac.z,     glm::dot(c, Ac) - 1 };
    }
    Ellipsoid ellipsoid() const
    {
        std::string err;
        auto e = gardner_test::take(Ellipsoid::from_coefficients(coefficients()),
                                    &err);
        INFO(err);
        REQUIRE(e);
        return *e;
    }
};

/// An orthonormal frame (e1, e2) of the plane perpendicular to unit n.
void
frame(const dvec3& n, dvec3& e1, dvec3& e2)
{
    dvec3 a = std::fabs(n.z) < 0.8 ? dvec3(0, 0, 1) : dvec3(1, 0, 0);
    e1      = glm::normalize(glm::cross(n, a));
    e2      = glm::cross(n, e1);
}

/// A two-parameter family of rays: image coordinates → (origin, direction).
using RayFn = std::function<std::pair<dvec3, dvec3>(double, double)>;

/// A window of those image coordinates that holds the whole silhouette.
struct Window {
    double x0, y0, hw;
};

struct Best {
    double x, y, f;
};

/// The maximum of `F` over a window: a dense grid, then grids shrinking by
/// two around the best point (each keeping four steps of margin).
template<class F>
Best
argmax2d(const F& fn, const Window& w)
{
    Best b { w.x0, w.y0, fn(w.x0, w.y0) };
    auto scan = [&](double cx, double cy, double half, int n) {
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                double x = cx - half + 2 * half * i / (n - 1);
                double y = cy - half + 2 * half * j / (n - 1);
                double v = fn(x, y);
                if (v > b.f)
                    b = { x, y, v };
            }
    };
    scan(w.x0, w.y0, w.hw, 81);
    double half = w.hw / 10;
    for (int it = 0; it < 48; ++it, half /= 2)
        scan(b.x, b.y, half, 17);
    return b;
}

/// g = 0 on silhouette rays found by bisection along rows of the window.
/// Returns how many were checked.
int
check_silhouette(const LimbFunction& L, const TestEllipsoid& t,
                 const RayFn& ray, const Window& w)
{
    auto disc = [&](double x, double y) {
        auto od = ray(x, y);
        return t.f(od.first, od.second);
    };
    int found = 0;
    for (int row = 1; row < 48; ++row) {
        double y    = w.y0 - w.hw + 2 * w.hw * row / 48;
        const int n = 300;
        double xa = w.x0 - w.hw, fa = disc(xa, y);
        for (int i = 1; i <= n; ++i) {
            double xb = w.x0 - w.hw + 2 * w.hw * i / n, fb = disc(xb, y);
            if ((fa > 0) != (fb > 0)) {
                double lo = xa, hi = xb, flo = fa;
                for (int it = 0; it < 100 && lo < hi; ++it) {
                    double mid = 0.5 * (lo + hi);
                    if (mid <= lo || mid >= hi)
                        break;
                    if ((disc(mid, y) > 0) == (flo > 0))
                        lo = mid;
                    else
                        hi = mid;
                }
                double xs = 0.5 * (lo + hi);
                auto od   = ray(xs, y);
                double al, be, ga;
                t.abg(od.first, od.second, al, be, ga);
                if (-be / al > 0) {  // tangent ahead of the origin
                    INFO("silhouette ray at " << xs << ", " << y);
                    CHECK(std::fabs(L.g(od.first, od.second)) < 1e-6);
                    ++found;
                }
            }
            xa = xb;
            fa = fb;
        }
    }
    return found;
}

/// g = 1 at the maximum of f found by search, and that maximum is fmax.
void
check_maximum(const LimbFunction& L, const TestEllipsoid& t, const RayFn& ray,
              const Window& w)
{
    Best b = argmax2d(
        [&](double x, double y) {
            auto od = ray(x, y);
            return t.f(od.first, od.second);
        },
        w);
    // The maximum lies inside the window, not on its edge.
    CHECK(std::fabs(b.x - w.x0) < 0.9 * w.hw);
    CHECK(std::fabs(b.y - w.y0) < 0.9 * w.hw);
    CHECK(b.f > 0);
    CHECK(L.fmax() == Approx(b.f).epsilon(1e-9));
    auto od = ray(b.x, b.y);
    CHECK(L.g(od.first, od.second) == Approx(1).margin(1e-6));
}

/// g ≤ 1 everywhere, g > 0 on rays that hit, g < 0 on rays that miss.
void
check_signs(const LimbFunction& L, const TestEllipsoid& t, const RayFn& ray,
            const Window& w, double fscale)
{
    int hit = 0, miss = 0;
    for (int j = 0; j <= 60; ++j)
        for (int i = 0; i <= 60; ++i) {
            double x = w.x0 - w.hw + 2 * w.hw * i / 60;
            double y = w.y0 - w.hw + 2 * w.hw * j / 60;
            auto od  = ray(x, y);
            double g = L.g(od.first, od.second);
            CHECK(g <= 1 + 1e-12);
            if (std::fabs(t.f(od.first, od.second)) < 1e-9 * fscale)
                continue;  // on the limb to rounding
            if (t.hits(od.first, od.second)) {
                CHECK(g > 0);
                ++hit;
            } else {
                CHECK(g < 0);
                ++miss;
            }
        }
    CHECK(hit > 80);
    CHECK(miss > 80);
}

/// A pinhole setting: an eye, a view direction n, the ellipsoid in front of
/// the eye's plane.  ray() is the family d = n + x·e1 + y·e2 (the focal
/// plane of a camera looking along n).
struct PerspectiveCase {
    TestEllipsoid t;
    dvec3 eye, n;
    RayFn ray() const
    {
        dvec3 e1, e2;
        frame(n, e1, e2);
        dvec3 nn = n, o = eye;
        return [=](double x, double y) {
            return std::make_pair(o, nn + x * e1 + y * e2);
        };
    }
    Window window() const
    {
        // Centre of the window: where the ray to the centre meets d·n = 1.
        dvec3 e1, e2;
        frame(n, e1, e2);
        dvec3 v     = t.c - eye;
        double dist = glm::dot(v, n);
        dvec3 p     = v / dist;
        double hw   = 1.6 * t.max_radius() / (dist - t.max_radius());
        return { glm::dot(p, e1), glm::dot(p, e2), hw };
    }
};

std::vector<PerspectiveCase>
perspective_cases()
{
    std::vector<PerspectiveCase> cases;
    auto add = [&](TestEllipsoid t, dvec3 eye, dvec3 look_offset) {
        dvec3 n = glm::normalize(t.c - eye + look_offset);
        cases.push_back({ t, eye, n });
    };
    // Axis-aligned, camera off the ellipsoid's axes and looking off-centre.
    add(TestEllipsoid({ 0, 20, 3 }, { 4, 2, 3 }, { 0, 0, 0 }), { 5, 0, 1 },
        { 1, 0, -0.5 });
    // Rotated, camera off-axis.
    add(TestEllipsoid({ 2, 15, 4 }, { 3, 1.5, 2 }, { 20, -35, 50 }),
        { -3, 0, 1 }, { -1, 0, 1.5 });
    // Rotated and elongated, seen from below and close.
    add(TestEllipsoid({ -1, 3, 9 }, { 5, 1, 2 }, { 70, 10, -40 }),
        { 0.5, -1, 0 }, { 0.5, 0.5, 0 });
    // A sphere off the view axis.
    add(TestEllipsoid({ 1, 12, -2 }, { 2, 2, 2 }, { 0, 0, 0 }), { 0, 0, 0 },
        { 2, 0, 1 });
    for (const auto& pc : cases) {
        // Precondition: in front of the eye's plane, and the eye outside.
        REQUIRE(glm::dot(pc.t.c - pc.eye, pc.n) - pc.t.half_width(pc.n) > 0);
        REQUIRE(pc.t.Q(pc.eye) > 0);
    }
    return cases;
}

/// A big ellipsoid beside the camera: it reaches behind the plane through
/// the eye perpendicular to `forward`, where revision 1's image-plane f had
/// no maximum.
struct StraddleCase {
    TestEllipsoid t;
    dvec3 eye, forward;
};

std::vector<StraddleCase>
straddle_cases()
{
    std::vector<StraddleCase> cases = {
        { TestEllipsoid({ 6, 2, 0.5 }, { 4, 7, 3 }, { 10, 20, 30 }),
          { 0, 0, 0 },
          { 0, 1, 0 } },
        { TestEllipsoid({ -3, 1, 12 }, { 6, 5, 9 }, { -40, 15, 75 }),
          { 1, -2, 2 },
          glm::normalize(dvec3(0.2, 1, 0.3)) },
    };
    for (const auto& sc : cases) {
        // Preconditions: the eye outside, the ellipsoid on both sides of the
        // plane through the eye perpendicular to forward.
        double along = glm::dot(sc.t.c - sc.eye, sc.forward);
        REQUIRE(sc.t.Q(sc.eye) > 0);
        REQUIRE(std::fabs(along) < sc.t.half_width(sc.forward));
    }
    return cases;
}

/// Every pinhole setting above as (ellipsoid, eye).
std::vector<std::pair<TestEllipsoid, dvec3>>
eye_settings()
{
    std::vector<std::pair<TestEllipsoid, dvec3>> s;
    for (const auto& pc : perspective_cases())
        s.push_back({ pc.t, pc.eye });
    for (const auto& sc : straddle_cases())
        s.push_back({ sc.t, sc.eye });
    return s;
}

/// f for the unit ray direction, f(d)/|d|² (model.md §7.1, revision 2: f is
/// homogeneous of degree 2 in d).
double
unit_f(const TestEllipsoid& t, const dvec3& eye, const dvec3& d)
{
    return t.f(eye, d) / glm::dot(d, d);
}

/// The cone axis found by search: the unit direction a maximising
/// f(a)/|a|² over a window of ±63° about the direction to the centre
/// (which lies inside the silhouette cone, as the axis does); `lambda` is
/// that maximum.
dvec3
cone_axis_by_search(const TestEllipsoid& t, const dvec3& eye, double& lambda)
{
    dvec3 m = glm::normalize(t.c - eye), e1, e2;
    frame(m, e1, e2);
    auto rq = [&](double x, double y) {
        return unit_f(t, eye, m + x * e1 + y * e2);
    };
    const Window w { 0, 0, 2.0 };
    Best b = argmax2d(rq, w);
    // The maximum lies inside the window, not on its edge.
    CHECK(std::hypot(b.x, b.y) < 0.9 * w.hw);
    lambda = b.f;
    return glm::normalize(m + b.x * e1 + b.y * e2);
}

/// The camera's own rays, by pixel position.
RayFn
camera_rays(const Camera& cam)
{
    return [cam](double px, double py) {
        Ray r = cam.generate_ray(px, py);
        return std::make_pair(r.o, r.d);
    };
}

/// An orthographic setting: parallel rays along n from a plane behind the
/// ellipsoid's centre.
struct OrthoCase {
    TestEllipsoid t;
    dvec3 n, offset;
    RayFn ray() const
    {
        dvec3 e1, e2;
        frame(n, e1, e2);
        dvec3 nn = n, base = t.c - 4 * t.max_radius() * n + offset;
        return [=](double x, double y) {
            return std::make_pair(base + x * e1 + y * e2, nn);
        };
    }
    Window window() const
    {
        dvec3 e1, e2;
        frame(n, e1, e2);
        return { -glm::dot(offset, e1), -glm::dot(offset, e2),
                 1.2 * t.max_radius() };
    }
};

std::vector<OrthoCase>
ortho_cases()
{
    return {
        { TestEllipsoid({ 0, 0, 0 }, { 3, 1, 2 }, { 0, 0, 0 }),
          glm::normalize(dvec3(0.3, 1, -0.2)),
          { 0.4, 0, 0.7 } },
        { TestEllipsoid({ 5, -2, 7 }, { 2, 4, 1 }, { 30, 60, -20 }),
          glm::normalize(dvec3(-1, 0.5, 0.25)),
          { 1, 1, -1 } },
    };
}

}  // namespace



TEST_CASE("Limb, perspective: g = 0 on silhouette rays", "[limb]")
{
    for (const auto& pc : perspective_cases()) {
        auto L = LimbFunction::perspective(pc.t.ellipsoid(), pc.eye);
        REQUIRE(L);
        CHECK(check_silhouette(*L, pc.t, pc.ray(), pc.window()) >= 20);
    }
}

TEST_CASE("Limb, perspective: fmax is the maximum of f/|d|² over directions "
          "and g is 1 on the cone axis",
          "[limb]")
{
    // model.md §7.1, revision 2: the maximum over unit directions, found
    // here by search, for ellipsoids in front of the eye and for ellipsoids
    // reaching behind it.
    for (const auto& s : eye_settings()) {
        const TestEllipsoid& t = s.first;
        const dvec3 eye        = s.second;
        auto L                 = LimbFunction::perspective(t.ellipsoid(), eye);
        REQUIRE(L);
        double lambda;
        dvec3 a = cone_axis_by_search(t, eye, lambda);
        REQUIRE(lambda > 0);
        CHECK(L->fmax() == Approx(lambda).epsilon(1e-9));
        CHECK(L->g(eye, a) == Approx(1).margin(1e-9));
        CHECK(L->g(eye, 4.5 * a) == Approx(1).margin(1e-9));
        // The axis is inside the silhouette: its ray hits.
        CHECK(t.hits(eye, a));
    }
}

TEST_CASE("Limb, perspective: g is f/|d|² over that maximum for every "
          "direction",
          "[limb]")
{
    Rng rng(14);
    for (const auto& s : eye_settings()) {
        const TestEllipsoid& t = s.first;
        const dvec3 eye        = s.second;
        auto L                 = LimbFunction::perspective(t.ellipsoid(), eye);
        REQUIRE(L);
        double lambda;
        cone_axis_by_search(t, eye, lambda);
        for (int i = 0; i < 200; ++i) {
            // All of the sphere of directions, at assorted lengths.
            dvec3 d = rng.uniform(0.01, 100) * rng.unit();
            CHECK(L->g(eye, d)
                  == Approx(unit_f(t, eye, d) / lambda)
                         .epsilon(1e-9)
                         .margin(1e-9));
        }
    }
}

TEST_CASE("Limb, perspective: g <= 1, > 0 on rays that hit, < 0 on rays that "
          "miss",
          "[limb]")
{
    for (const auto& pc : perspective_cases()) {
        auto L = LimbFunction::perspective(pc.t.ellipsoid(), pc.eye);
        REQUIRE(L);
        check_signs(*L, pc.t, pc.ray(), pc.window(), L->fmax());
    }
    // Over all directions, behind the eye too.  f is even in d, so a ray whose
    // line meets the ellipsoid behind the eye has the g of the opposite
    // ray, which hits (no such ray reaches the ellipsoid, so no caller
    // uses its g).
    Rng rng(15);
    for (const auto& s : eye_settings()) {
        const TestEllipsoid& t = s.first;
        const dvec3 eye        = s.second;
        auto L                 = LimbFunction::perspective(t.ellipsoid(), eye);
        REQUIRE(L);
        const dvec3 to_c = glm::normalize(t.c - eye);
        int hit = 0, behind = 0, miss = 0;
        for (int i = 0; i < 4000; ++i) {
            // About the directions to the centre and away from it.
            dvec3 d = glm::normalize(to_c + 0.8 * rng.unit());
            if (i % 2)
                d = -d;
            double g = L->g(eye, d);
            CHECK(g <= 1 + 1e-12);
            if (std::fabs(t.f(eye, d)) < 1e-9 * L->fmax())
                continue;  // on the limb to rounding
            if (t.hits(eye, d)) {
                CHECK(g > 0);
                ++hit;
            } else if (t.hits(eye, -d)) {
                CHECK(g == Approx(L->g(eye, -d)).epsilon(1e-12));
                ++behind;
            } else {
                CHECK(g < 0);
                ++miss;
            }
        }
        CHECK(hit > 20);
        CHECK(behind > 20);
        CHECK(miss > 20);
    }
}

TEST_CASE("Limb, perspective: g depends on the ray's direction only", "[limb]")
{
    // Any positive multiple of a direction is the same ray.
    const auto pc = perspective_cases()[1];
    auto L        = LimbFunction::perspective(pc.t.ellipsoid(), pc.eye);
    REQUIRE(L);
    Rng rng(11);
    for (int i = 0; i < 50; ++i) {
        dvec3 d  = glm::normalize(pc.t.c - pc.eye) + 0.2 * rng.unit();
        double g = L->g(pc.eye, d);
        CHECK(L->g(pc.eye, 3.7 * d) == Approx(g).margin(1e-12));
        CHECK(L->g(pc.eye, 0.01 * d) == Approx(g).margin(1e-12));
    }
}

TEST_CASE("Limb, perspective: a sphere seen head-on has "
          "g = 1 - (D²/r²)·sin²θ",
          "[limb]")
{
    // Eye at distance D from the centre, θ the angle of the unit ray u from
    // the direction to the centre; A = I: α = 1, β = -D·cos θ,
    // γ = D² - r², so f(u) = r² - D²·sin²θ and fmax = f(θ = 0) = r².
    // Through for_camera with the camera looking at the centre, and with
    // it turned 90° so that the sphere straddles the camera's plane: the
    // same g (model.md §7.1, revision 2).
    const dvec3 c(3, 8, 5), eye(-1, -2, 0.5);
    const double r = 1.5, D = glm::length(c - eye);
    std::array<double, 10> q = {
        1, 1, 1, 0, 0, 0, -2 * c.x, -2 * c.y, -2 * c.z, glm::dot(c, c) - r * r
    };
    auto e = Ellipsoid::from_coefficients(q);
    REQUIRE(e);
    const dvec3 n = glm::normalize(c - eye);
    dvec3 e1, e2;
    frame(n, e1, e2);
    auto at   = Camera::pinhole(eye, n, { 0, 0, 1 }, 40, 64, 64);
    auto side = Camera::pinhole(eye, e1, n, 40, 64, 64);
    REQUIRE(at);
    REQUIRE(side);
    for (const Camera& cam : { *at, *side }) {
        auto L = LimbFunction::for_camera(*e, cam);
        REQUIRE(L);
        CHECK(L->fmax() == Approx(r * r).epsilon(1e-12));
        // The maximum is the ray through the centre.
        CHECK(L->g(eye, c - eye) == Approx(1).margin(1e-12));
        for (double theta : { 0.0, 0.01, 0.03, 0.06, 0.1, 0.12, 0.13 })
            for (double phi : { 0.0, 1.0, 2.5, 4.0 }) {
                dvec3 u = std::cos(theta) * n
                          + std::sin(theta)
                                * (std::cos(phi) * e1 + std::sin(phi) * e2);
                double s    = std::sin(theta);
                double want = 1 - (D * D) / (r * r) * s * s;
                INFO("theta " << theta << " phi " << phi);
                CHECK(L->g(eye, u) == Approx(want).margin(1e-12));
                CHECK(L->g(eye, 2.5 * u) == Approx(want).margin(1e-12));
            }
        // The limb, at sin θ = r/D; outside it g < 0.
        double theta_limb = std::asin(r / D);
        dvec3 u_limb = std::cos(theta_limb) * n + std::sin(theta_limb) * e2;
        CHECK(std::fabs(L->g(eye, u_limb)) < 1e-12);
        dvec3 u_out = std::cos(0.2) * n + std::sin(0.2) * e1;
        CHECK(L->g(eye, u_out)
              == Approx(1 - (D * D) / (r * r) * std::pow(std::sin(0.2), 2))
                     .margin(1e-12));
        CHECK(L->g(eye, u_out) < 0);
    }
}

TEST_CASE("Limb, for_camera: g of a ray does not change when the camera "
          "turns about its eye",
          "[limb]")
{
    // model.md §7.1, revision 2.  Three cameras at the same eye: one
    // looking at the ellipsoid, one turned so that the ellipsoid straddles
    // its plane (revision 1 had no maximum there), one looking away and
    // rolled.  Each gives a world direction as its own d, the focal-plane
    // point at distance 1; g must be the same for all three.
    for (const auto& s : eye_settings()) {
        const TestEllipsoid& t = s.first;
        const dvec3 eye        = s.second;
        const dvec3 to_c       = glm::normalize(t.c - eye);
        const dvec3 side       = glm::normalize(glm::cross(to_c, { 0, 0, 1 }));
        auto at     = Camera::pinhole(eye, to_c, { 0, 0, 1 }, 70, 48, 36);
        auto beside = Camera::pinhole(eye, side, { 0.3, -0.2, 1 }, 100, 48, 36);
        auto away   = Camera::pinhole(eye, -to_c + 0.3 * side, { 1, 0.2, 0.1 },
                                      60, 48, 36);
        REQUIRE(at);
        REQUIRE(beside);
        REQUIRE(away);
        // Precondition: the ellipsoid straddles the second camera's plane.
        REQUIRE(std::fabs(glm::dot(t.c - eye, beside->forward()))
                < t.half_width(beside->forward()));
        Ellipsoid e = t.ellipsoid();
        auto La     = LimbFunction::for_camera(e, *at);
        auto Lb     = LimbFunction::for_camera(e, *beside);
        auto Lw     = LimbFunction::for_camera(e, *away);
        REQUIRE(La);
        REQUIRE(Lb);
        REQUIRE(Lw);
        CHECK(Lb->fmax() == Approx(La->fmax()).epsilon(1e-12));
        CHECK(Lw->fmax() == Approx(La->fmax()).epsilon(1e-12));
        // The rays of the first two cameras, as each camera states them.
        int compared = 0;
        for (const Camera* cam : { &*at, &*beside })
            for (int j = 0; j < 36; j += 2)
                for (int i = 0; i < 48; i += 2) {
                    Ray ray  = cam->generate_ray(i + 0.5, j + 0.5);
                    double g = La->g(ray.o, ray.d);
                    for (const Camera* other : { &*beside, &*away }) {
                        double along = glm::dot(ray.d, other->forward());
                        if (!(along > 0.05))
                            continue;  // behind that camera: not its ray
                        dvec3 d_other  = ray.d / along;
                        const auto& Lo = other == &*beside ? Lb : Lw;
                        INFO("pixel " << i << "," << j << " g " << g);
                        CHECK(Lo->g(eye, d_other)
                              == Approx(g).epsilon(1e-12).margin(1e-13));
                        ++compared;
                    }
                }
        CHECK(compared > 300);
    }
}

TEST_CASE("Limb, for_camera: a pinhole camera's rays", "[limb]")
{
    // The camera's own rays d = forward + ...: silhouette, maximum, signs.
    const TestEllipsoid t({ 2, 15, 4 }, { 3, 1.5, 2 }, { 20, -35, 50 });
    const dvec3 eye(-3, 0, 1);
    auto cam = Camera::pinhole(eye, t.c - eye + dvec3(-1, 0, 1.5), { 0, 0, 1 },
                               40, 160, 120);
    REQUIRE(cam);
    auto L = LimbFunction::for_camera(t.ellipsoid(), *cam);
    REQUIRE(L);
    RayFn ray = camera_rays(*cam);
    const Window w { 80, 60, 80 };
    CHECK(check_silhouette(*L, t, ray, w) >= 20);
    double lambda;
    dvec3 a = cone_axis_by_search(t, eye, lambda);
    CHECK(L->fmax() == Approx(lambda).epsilon(1e-9));
    CHECK(L->g(eye, a) == Approx(1).margin(1e-9));
    // The brightest pixel is where the axis crosses the image: g is at
    // most 1 on the pixel grid and within the curvature of 1 beside it.
    double best = -1e300;
    for (int j = 0; j < 120; ++j)
        for (int i = 0; i < 160; ++i) {
            Ray r = cam->generate_ray(i + 0.5, j + 0.5);
            best  = std::max(best, L->g(r.o, r.d));
        }
    CHECK(best <= 1 + 1e-12);
    CHECK(best > 0.99);
    check_signs(*L, t, ray, w, L->fmax());
}

TEST_CASE("Limb, orthographic: a sphere seen head-on has g = 1 - rho²/r²",
          "[limb]")
{
    // d fixed and unit, A = I: f(ρ) = r² - ρ², ρ the distance of the ray
    // from the centre.
    const dvec3 c(-2, 4, 1);
    const double r           = 2.5;
    std::array<double, 10> q = {
        1, 1, 1, 0, 0, 0, -2 * c.x, -2 * c.y, -2 * c.z, glm::dot(c, c) - r * r
    };
    auto e = Ellipsoid::from_coefficients(q);
    REQUIRE(e);
    const dvec3 dir = glm::normalize(dvec3(0.2, -1, 0.4));
    auto cam = Camera::orthographic(c - 10.0 * dir, dir, { 0, 0, 1 }, 6, 64,
                                    64);
    REQUIRE(cam);
    auto L = LimbFunction::for_camera(*e, *cam);
    REQUIRE(L);
    CHECK(L->fmax() == Approx(r * r).epsilon(1e-9));
    int tested = 0;
    for (int j = 0; j < 64; j += 3)
        for (int i = 0; i < 64; i += 3) {
            Ray ray     = cam->generate_ray(i + 0.5, j + 0.5);
            dvec3 v     = ray.o - c;
            double rho2 = glm::dot(v, v) - std::pow(glm::dot(v, dir), 2);
            CHECK(L->g(ray.o, ray.d)
                  == Approx(1 - rho2 / (r * r)).margin(1e-9));
            ++tested;
        }
    CHECK(tested > 400);
    // The ray through the centre, from anywhere along it.
    CHECK(L->g(c - 3.0 * dir, dir) == Approx(1).margin(1e-12));
    CHECK(L->g(c + 7.0 * dir, dir) == Approx(1).margin(1e-12));
}

TEST_CASE("Limb, orthographic: g = 0 on silhouette rays", "[limb]")
{
    for (const auto& oc : ortho_cases()) {
        auto L = LimbFunction::orthographic(oc.t.ellipsoid(), 2.0 * oc.n);
        REQUIRE(L);
        CHECK(check_silhouette(*L, oc.t, oc.ray(), oc.window()) >= 20);
    }
}

TEST_CASE("Limb, orthographic: fmax is the maximum of f and g is 1 there",
          "[limb]")
{
    for (const auto& oc : ortho_cases()) {
        auto L = LimbFunction::orthographic(oc.t.ellipsoid(), oc.n);
        REQUIRE(L);
        check_maximum(*L, oc.t, oc.ray(), oc.window());
    }
}

TEST_CASE("Limb, orthographic: g <= 1, > 0 on rays that hit, < 0 on rays that "
          "miss",
          "[limb]")
{
    for (const auto& oc : ortho_cases()) {
        auto L = LimbFunction::orthographic(oc.t.ellipsoid(), oc.n);
        REQUIRE(L);
        check_signs(*L, oc.t, oc.ray(), oc.window(), L->fmax());
    }
}

TEST_CASE("Limb, orthographic: H is the plane polynomial of f", "[limb]")
{
    for (const auto& oc : ortho_cases()) {
        auto L = LimbFunction::orthographic(oc.t.ellipsoid(), oc.n);
        REQUIRE(L);
        auto ray = oc.ray();
        auto f   = [&](double x, double y) {
            auto od = ray(x, y);
            return oc.t.f(od.first, od.second);
        };
        double f0    = f(0, 0);
        double hxx   = (f(1, 0) - 2 * f0 + f(-1, 0)) / 2;
        double hyy   = (f(0, 1) - 2 * f0 + f(0, -1)) / 2;
        double hxy   = (f(1, 1) - f(1, -1) - f(-1, 1) + f(-1, -1)) / 8;
        glm::dmat2 H = L->H();
        CHECK(H[0][0] + H[1][1] == Approx(hxx + hyy).epsilon(1e-9));
        CHECK(H[0][0] * H[1][1] - H[0][1] * H[1][0]
              == Approx(hxx * hyy - hxy * hxy).epsilon(1e-8));
    }
}

TEST_CASE("Limb, for_camera: an orthographic camera's rays", "[limb]")
{
    const TestEllipsoid t({ 5, -2, 7 }, { 2, 4, 1 }, { 30, 60, -20 });
    const dvec3 dir = glm::normalize(dvec3(-1, 0.5, 0.25));
    auto cam = Camera::orthographic(t.c - 20.0 * dir + dvec3(0.5, 0.5, 0.5),
                                    dir, { 0, 0, 1 }, 12, 120, 120);
    REQUIRE(cam);
    auto L = LimbFunction::for_camera(t.ellipsoid(), *cam);
    REQUIRE(L);
    RayFn ray = [&](double px, double py) {
        Ray r = cam->generate_ray(px, py);
        return std::make_pair(r.o, r.d);
    };
    const Window w { 60, 60, 60 };
    CHECK(check_silhouette(*L, t, ray, w) >= 20);
    check_maximum(*L, t, ray, w);
    check_signs(*L, t, ray, w, L->fmax());
}

TEST_CASE("Limb: a camera inside the ellipsoid sees it as absent", "[limb]")
{
    const TestEllipsoid t({ 1, 2, 3 }, { 4, 2, 3 }, { 15, 25, 35 });
    Ellipsoid e = t.ellipsoid();
    Rng rng(12);
    for (int i = 0; i < 20; ++i) {
        dvec3 eye = t.c + t.R * (t.r * (rng.unit() * rng.uniform(0, 0.95)));
        REQUIRE(t.Q(eye) < 0);
        CHECK_FALSE(LimbFunction::perspective(e, eye));
        dvec3 n  = rng.unit();
        auto cam = Camera::pinhole(eye, n, glm::cross(n, rng.unit()), 60, 8, 8);
        REQUIRE(cam);
        CHECK_FALSE(LimbFunction::for_camera(e, *cam));
    }
}

TEST_CASE("Limb, for_camera: an ellipsoid straddling the camera's plane: g = 0 "
          "on the camera's silhouette rays",
          "[limb]")
{
    for (const auto& sc : straddle_cases()) {
        auto cam = Camera::pinhole(sc.eye, sc.forward, { 0, 0, 1 }, 90, 200,
                                   150);
        REQUIRE(cam);
        auto L = LimbFunction::for_camera(sc.t.ellipsoid(), *cam);
        REQUIRE(L);
        // Rows across (and beyond) the image.
        CHECK(check_silhouette(*L, sc.t, camera_rays(*cam), { 100, 75, 200 })
              >= 10);
    }
}

TEST_CASE("Limb, for_camera: an ellipsoid straddling the camera's plane: g "
          "<= 1, > 0 on the camera's rays that hit, < 0 on those that miss",
          "[limb]")
{
    for (const auto& sc : straddle_cases()) {
        auto cam = Camera::pinhole(sc.eye, sc.forward, { 0, 0, 1 }, 90, 200,
                                   150);
        REQUIRE(cam);
        auto L = LimbFunction::for_camera(sc.t.ellipsoid(), *cam);
        REQUIRE(L);
        check_signs(*L, sc.t, camera_rays(*cam), { 100, 75, 100 }, L->fmax());
    }
}
