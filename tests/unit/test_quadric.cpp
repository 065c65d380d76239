// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// Ellipsoids as quadrics (model.md §2, eq. 2).  Every expectation is computed
// here from the model's formulas (the polynomial written out, rotation
// matrices built by hand, the sphere/ray intersection in closed form), never
// by asking the code under test.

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
#include <limits>
#include <string>
#include <vector>

using Catch::Matchers::Contains;
using gardner::Ellipsoid;
using gardner::Quadric;
using gardner_test::M3;
using glm::dvec3;

namespace {

using gardner::kPi;

/// splitmix64: a portable, deterministic source of test points.
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed)
        : s(seed)
    {
    }
    double uniform()  // [0, 1)
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z          = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z          = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z          = z ^ (z >> 31);
        return double(z >> 11) * 0x1.0p-53;
    }
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    dvec3 vec(double a, double b)
    {
        double x = uniform(a, b), y = uniform(a, b);
        return { x, y, uniform(a, b) };
    }
    dvec3 unit()
    {
        for (;;) {
            dvec3 v  = vec(-1, 1);
            double l = glm::length(v);
            if (l > 0.1 && l <= 1)
                return v / l;
        }
    }
};

M3
rot_x(double deg)
{
    double a = deg * kPi / 180, c = std::cos(a), s = std::sin(a);
    return { { { 1, 0, 0 }, { 0, c, -s }, { 0, s, c } } };
}

M3
rot_y(double deg)
{
    double a = deg * kPi / 180, c = std::cos(a), s = std::sin(a);
    return { { { c, 0, s }, { 0, 1, 0 }, { -s, 0, c } } };
}

M3
rot_z(double deg)
{
    double a = deg * kPi / 180, c = std::cos(a), s = std::sin(a);
    return { { { c, -s, 0 }, { s, c, 0 }, { 0, 0, 1 } } };
}

/// model.md §2: Z·Y·X Euler angles, X applied first.
M3
rotation_zyx(const dvec3& deg)
{
    return rot_z(deg.z) * rot_y(deg.y) * rot_x(deg.x);
}

/// An ellipsoid described by the test itself.
struct TestEllipsoid {
    dvec3 c, r, rot;
    M3 R() const { return rotation_zyx(rot); }
    /// Local unit-sphere coordinates: D⁻¹Rᵀ(p - c).
    dvec3 local(const dvec3& p) const
    {
        dvec3 u = R().transposed() * (p - c);
        return u / r;
    }
    /// Q = |D⁻¹Rᵀ(p-c)|² - 1, negative inside.
    double Q(const dvec3& p) const
    {
        dvec3 u = local(p);
        return glm::dot(u, u) - 1;
    }
    dvec3 surface(const dvec3& u) const { return c + R() * (r * u); }
    /// The ten coefficients of the same Q, from A = R D⁻² Rᵀ.
    std::array<double, 10> coefficients() const
    {
        M3 Rm = R(), D {};
        for (int k = 0; k < 3; ++k)
            D.m[k][k] = 1 / (r[k] * r[k]);
        M3 A     = Rm * D * Rm.transposed();
        dvec3 Ac = A * c;
        return { A.m[0][0],     A.m[1][1],          A.m[2][2], 2 * A.m[0][1],
                 2 * A.m[1][2], 2 * A.m[0][2],      -2 * Ac.x, -2 * Ac.y,
                 -2 * Ac.z,     glm::dot(c, Ac) - 1 };
    }
};

/// eq. 2, written out.
double
eq2(const std::array<double, 10>& q, const dvec3& p)
{
    double X = p.x, Y = p.y, Z = p.z;
    return q[0] * X * X + q[1] * Y * Y + q[2] * Z * Z + q[3] * X * Y
           + q[4] * Y * Z + q[5] * X * Z + q[6] * X + q[7] * Y + q[8] * Z
           + q[9];
}

/// The partial derivatives of eq. 2, by hand.
dvec3
eq2_gradient(const std::array<double, 10>& q, const dvec3& p)
{
    double X = p.x, Y = p.y, Z = p.z;
    return { 2 * q[0] * X + q[3] * Y + q[5] * Z + q[6],
             2 * q[1] * Y + q[3] * X + q[4] * Z + q[7],
             2 * q[2] * Z + q[4] * Y + q[5] * X + q[8] };
}

/// Points spread evenly over the unit sphere (Fibonacci lattice).
std::vector<dvec3>
sphere_points(int n)
{
    std::vector<dvec3> pts;
    const double golden = kPi * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        double z = 1 - 2 * (i + 0.5) / n, rr = std::sqrt(1 - z * z);
        double phi = golden * i;
        pts.push_back({ rr * std::cos(phi), rr * std::sin(phi), z });
    }
    return pts;
}

const std::vector<TestEllipsoid>&
test_ellipsoids()
{
    static const std::vector<TestEllipsoid> list = {
        { { 0, 0, 0 }, { 1, 1, 1 }, { 0, 0, 0 } },
        { { 1.5, -2, 3 }, { 2, 0.5, 1.25 }, { 0, 0, 0 } },
        { { -4, 7, 1200 }, { 300, 80, 150 }, { 10, 20, 30 } },
        { { 0.25, 0.5, -1 }, { 3, 1, 2 }, { -70, 45, 160 } },
        { { 10, -20, 30 }, { 1000, 1, 1 }, { 5, -15, 25 } },
    };
    return list;
}

Ellipsoid
make(const TestEllipsoid& t)
{
    std::string err;
    auto e = gardner_test::take(Ellipsoid::from_center_radii(t.c, t.r, t.rot),
                                &err);
    INFO(err);
    REQUIRE(e);
    return *e;
}

/// Checks that `q` is refused and that the message names the reason.
void
check_rejected(const std::array<double, 10>& q, const std::string& reason)
{
    std::string err;
    auto e = gardner_test::take(Ellipsoid::from_coefficients(q), &err);
    CHECK_FALSE(e);
    CHECK_THAT(err, Contains(reason, Catch::CaseSensitive::No));
    // And without an error string, no crash and still nothing.
    CHECK_FALSE(Ellipsoid::from_coefficients(q));
}

}  // namespace



TEST_CASE("Quadric eval is the eq. 2 polynomial", "[quadric]")
{
    Rng rng(1);
    for (int trial = 0; trial < 200; ++trial) {
        Quadric Q;
        for (double& v : Q.q)
            v = rng.uniform(-3, 3);
        dvec3 p       = rng.vec(-5, 5);
        double expect = eq2(Q.q, p);
        double scale  = 0;  // rounding budget: sum of |terms|
        for (double v : Q.q)
            scale += std::fabs(v) * 25;
        CHECK(std::fabs(Q.eval(p) - expect) <= 1e-14 * scale);
    }
}

TEST_CASE("Quadric eval gives each coefficient its monomial", "[quadric]")
{
    // One coefficient at a time: Q1 X², Q2 Y², Q3 Z², Q4 XY, Q5 YZ, Q6 XZ,
    // Q7 X, Q8 Y, Q9 Z, Q0.
    const dvec3 p(2, 3, 5);
    const double monomial[10] = { 4, 9, 25, 6, 15, 10, 2, 3, 5, 1 };
    for (int i = 0; i < 10; ++i) {
        Quadric Q;
        Q.q[i] = 1;
        INFO("coefficient index " << i);
        CHECK(Q.eval(p) == monomial[i]);
    }
}

TEST_CASE("Quadric gradient matches central finite differences", "[quadric]")
{
    Rng rng(2);
    for (int trial = 0; trial < 100; ++trial) {
        Quadric Q;
        for (double& v : Q.q)
            v = rng.uniform(-2, 2);
        dvec3 p        = rng.vec(-3, 3);
        dvec3 g        = Q.gradient(p);
        const double h = 1e-4;
        for (int k = 0; k < 3; ++k) {
            dvec3 e(0.0);
            e[k]      = h;
            double fd = (eq2(Q.q, p + e) - eq2(Q.q, p - e)) / (2 * h);
            // Central differences are exact for a quadratic up to rounding.
            CHECK(g[k] == Approx(fd).margin(1e-8));
            CHECK(g[k] == Approx(eq2_gradient(Q.q, p)[k]).margin(1e-12));
        }
    }
}

TEST_CASE("Quadric A, b and c are the matrix form pᵀAp + bᵀp + c", "[quadric]")
{
    Quadric Q;
    Q.q          = { 1, 2, 3, 4, 5, 6, 7, 8, 9, 10 };
    glm::dmat3 A = Q.A();
    // Symmetric, diagonal Q1..Q3, off-diagonals half the cross terms.
    CHECK(A[0][0] == 1);
    CHECK(A[1][1] == 2);
    CHECK(A[2][2] == 3);
    CHECK(A[0][1] == 2);  // XY: Q4/2
    CHECK(A[1][0] == 2);
    CHECK(A[1][2] == 2.5);  // YZ: Q5/2
    CHECK(A[2][1] == 2.5);
    CHECK(A[0][2] == 3);  // XZ: Q6/2
    CHECK(A[2][0] == 3);
    CHECK(Q.b() == dvec3(7, 8, 9));
    CHECK(Q.c() == 10);
    Rng rng(3);
    for (int i = 0; i < 20; ++i) {
        dvec3 p = rng.vec(-4, 4);
        CHECK(glm::dot(p, A * p) + glm::dot(Q.b(), p) + Q.c()
              == Approx(eq2(Q.q, p)).epsilon(1e-13).margin(1e-12));
    }
}

TEST_CASE("from_center_radii: center + R·diag(r)·u lies on the surface",
          "[quadric]")
{
    const auto dirs = sphere_points(500);
    for (const auto& t : test_ellipsoids()) {
        Ellipsoid e  = make(t);
        double worst = 0;
        for (const dvec3& u : dirs)
            worst = std::max(worst, std::fabs(e.quadric().eval(t.surface(u))));
        INFO("radii " << t.r.x << "," << t.r.y << "," << t.r.z << " rotation "
                      << t.rot.x << "," << t.rot.y << "," << t.rot.z);
        // Q of the test's own form is O(1) a unit away; normalise the
        // library's Q the same way before comparing with zero.
        double scale = std::fabs(e.quadric().eval(t.c));
        CHECK(worst <= 1e-9 * scale);
    }
}

TEST_CASE("from_center_radii: the centre is inside, 1.01 x radius outside",
          "[quadric]")
{
    const auto dirs = sphere_points(300);
    for (const auto& t : test_ellipsoids()) {
        Ellipsoid e = make(t);
        CHECK(e.contains(t.c));
        CHECK(e.quadric().eval(t.c) < 0);
        int outside = 0, inside = 0;
        for (const dvec3& u : dirs) {
            outside += !e.contains(t.surface(1.01 * u));
            inside += e.contains(t.surface(0.99 * u));
        }
        CHECK(outside == int(dirs.size()));
        CHECK(inside == int(dirs.size()));
    }
}

TEST_CASE("from_center_radii gives the coefficients of (p-c)ᵀRD⁻²Rᵀ(p-c) = 1",
          "[quadric]")
{
    // The same quadric up to a positive factor.
    for (const auto& t : test_ellipsoids()) {
        Ellipsoid e = make(t);
        auto want   = t.coefficients();
        auto got    = e.quadric().q;
        double k    = got[0] / want[0];
        REQUIRE(k > 0);
        double mx = 0;
        for (double v : want)
            mx = std::max(mx, std::fabs(v));
        for (int i = 0; i < 10; ++i) {
            INFO("coefficient " << i);
            CHECK(std::fabs(got[i] / k - want[i]) <= 1e-12 * mx);
        }
    }
}

TEST_CASE("from_center_radii applies X first, then Y, then Z", "[quadric]")
{
    // Hand-derived: with radii (1, 2, 3), Ry(90)·Rx(90) sends the local x
    // axis to -Z, y to +X and z to -Y, so the box half-extents are (2, 3, 1);
    // the other order (Rx·Ry) would give (3, 1, 2).
    auto e1 = Ellipsoid::from_center_radii({ 0, 0, 0 }, { 1, 2, 3 },
                                           { 90, 90, 0 });
    REQUIRE(e1);
    CHECK(e1->half_extent().x == Approx(2).epsilon(1e-12));
    CHECK(e1->half_extent().y == Approx(3).epsilon(1e-12));
    CHECK(e1->half_extent().z == Approx(1).epsilon(1e-12));
    // Rz(90)·Ry(90): x → -Z, y → -X, z → +Y: again (2, 3, 1), Ry·Rz (3, 1, 2).
    auto e2 = Ellipsoid::from_center_radii({ 0, 0, 0 }, { 1, 2, 3 },
                                           { 0, 90, 90 });
    REQUIRE(e2);
    CHECK(e2->half_extent().x == Approx(2).epsilon(1e-12));
    CHECK(e2->half_extent().y == Approx(3).epsilon(1e-12));
    CHECK(e2->half_extent().z == Approx(1).epsilon(1e-12));
}

TEST_CASE("from_center_radii rotates counter-clockwise (right-handed)",
          "[quadric]")
{
    // 30° about +Z turns the long axis from +X towards +Y.
    auto e = Ellipsoid::from_center_radii({ 1, 2, 3 }, { 3, 1, 1 },
                                          { 0, 0, 30 });
    REQUIRE(e);
    const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
    dvec3 on     = dvec3(1, 2, 3) + 3.0 * dvec3(c, s, 0);
    dvec3 off    = dvec3(1, 2, 3) + 3.0 * dvec3(c, -s, 0);
    double scale = std::fabs(e->quadric().eval({ 1, 2, 3 }));
    CHECK(std::fabs(e->quadric().eval(on)) <= 1e-12 * scale);
    CHECK_FALSE(e->contains(off));
    CHECK(e->quadric().eval(off) > 0.5 * scale);
}

TEST_CASE("center() and half_extent() of an axis-aligned ellipsoid",
          "[quadric]")
{
    auto e = Ellipsoid::from_center_radii({ 1.5, -2, 3 }, { 2, 0.5, 1.25 },
                                          { 0, 0, 0 });
    REQUIRE(e);
    CHECK(e->center().x == Approx(1.5).epsilon(1e-13));
    CHECK(e->center().y == Approx(-2).epsilon(1e-13));
    CHECK(e->center().z == Approx(3).epsilon(1e-13));
    CHECK(e->half_extent().x == Approx(2).epsilon(1e-13));
    CHECK(e->half_extent().y == Approx(0.5).epsilon(1e-13));
    CHECK(e->half_extent().z == Approx(1.25).epsilon(1e-13));
}

TEST_CASE("half_extent() of a rotated ellipsoid bounds its surface tightly",
          "[quadric]")
{
    const auto dirs = sphere_points(20000);
    for (const auto& t : test_ellipsoids()) {
        Ellipsoid e = make(t);
        // Brute force: the largest coordinate offset over surface points.
        dvec3 brute(0.0);
        for (const dvec3& u : dirs) {
            dvec3 d = t.surface(u) - t.c;
            for (int k = 0; k < 3; ++k)
                brute[k] = std::max(brute[k], std::fabs(d[k]));
        }
        // Closed form: max over |u| = 1 of e_k·R D u is |D Rᵀ e_k|.
        M3 R = t.R();
        for (int k = 0; k < 3; ++k) {
            double exact = 0;
            for (int j = 0; j < 3; ++j)
                exact += R.m[k][j] * R.m[k][j] * t.r[j] * t.r[j];
            exact = std::sqrt(exact);
            INFO("axis " << k << " radii " << t.r.x << "," << t.r.y << ","
                         << t.r.z);
            CHECK(e.half_extent()[k] == Approx(exact).epsilon(1e-9));
            CHECK(brute[k] <= e.half_extent()[k] * (1 + 1e-12));
            CHECK(brute[k] >= e.half_extent()[k] * (1 - 2e-3));
            CHECK(e.center()[k] == Approx(t.c[k]).margin(1e-9 * exact));
        }
    }
}

TEST_CASE("from_coefficients accepts the test's own coefficients", "[quadric]")
{
    for (const auto& t : test_ellipsoids()) {
        std::string err;
        auto e
            = gardner_test::take(Ellipsoid::from_coefficients(t.coefficients()),
                                 &err);
        INFO(err);
        REQUIRE(e);
        for (int k = 0; k < 3; ++k)
            CHECK(e->center()[k]
                  == Approx(t.c[k]).margin(1e-9 * glm::length(t.r)));
        // The coefficients are kept up to a positive power of two
        // (quadric.h), so Q(c) is -1 times that factor.
        double k = e->quadric().q[0] / t.coefficients()[0];
        CHECK(k == std::exp2(std::round(std::log2(k))));
        CHECK(e->quadric().eval(t.c) / k == Approx(-1).epsilon(1e-9));
    }
}

TEST_CASE("A negated sphere is accepted and equals the positive one up to sign",
          "[quadric]")
{
    // (x-1)² + (y-2)² + (z-3)² - 4, and all ten coefficients negated.
    const std::array<double, 10> pos = { 1, 1, 1, 0, 0, 0, -2, -4, -6, 10 };
    std::array<double, 10> neg;
    for (int i = 0; i < 10; ++i)
        neg[i] = -pos[i];
    std::string err;
    auto e = gardner_test::take(Ellipsoid::from_coefficients(neg), &err);
    INFO(err);
    REQUIRE(e);
    for (int i = 0; i < 10; ++i)
        CHECK(e->quadric().q[i] == Approx(pos[i]).margin(1e-15));
    CHECK(e->contains({ 1, 2, 3 }));
    CHECK_FALSE(e->contains({ 1, 2, 5.01 }));
    CHECK(e->center().x == Approx(1));
    CHECK(e->center().y == Approx(2));
    CHECK(e->center().z == Approx(3));
    CHECK(e->half_extent().x == Approx(2));
    CHECK(e->half_extent().y == Approx(2));
    CHECK(e->half_extent().z == Approx(2));
    // The normal still points outwards.
    dvec3 n = e->normal({ 1, 2, 5 });
    CHECK(n.z == Approx(1).epsilon(1e-12));
}

TEST_CASE("from_coefficients is scale-free", "[quadric]")
{
    // x² + y² + z² - 1 multiplied by tiny and huge factors is still a sphere.
    for (double k : { 1e-12, 1e-6, 1.0, 1e6, 1e12 }) {
        std::array<double, 10> q = { k, k, k, 0, 0, 0, 0, 0, 0, -k };
        std::string err;
        auto e = gardner_test::take(Ellipsoid::from_coefficients(q), &err);
        INFO("factor " << k << ": " << err);
        REQUIRE(e);
        CHECK(e->half_extent().x == Approx(1).epsilon(1e-12));
    }
}

TEST_CASE("from_coefficients refuses a hyperboloid", "[quadric]")
{
    // x² + y² - z² - 1 (one sheet) and -x² - y² + z² - 1 (two sheets).
    check_rejected({ 1, 1, -1, 0, 0, 0, 0, 0, 0, -1 }, "hyperboloid");
    check_rejected({ -1, -1, 1, 0, 0, 0, 0, 0, 0, -1 }, "hyperboloid");
    // Hidden in cross terms: x² + y² + 3xy - 1 + z² has eigenvalues -0.5,...
    check_rejected({ 1, 1, 1, 3, 0, 0, 0, 0, 0, -1 }, "not positive definite");
}

TEST_CASE("from_coefficients refuses a cone", "[quadric]")
{
    check_rejected({ 1, 1, -1, 0, 0, 0, 0, 0, 0, 0 }, "cone");
    // Shifted apex: (x-1)² + (y-2)² - (z-3)².
    check_rejected({ 1, 1, -1, 0, 0, 0, -2, -4, 6, 1 + 4 - 9 }, "cone");
}

TEST_CASE("from_coefficients refuses a cylinder (singular: z missing)",
          "[quadric]")
{
    std::string err;
    CHECK_FALSE(gardner_test::take(
        Ellipsoid::from_coefficients({ 1, 1, 0, 0, 0, 0, 0, 0, 0, -1 }), &err));
    CHECK_THAT(err, Contains("cylinder", Catch::CaseSensitive::No));
    CHECK_THAT(err, Contains("singular", Catch::CaseSensitive::No));
    // A tilted cylinder: (x - y)² + z² - 1, singular through the cross term.
    check_rejected({ 1, 1, 1, -2, 0, 0, 0, 0, 0, -1 }, "singular");
}

TEST_CASE("from_coefficients refuses a paraboloid", "[quadric]")
{
    // x² + y² - z.
    check_rejected({ 1, 1, 0, 0, 0, 0, 0, 0, -1, 0 }, "paraboloid");
}

TEST_CASE("from_coefficients refuses a plane (quadratic part zero)",
          "[quadric]")
{
    check_rejected({ 0, 0, 0, 0, 0, 0, 0, 0, 1, -5 }, "plane");
    check_rejected({ 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 }, "plane");
}

TEST_CASE("from_coefficients refuses an empty quadric", "[quadric]")
{
    // x² + y² + z² + 1 > 0 everywhere.
    check_rejected({ 1, 1, 1, 0, 0, 0, 0, 0, 0, 1 }, "empty");
    // (x-1)² + y² + z² + 1, off the origin, and negated.
    check_rejected({ 1, 1, 1, 0, 0, 0, -2, 0, 0, 2 }, "empty");
    check_rejected({ -1, -1, -1, 0, 0, 0, 2, 0, 0, -2 }, "empty");
}

TEST_CASE("from_coefficients refuses a single point", "[quadric]")
{
    // x² + y² + z² = 0 only at the origin.
    check_rejected({ 1, 1, 1, 0, 0, 0, 0, 0, 0, 0 }, "point");
    // (x-1)² + (y+2)² + (z-4)²: integers, exact in floating point.
    check_rejected({ 1, 1, 1, 0, 0, 0, -2, 4, -8, 21 }, "point");
}

TEST_CASE("from_coefficients refuses a single point whatever the rounding of "
          "Q(c)",
          "[quadric]")
{
    // (x-cx)² + (y-cy)² + (z-cz)² is a single point (model.md §2: not a real,
    // non-degenerate ellipsoid).  Off the origin Q(c) is zero only up to
    // rounding, and the refusal must not depend on the sign of the last bit
    // of Q0 (the pivot tests are relative; this one must be too).
    const dvec3 centres[]
        = { { 0.1, 0.2, 0.3 },
            { 0.1, 0, 1.7 },
            { 0.2, 0.3, 1.7 },
            { 0.3, 2.4, 1.7 },
            { 8.7825558993052084, 5.5677847107783958, 4.3194102207233414 } };
    for (const dvec3& c : centres) {
        std::array<double, 10> q = {
            1, 1,        1,        0,        0,
            0, -2 * c.x, -2 * c.y, -2 * c.z, c.x * c.x + c.y * c.y + c.z * c.z
        };
        auto e = Ellipsoid::from_coefficients(q);
        INFO("point at " << c.x << "," << c.y << "," << c.z);
        if (e)
            UNSCOPED_INFO("accepted, half-extent "
                          << e->half_extent().x << ", Q(centre) = "
                          << e->quadric().eval(e->center()));
        CHECK_FALSE(e);
    }
}

TEST_CASE("from_coefficients refuses non-finite coefficients", "[quadric]")
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 10; ++i) {
        std::array<double, 10> q = { 1, 1, 1, 0, 0, 0, 0, 0, 0, -1 };
        q[i]                     = nan;
        INFO("NaN at " << i);
        check_rejected(q, "finite");
        q[i] = inf;
        check_rejected(q, "finite");
    }
}

TEST_CASE("from_center_radii refuses radii <= 0", "[quadric]")
{
    for (dvec3 r : { dvec3(0, 1, 1), dvec3(1, 0, 1), dvec3(1, 1, 0),
                     dvec3(-1, 1, 1), dvec3(1, 1, -0.5) }) {
        std::string err;
        CHECK_FALSE(gardner_test::take(
            Ellipsoid::from_center_radii({ 0, 0, 0 }, r, { 0, 0, 0 }), &err));
        CHECK_THAT(err, Contains("radi", Catch::CaseSensitive::No));
    }
}

TEST_CASE("from_center_radii refuses a non-finite centre, radius or rotation",
          "[quadric]")
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
        for (double bad : { nan, inf, -inf }) {
            dvec3 c(1, 2, 3), r(1, 1, 1), rot(0, 0, 0);
            std::string err;
            c[k] = bad;
            CHECK_FALSE(
                gardner_test::take(Ellipsoid::from_center_radii(c, r, rot),
                                   &err));
            CHECK_THAT(err, Contains("finite", Catch::CaseSensitive::No));
            c    = dvec3(1, 2, 3);
            r[k] = bad;
            CHECK_FALSE(Ellipsoid::from_center_radii(c, r, rot));
            r      = dvec3(1, 1, 1);
            rot[k] = bad;
            CHECK_FALSE(Ellipsoid::from_center_radii(c, r, rot));
        }
    }
}

TEST_CASE("Very elongated but valid ellipsoids are accepted", "[quadric]")
{
    std::string err;
    auto e = gardner_test::take(Ellipsoid::from_center_radii({ 0, 0, 0 },
                                                             { 1000, 1, 1 },
                                                             { 0, 0, 0 }),
                                &err);
    INFO(err);
    REQUIRE(e);
    CHECK(e->half_extent().x == Approx(1000).epsilon(1e-12));
    CHECK(e->half_extent().y == Approx(1).epsilon(1e-12));
    CHECK(std::fabs(e->quadric().eval({ 1000, 0, 0 }))
          <= 1e-12 * std::fabs(e->quadric().eval({ 0, 0, 0 })));
    // The same as raw coefficients, and rotated.
    CHECK(Ellipsoid::from_coefficients({ 1e-6, 1, 1, 0, 0, 0, 0, 0, 0, -1 }));
    CHECK(Ellipsoid::from_center_radii({ 5, 6, 7 }, { 1, 1000, 1 },
                                       { 33, -12, 71 }));
    CHECK(Ellipsoid::from_center_radii({ 5, 6, 7 }, { 1000, 1000, 1 },
                                       { 33, -12, 71 }));
}

TEST_CASE("A small ellipsoid far from the origin is accepted", "[quadric]")
{
    // Q(c) = -1 here, while the terms it is computed from are about
    // |c|²/r²: rounding costs ~1e-16 of those, so these are real,
    // non-degenerate ellipsoids resolved to better than 1e-3 and must not be
    // mistaken for a single point (model.md §2 refuses only degenerate ones).
    struct Case {
        dvec3 c;
        double r;
    };
    const Case cases[]
        = { { { 3e3, 0, 0 }, 0.01 },    { { 1e5, 0, 0 }, 1.0 },
            { { 1e5, 0, 0 }, 0.1 },     { { 1e4, 2e4, 3e4 }, 0.05 },
            { { 1e5, 2e5, 1e4 }, 0.3 }, { { 0, 0, 1e4 }, 0.01 } };
    for (const Case& k : cases) {
        std::string err;
        auto e = gardner_test::take(
            Ellipsoid::from_center_radii(k.c, { k.r, k.r, k.r }, { 0, 0, 0 }),
            &err);
        INFO("radius " << k.r << " at " << k.c.x << "," << k.c.y << "," << k.c.z
                       << ": " << err);
        CHECK(e);
        if (e)
            CHECK(e->half_extent().x == Approx(k.r).epsilon(1e-3));
    }
}

TEST_CASE("intersect() matches the closed-form sphere/ray intersection",
          "[quadric]")
{
    const dvec3 c(1, -2, 3);
    const double r = 1.5;
    auto e         = Ellipsoid::from_center_radii(c, { r, r, r }, { 0, 0, 0 });
    REQUIRE(e);
    Rng rng(4);
    for (int trial = 0; trial < 200; ++trial) {
        dvec3 o      = c + rng.unit() * rng.uniform(2.0, 20.0);
        dvec3 target = c + rng.unit() * rng.uniform(0.0, 0.95 * r);
        dvec3 d      = (target - o) * rng.uniform(0.1, 10.0);  // not unit
        // |o + s d - c|² = r²: a s² + 2 b s + k = 0.
        double a = glm::dot(d, d), b = glm::dot(d, o - c);
        double k  = glm::dot(o - c, o - c) - r * r;
        double sq = std::sqrt(b * b - a * k);
        double s0 = (-b - sq) / a, s1 = (-b + sq) / a;
        auto hit = e->intersect(o, d);
        REQUIRE(hit);
        CHECK(hit->s_entry == Approx(s0).epsilon(1e-10));
        CHECK(hit->s_exit == Approx(s1).epsilon(1e-10));
        CHECK(hit->s_entry > 0);
        CHECK(hit->s_entry < hit->s_exit);
    }
}

TEST_CASE("intersect() hits a rotated ellipsoid on its surface, entry first",
          "[quadric]")
{
    Rng rng(5);
    for (const auto& t : test_ellipsoids()) {
        Ellipsoid e   = make(t);
        double extent = std::max(t.r.x, std::max(t.r.y, t.r.z));
        for (int trial = 0; trial < 50; ++trial) {
            dvec3 o      = t.c + rng.unit() * (3.0 * extent);
            dvec3 target = t.surface(rng.unit() * rng.uniform(0.0, 0.9));
            dvec3 d      = target - o;
            auto hit     = e.intersect(o, d);
            REQUIRE(hit);
            CHECK(hit->s_entry > 0);
            CHECK(hit->s_entry < hit->s_exit);
            // The target is inside, so it lies between entry and exit.
            CHECK(hit->s_entry < 1);
            CHECK(hit->s_exit > 1);
            CHECK(std::fabs(t.Q(o + hit->s_entry * d)) < 1e-7);
            CHECK(std::fabs(t.Q(o + hit->s_exit * d)) < 1e-7);
            CHECK(t.Q(o + 0.5 * (hit->s_entry + hit->s_exit) * d) < 0);
        }
    }
}

TEST_CASE("intersect() returns nothing for rays that miss", "[quadric]")
{
    const dvec3 c(0, 10, 0);
    auto e = Ellipsoid::from_center_radii(c, { 2, 1, 1 }, { 0, 0, 0 });
    REQUIRE(e);
    // Parallel to +Y, passing just outside in x and in z.
    CHECK_FALSE(e->intersect({ 2.01, 0, 0 }, { 0, 1, 0 }));
    CHECK_FALSE(e->intersect({ 0, 0, 1.01 }, { 0, 3, 0 }));
    CHECK_FALSE(e->intersect({ -2.01, 0, 0 }, { 0, 1, 0 }));
    // Just inside in x: hits.
    CHECK(e->intersect({ 1.99, 0, 0 }, { 0, 1, 0 }));
    // Random rays whose line passes farther than the largest radius.
    Rng rng(6);
    for (int trial = 0; trial < 100; ++trial) {
        dvec3 dir  = rng.unit();
        dvec3 perp = glm::normalize(glm::cross(dir, rng.unit()));
        dvec3 o    = c + perp * rng.uniform(2.05, 10.0) - dir * 20.0;
        CHECK_FALSE(e->intersect(o, dir));
    }
}

TEST_CASE("intersect() returns nothing for rays pointing away", "[quadric]")
{
    const dvec3 c(0, 10, 0);
    auto e = Ellipsoid::from_center_radii(c, { 2, 1, 1 }, { 20, 30, 40 });
    REQUIRE(e);
    CHECK_FALSE(e->intersect({ 0, 0, 0 }, { 0, -1, 0 }));
    Rng rng(7);
    for (int trial = 0; trial < 100; ++trial) {
        dvec3 o = c + rng.unit() * rng.uniform(3.0, 20.0);
        dvec3 d = glm::normalize(o - c) + 0.3 * rng.unit();  // away from c
        CHECK_FALSE(e->intersect(o, d));
        // Straight away from the centre: the line crosses the ellipsoid
        // behind the origin, the ray does not.
        CHECK_FALSE(e->intersect(o, o - c));
        CHECK(e->intersect(o, c - o));
    }
}

TEST_CASE("intersect() returns nothing for a ray that starts inside",
          "[quadric]")
{
    // model.md §7.1: a camera inside an ellipsoid sees it as absent.
    const TestEllipsoid t { { 1, 2, 3 }, { 3, 1, 2 }, { 10, 50, -30 } };
    Ellipsoid e = make(t);
    Rng rng(8);
    for (int trial = 0; trial < 100; ++trial) {
        dvec3 o = t.surface(rng.unit() * rng.uniform(0.0, 0.99));
        REQUIRE(t.Q(o) < 0);
        CHECK_FALSE(e.intersect(o, rng.unit()));
    }
}

TEST_CASE("normal() of a sphere is (p - c)/r", "[quadric]")
{
    const dvec3 c(3, -1, 2);
    const double r = 2.5;
    auto e         = Ellipsoid::from_center_radii(c, { r, r, r }, { 0, 0, 0 });
    REQUIRE(e);
    for (const dvec3& u : sphere_points(100)) {
        dvec3 n = e->normal(c + r * u);
        CHECK(glm::length(n - u) < 1e-12);
    }
}

TEST_CASE("normal() is the unit outward ∇Q/|∇Q|", "[quadric]")
{
    Rng rng(9);
    for (const auto& t : test_ellipsoids()) {
        Ellipsoid e = make(t);
        auto q      = e.quadric().q;
        for (int i = 0; i < 50; ++i) {
            dvec3 p    = t.surface(rng.unit());
            dvec3 n    = e.normal(p);
            dvec3 grad = eq2_gradient(q, p);
            CHECK(glm::length(n) == Approx(1).epsilon(1e-12));
            CHECK(glm::length(n - grad / glm::length(grad)) < 1e-9);
            // Outward: a small step along n leaves the ellipsoid.
            CHECK(glm::dot(n, p - t.c) > 0);
            double h = 1e-4 * std::min(t.r.x, std::min(t.r.y, t.r.z));
            CHECK(t.Q(p + h * n) > 0);
            CHECK(t.Q(p - h * n) < 0);
        }
    }
}

TEST_CASE("from_coefficients is scale-invariant from 1e-300 to 1e300",
          "[quadric]")
{
    // eq. 2 is homogeneous: s·q is the same ellipsoid for every s != 0.
    // At s = 1e±100 the limb function's products of coefficients under-
    // or overflowed (an ellipsoid silently missing from a composite), and
    // at 1e±290 a valid ellipsoid was refused as "a single point".  Every
    // test ellipsoid's coefficients lie in [1e-6, 1e4], so q·s stays a
    // normal, finite double over the whole range.
    const double scales[] = { 1e-300, -1e-300, 1e-290, 1e-200, 1e-100,
                              1e-10,  0.37,    1e10,   1e100,  -1e100,
                              1e200,  1e290,   1e300,  -1e300 };
    Rng rng(77);
    for (const auto& t : test_ellipsoids()) {
        const auto q1 = t.coefficients();
        Ellipsoid e1  = *Ellipsoid::from_coefficients(q1);
        // Rays from outside towards points near the ellipsoid: hits and
        // misses both.
        std::vector<std::pair<dvec3, dvec3>> rays;
        const double R = std::max(t.r.x, std::max(t.r.y, t.r.z));
        for (int i = 0; i < 40; ++i) {
            dvec3 o   = t.c + 3 * R * rng.unit();
            dvec3 aim = i % 2 ? t.surface(0.5 * rng.unit())  // a hit
                              : t.c + 1.2 * R * rng.unit();
            rays.push_back({ o, aim - o });
        }
        // The limb function g (eq. 10) multiplies coefficients together: it
        // is what under- or overflowed, the ellipsoid then drawn nowhere.
        const dvec3 eye = t.c + dvec3(0.5, -4, 0.25) * R;
        auto L1         = gardner::LimbFunction::perspective(e1, eye);
        REQUIRE(L1);
        for (double s : scales) {
            std::array<double, 10> q;
            for (int i = 0; i < 10; ++i)
                q[i] = q1[i] * s;
            std::string err;
            auto e = gardner_test::take(Ellipsoid::from_coefficients(q), &err);
            INFO("centre " << t.c.x << "," << t.c.y << "," << t.c.z << " scale "
                           << s << ": " << err);
            REQUIRE(e);
            // q·s differs from q by a rounding of each coefficient, which
            // the 1000:1 ellipsoid's conditioning (Q(c) = -1 from terms of
            // about 1e3) turns into 1e-11 of the half-extent.
            for (int k = 0; k < 3; ++k) {
                CHECK(e->center()[k]
                      == Approx(e1.center()[k]).margin(1e-10 * R));
                CHECK(e->half_extent()[k]
                      == Approx(e1.half_extent()[k]).epsilon(1e-9));
            }
            auto L = gardner::LimbFunction::perspective(*e, eye);
            REQUIRE(L);
            for (const auto& [o, d] : rays) {
                (void)o;
                double g = L->g(eye, d), g1 = L1->g(eye, d);
                CHECK(std::isfinite(g));
                CHECK(g == Approx(g1).margin(1e-6));
            }
            int hits = 0;
            for (const auto& [o, d] : rays) {
                auto h = e->intersect(o, d), h1 = e1.intersect(o, d);
                REQUIRE(bool(h) == bool(h1));
                if (!h)
                    continue;
                ++hits;
                CHECK(h->s_entry == Approx(h1->s_entry).epsilon(1e-9));
                CHECK(h->s_exit == Approx(h1->s_exit).epsilon(1e-9));
                dvec3 p = o + h1->s_entry * d;
                CHECK(glm::length(e->normal(p) - e1.normal(p)) < 1e-12);
            }
            CHECK(e->contains(t.c));
            CHECK(hits >= 20);  // the rays test something
            CHECK(hits < 40);   // and some miss
        }
        // By a power of two the scaling is exact: the very same bits.
        for (int k : { -1000, -300, -1, 1, 300, 1000 }) {
            std::array<double, 10> q;
            for (int i = 0; i < 10; ++i)
                q[i] = std::ldexp(q1[i], k);
            auto e = Ellipsoid::from_coefficients(q);
            REQUIRE(e);
            CHECK(e->quadric().q == e1.quadric().q);
            CHECK(e->center() == e1.center());
        }
    }
}

TEST_CASE("from_coefficients refuses the same quadrics at every scale",
          "[quadric]")
{
    // Hyperboloid, cone, cylinder, empty, single point: the verdict and its
    // reason do not depend on the scale of q.
    const std::pair<std::array<double, 10>, const char*> cases[] = {
        { { 1, 1, -1, 0, 0, 0, 0, 0, 0, -1 }, "not positive definite" },
        { { 1, 1, -1, 0, 0, 0, 0, 0, 0, 0 }, "not positive definite" },
        { { 1, 1, 0, 0, 0, 0, 0, 0, 0, -1 }, "singular" },
        { { 1, 1, 1, 0, 0, 0, 0, 0, 0, 1 }, "no real points" },
        { { 1, 1, 1, 0, 0, 0, -2, 0, 0, 1 }, "single point" },
    };
    for (const auto& [q1, reason] : cases)
        for (double s :
             { 1e-300, 1e-150, 1e-100, 1.0, 1e100, 1e150, 1e300, -1e300 }) {
            std::array<double, 10> q;
            for (int i = 0; i < 10; ++i)
                q[i] = q1[i] * s;
            INFO("scale " << s << ", expected " << reason);
            check_rejected(q, reason);
        }
    // Linear and constant parts beyond what the quadratic part can carry.
    check_rejected({ 1e-300, 1e-300, 1e-300, 0, 0, 0, 0, 0, 0, -1e300 },
                   "too large");
}
