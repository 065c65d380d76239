// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// Clusters of ellipsoids and fields of clusters (cluster.h).  Every
// property is checked on the returned numbers with formulas written out
// here: lowest and highest points, the footprint's ellipse, overlap along
// the line of centres, the power law's CDF.

#include "gardner/cluster.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>
#include <vector>

using namespace gardner;

namespace {

constexpr double kTestPi = 3.14159265358979323846;

double
bottom(const ClusterEllipsoid& e)
{
    return e.center.z - e.radii.z;  // rotations are about Z only
}

double
top(const ClusterEllipsoid& e)
{
    return e.center.z + e.radii.z;
}

double
volume(const ClusterEllipsoid& e)
{
    return 4.0 / 3.0 * kTestPi * e.radii.x * e.radii.y * e.radii.z;
}

/// (x, y) turned by -deg about Z: into a frame turned by deg.
glm::dvec2
unturn(glm::dvec2 p, double deg)
{
    double t = deg * kTestPi / 180, c = std::cos(t), s = std::sin(t);
    return { c * p.x + s * p.y, -s * p.x + c * p.y };
}

/// (x/a)² + (y/b)² of a world point in the footprint's frame, square-rooted:
/// <= 1 inside the footprint's ellipse.
double
footprint_reach(const ClusterShape& shape, glm::dvec2 p)
{
    glm::dvec2 q = unturn(p - glm::dvec2(shape.base), shape.heading);
    glm::dvec2 r = shape.footprint / 2.0;
    return std::sqrt(q.x * q.x / (r.x * r.x) + q.y * q.y / (r.y * r.y));
}

/// The largest footprint reach over 72 points of the ellipsoid's horizontal
/// section (its equator, turned by rotation.z).
double
section_reach(const ClusterShape& shape, const ClusterEllipsoid& e)
{
    double m = 0;
    for (int k = 0; k < 72; ++k) {
        double t = 2 * kTestPi * k / 72;
        glm::dvec2 local(e.radii.x * std::cos(t), e.radii.y * std::sin(t));
        glm::dvec2 p = glm::dvec2(e.center) + unturn(local, -e.rotation.z);
        m            = std::max(m, footprint_reach(shape, p));
    }
    return m;
}

/// |d| measured in e's radii: the segment from e's centre along d leaves e
/// at parameter 1/n.
double
radial_norm(const ClusterEllipsoid& e, glm::dvec3 d)
{
    glm::dvec2 h = unturn(glm::dvec2(d), e.rotation.z);
    glm::dvec3 u(h.x / e.radii.x, h.y / e.radii.y, d.z / e.radii.z);
    return std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
}

/// A sufficient condition for overlap: along the segment between the
/// centres, A holds [0, 1/nA) and B holds (1 - 1/nB, 1]; when these meet,
/// the points between are inside both.
bool
overlap(const ClusterEllipsoid& a, const ClusterEllipsoid& b)
{
    glm::dvec3 d = b.center - a.center;
    return 1 / radial_norm(a, d) + 1 / radial_norm(b, -d) > 1;
}

/// Whether the overlap graph is one component.
bool
connected(const std::vector<ClusterEllipsoid>& es)
{
    std::vector<int> seen(es.size(), 0), stack { 0 };
    seen[0] = 1;
    while (!stack.empty()) {
        int i = stack.back();
        stack.pop_back();
        for (size_t j = 0; j < es.size(); ++j)
            if (!seen[j] && overlap(es[i], es[j])) {
                seen[j] = 1;
                stack.push_back(int(j));
            }
    }
    return std::count(seen.begin(), seen.end(), 1) == int(es.size());
}

bool
same(const ClusterEllipsoid& a, const ClusterEllipsoid& b)
{
    return a.center == b.center && a.radii == b.radii
           && a.rotation == b.rotation;
}

ClusterShape
shape_of(int count, uint64_t seed, bool anvil = false)
{
    ClusterShape s;
    s.base      = { 120, -340, 1500 };
    s.footprint = { 2000, 1500 };
    s.height    = 1600;
    s.count     = count;
    s.seed      = seed;
    s.heading   = 25;
    s.anvil     = anvil;
    if (anvil) {
        s.footprint = { 8000, 7000 };
        s.height    = 10000;
    }
    return s;
}

double
footprint_area(const ClusterShape& c)
{
    return kTestPi / 4 * c.footprint.x * c.footprint.y;
}

}  // namespace

TEST_CASE("cluster: the same shape gives the same ellipsoids", "[cluster]")
{
    for (bool anvil : { false, true }) {
        auto a = build_cluster(shape_of(20, 7, anvil));
        auto b = build_cluster(shape_of(20, 7, anvil));
        REQUIRE(a.size() == b.size());
        for (size_t i = 0; i < a.size(); ++i)
            CHECK(same(a[i], b[i]));
        auto c = build_cluster(shape_of(20, 8, anvil));
        REQUIRE(c.size() == a.size());
        size_t differ = 0;
        for (size_t i = 0; i < a.size(); ++i)
            differ += !same(a[i], c[i]);
        CHECK(differ == a.size());
    }
}

TEST_CASE("cluster: exactly count ellipsoids, rotated about Z by the heading",
          "[cluster]")
{
    for (bool anvil : { false, true })
        for (int n :
             { 1, 2, 3, 4, 5, 6, 9, 10, 12, 23, 24, 40, 64, 500, 4096 }) {
            auto es = build_cluster(shape_of(n, 3, anvil));
            CHECK(int(es.size()) == n);
            for (const auto& e : es) {
                CHECK(e.rotation == glm::dvec3(0, 0, 25));
                CHECK((e.radii.x > 0 && e.radii.y > 0 && e.radii.z > 0));
            }
        }
}

TEST_CASE("cluster: a flat base, a top at the given height", "[cluster]")
{
    for (bool anvil : { false, true })
        for (uint64_t seed = 1; seed <= 50; ++seed)
            for (int n = 1; n <= 40; ++n) {
                ClusterShape s = shape_of(n, seed, anvil);
                auto es        = build_cluster(s);
                double lo = HUGE_VAL, hi = -HUGE_VAL;
                int resting = 0;
                for (const auto& e : es) {
                    lo = std::min(lo, bottom(e));
                    hi = std::max(hi, top(e));
                    resting += std::fabs(bottom(e) - s.base.z) < 1e-9;
                }
                INFO("seed " << seed << " count " << n << " anvil " << anvil);
                CHECK(lo == Approx(s.base.z).margin(1e-9));
                CHECK(lo >= s.base.z - 1e-9);
                if (n >= 4)
                    CHECK(resting >= 2);
                CHECK(hi <= s.base.z + s.height + 1e-9);
                CHECK(hi >= s.base.z + 0.85 * s.height);
                if (anvil && n >= 3)
                    CHECK(hi == Approx(s.base.z + s.height).margin(1e-9));
            }
}

TEST_CASE("cluster: every section inside the footprint's ellipse", "[cluster]")
{
    for (uint64_t seed = 1; seed <= 50; ++seed)
        for (int n : { 1, 2, 3, 4, 7, 12, 24, 40, 200 }) {
            ClusterShape s = shape_of(n, seed);
            for (const auto& e : build_cluster(s)) {
                INFO("seed " << seed << " count " << n);
                CHECK(footprint_reach(s, glm::dvec2(e.center)) < 1);
                CHECK(section_reach(s, e) <= 1 + 1e-9);
            }
            // An anvil stays within 1.8 x the footprint.
            ClusterShape a = shape_of(n, seed, true);
            for (const auto& e : build_cluster(a))
                CHECK(section_reach(a, e) <= 1.8 + 1e-9);
        }
}

TEST_CASE("cluster: larger ellipsoids low, smaller high", "[cluster]")
{
    // By centre height, the lower half's mean volume is the larger (a
    // cumulus; a cumulonimbus carries its anvil high).
    for (uint64_t seed = 1; seed <= 50; ++seed)
        for (int n = 2; n <= 40; ++n) {
            auto es = build_cluster(shape_of(n, seed));
            std::sort(es.begin(), es.end(), [](const auto& a, const auto& b) {
                return a.center.z < b.center.z;
            });
            size_t h   = es.size() / 2;
            double low = 0, high = 0;
            for (size_t i = 0; i < h; ++i)
                low += volume(es[i]) / double(h);
            for (size_t i = es.size() - h; i < es.size(); ++i)
                high += volume(es[i]) / double(h);
            INFO("seed " << seed << " count " << n);
            CHECK(low > high);
        }
}

TEST_CASE("cluster: the overlap graph is connected", "[cluster]")
{
    // The condition itself: two spheres of radius 1 overlap below distance
    // 2, and the test says so only then.
    ClusterEllipsoid u { { 0, 0, 0 }, { 1, 1, 1 } },
        v { { 1.99, 0, 0 }, { 1, 1, 1 } };
    CHECK(overlap(u, v));
    v.center.x = 2.01;
    CHECK(!overlap(u, v));
    for (bool anvil : { false, true })
        for (uint64_t seed = 1; seed <= 50; ++seed)
            for (int n = 1; n <= 40; ++n) {
                INFO("seed " << seed << " count " << n << " anvil " << anvil);
                CHECK(connected(build_cluster(shape_of(n, seed, anvil))));
            }
}

TEST_CASE("cluster: an anvil is a wide flat top on a column", "[cluster]")
{
    for (uint64_t seed = 1; seed <= 50; ++seed)
        for (int n : { 3, 4, 6, 12, 30 }) {
            ClusterShape s = shape_of(n, seed, true);
            auto es        = build_cluster(s);
            auto anvil     = *std::max_element(es.begin(), es.end(),
                                               [](const auto& a, const auto& b) {
                                               return top(a) < top(b);
                                           });
            INFO("seed " << seed << " count " << n);
            double mean_radius = (s.footprint.x + s.footprint.y) / 4;
            // Wide downwind, 0.7 of that across: 0.7 × the footprint's
            // 7000/8000 × a jitter of 0.85-1 on each axis: in [0.52, 0.73).
            CHECK(std::max(anvil.radii.x, anvil.radii.y) > mean_radius);
            CHECK(anvil.radii.y > 0.5 * anvil.radii.x);
            CHECK(anvil.radii.y < 0.75 * anvil.radii.x);
            CHECK(anvil.radii.z < std::min(anvil.radii.x, anvil.radii.y) / 3);
            // The column: everything with its centre in the middle of the
            // height stays within the footprint, narrower than the anvil.
            int middle = 0;
            for (const auto& e : es) {
                double t = (e.center.z - s.base.z) / s.height;
                if (t > 0.3 && t < 0.7) {
                    ++middle;
                    CHECK(section_reach(s, e) <= 1 + 1e-9);
                }
            }
            CHECK(middle >= 1);
            // Downwind 1.35-1.6 × the footprint, jittered by 0.85-1.
            CHECK(section_reach(s, anvil) > 1.1);
        }
    // Too few for a column and an anvil (count < 3): a cumulus.
    ClusterShape s = shape_of(2, 1, true);
    auto with      = build_cluster(s);
    s.anvil        = false;
    auto without   = build_cluster(s);
    REQUIRE(with.size() == 2);
    REQUIRE(without.size() == 2);
    for (size_t i = 0; i < with.size(); ++i)
        CHECK(same(with[i], without[i]));
}

TEST_CASE("cluster: validate names the field and what it expects", "[cluster]")
{
    ClusterShape s;
    CHECK(validate(s).message().empty());
    CHECK(build_cluster(s).size() == 12);
    s.footprint = { 0, 100 };
    CHECK(validate(s).message()
          == "footprint: expected two numbers > 0, got 0,100");
    CHECK(build_cluster(s).empty());
    s             = {};
    s.footprint.y = HUGE_VAL;
    CHECK(validate(s).message()
          == "footprint: expected two numbers > 0, got 1000,inf");
    s        = {};
    s.height = -5;
    CHECK(validate(s).message() == "height: expected a number > 0, got -5");
    s       = {};
    s.count = 0;
    CHECK(validate(s).message()
          == "count: expected an integer in 1..4096, got 0");
    s.count = 4097;
    CHECK(validate(s).message()
          == "count: expected an integer in 1..4096, got 4097");
    s        = {};
    s.base.z = NAN;
    CHECK(validate(s).message()
          == "base: expected three finite numbers, got 0,0,nan");
    s         = {};
    s.heading = HUGE_VAL;
    CHECK(validate(s).message()
          == "heading: expected a finite number, got inf");
}

TEST_CASE("field: cover reached, clusters inside the region", "[cluster]")
{
    for (double cover : { 0.05, 0.1, 0.3, 0.5 })
        for (uint64_t seed : { 1, 2, 3 }) {
            FieldShape f;
            f.min   = { -5000, 2000 };
            f.max   = { 7000, 9000 };
            f.cover = cover;
            f.seed  = seed;
            auto cs = scatter_field(f);
            REQUIRE(!cs.empty());
            double area = 0, largest = 0;
            for (const auto& c : cs) {
                area += footprint_area(c);
                largest = std::max(largest, footprint_area(c));
                CHECK((c.base.x >= f.min.x && c.base.x <= f.max.x));
                CHECK((c.base.y >= f.min.y && c.base.y <= f.max.y));
                CHECK(c.base.z == f.base);
                CHECK(validate(c).message().empty());
            }
            double target = cover * 12000 * 7000;
            INFO("cover " << cover << " seed " << seed);
            CHECK(area >= target);
            CHECK(area < target + largest);
        }
}

TEST_CASE("field: footprints, heights and counts of each cluster", "[cluster]")
{
    FieldShape f;
    f.cover   = 0.5;
    f.aspect  = 0.6;
    f.density = 10;
    f.anvil   = true;
    auto cs   = scatter_field(f);
    REQUIRE(cs.size() > 50);
    std::set<uint64_t> seeds;
    for (const auto& c : cs) {
        double D = c.footprint.x;
        CHECK((D >= f.size_min && D <= f.size_max));
        CHECK((c.footprint.y >= 0.7 * D && c.footprint.y <= D));
        CHECK((c.height >= 0.85 * 0.6 * D && c.height <= 1.15 * 0.6 * D));
        CHECK(c.count == std::clamp(int(std::floor(D / 100 + 0.5)), 3, 64));
        CHECK((c.heading >= 0 && c.heading < 180));
        CHECK(c.anvil);
        seeds.insert(c.seed);
    }
    CHECK(seeds.size() == cs.size());
    // No two footprint circles overlap by more than 0.3 of the smaller.
    for (size_t i = 0; i < cs.size(); ++i)
        for (size_t j = i + 1; j < cs.size(); ++j) {
            double ri = cs[i].footprint.x / 2, rj = cs[j].footprint.x / 2;
            glm::dvec2 d = glm::dvec2(cs[i].base) - glm::dvec2(cs[j].base);
            double depth = ri + rj - std::sqrt(d.x * d.x + d.y * d.y);
            CHECK(depth <= 0.3 * std::min(ri, rj) + 1e-9);
        }
}

TEST_CASE("field: deterministic, and a lower cover is a prefix", "[cluster]")
{
    FieldShape f;
    f.cover = 0.3;
    auto a  = scatter_field(f);
    auto b  = scatter_field(f);
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        CHECK(a[i].base == b[i].base);
        CHECK(a[i].footprint == b[i].footprint);
        CHECK(a[i].seed == b[i].seed);
    }
    f.cover = 0.5;
    auto c  = scatter_field(f);
    REQUIRE(c.size() > a.size());
    for (size_t i = 0; i < a.size(); ++i)
        CHECK(c[i].base == a[i].base);
    f.seed = 1;
    auto d = scatter_field(f);
    CHECK(d.front().base != c.front().base);
    // A cover that cannot be reached ends when the tries run out.
    f.cover     = 0.98;
    auto e      = scatter_field(f);
    double area = 0;
    for (const auto& x : e)
        area += footprint_area(x);
    CHECK(area < 0.98 * 1e8);
    CHECK(area > 0.5 * 1e8);
}

TEST_CASE("field: diameters follow the power law's CDF", "[cluster]")
{
    // A wide region at a low cover: hardly a candidate is refused, so the
    // diameters are the power law's.  F(D) = (D^(1-α) - lo^(1-α)) /
    // (hi^(1-α) - lo^(1-α)); α = 1: ln(D/lo) / ln(hi/lo).
    struct Case {
        double alpha, D, F;
    };
    const Case cases[] = {
        { 2, 600, (1 - 300.0 / 600) / (1 - 300.0 / 3000) },  // 0.5556
        { 1, std::sqrt(300.0 * 3000), 0.5 },
        { 0, 1650, 0.5 },
        { 3, 450, (1 - std::pow(300.0 / 450, 2)) / (1 - std::pow(0.1, 2)) },
    };
    for (const Case& k : cases) {
        FieldShape f;
        f.min           = { 0, 0 };
        f.max           = { 1e6, 1e6 };
        f.size_exponent = k.alpha;
        f.seed          = 11;
        // About 2000 clusters: the mean footprint area × 2000 / 1e12.
        double mean_d2 = k.alpha == 2 ? 9e5 : k.alpha == 1 ? 1.95e6 : 3.2e6;
        if (k.alpha == 3)
            mean_d2 = 5e5;
        f.cover = 2000 * kTestPi / 4 * 0.85 * mean_d2 / 1e12;
        auto cs = scatter_field(f);
        REQUIRE(cs.size() > 1500);
        size_t below = 0;
        for (const auto& c : cs)
            below += c.footprint.x < k.D;
        INFO("alpha " << k.alpha << " n " << cs.size());
        CHECK(double(below) / cs.size() == Approx(k.F).margin(0.06));
    }
}

TEST_CASE("field: validate names the field and what it expects", "[cluster]")
{
    FieldShape f;
    CHECK(validate(f).message().empty());
    f.max.y = 0;
    CHECK(validate(f).message()
          == "min/max: expected finite numbers with min < max on x and y, "
             "got min 0,0 max 10000,0");
    CHECK(scatter_field(f).empty());
    f       = {};
    f.max.x = 3e53;  // found by fuzzing: once a quadratic search
    CHECK(validate(f).message()
          == "min/max: expected coordinates within +-1e9, got min 0,0 max "
             "3e+53,10000");
    CHECK(scatter_field(f).empty());
    f      = {};
    f.base = NAN;
    CHECK(validate(f).message() == "base: expected a finite number, got nan");
    f       = {};
    f.cover = 1.5;
    CHECK(validate(f).message()
          == "cover: expected a number in (0, 1), got 1.5");
    f.cover = 0;
    CHECK(validate(f).message() == "cover: expected a number in (0, 1), got 0");
    f          = {};
    f.size_min = 400;
    f.size_max = 300;
    CHECK(validate(f).message()
          == "size_min/size_max: expected 0 < size_min <= size_max, got "
             "400, 300");
    f.size_min = 0;
    CHECK(validate(f).message()
          == "size_min/size_max: expected 0 < size_min <= size_max, got "
             "0, 300");
    f               = {};
    f.size_exponent = 11;
    CHECK(validate(f).message()
          == "size_exponent: expected a number in -10..10, got 11");
    f        = {};
    f.aspect = 0;
    CHECK(validate(f).message() == "aspect: expected a number > 0, got 0");
    f         = {};
    f.density = -1;
    CHECK(validate(f).message() == "density: expected a number > 0, got -1");
    // One size only is a valid law: every diameter is that size.
    f          = {};
    f.size_min = f.size_max = 800;
    for (const auto& c : scatter_field(f))
        CHECK(c.footprint.x == 800);
}

TEST_CASE("Field: the ellipsoid estimate is within a factor of 2 of the count",
          "[cluster]")
{
    // Regions several times the largest footprint, and sizes from one to a
    // range of 300 that crowds large clusters out among small ones (where
    // cover / mean footprint alone is 40 times too low).
    struct Case {
        double side, cover, lo, hi, alpha, density;
    };
    for (const Case& c : {
             Case { 10000, 0.3, 300, 3000, 2, 12 },
             Case { 20000, 0.05, 300, 3000, 2, 12 },
             Case { 20000, 0.6, 300, 3000, 2, 12 },
             Case { 20000, 0.9, 300, 3000, 2, 12 },  // crowded: tries end it
             Case { 20000, 0.3, 500, 500, 0, 12 },
             Case { 20000, 0.3, 200, 4000, 1, 30 },
             Case { 20000, 0.3, 200, 4000, 3, 12 },
             Case { 20000, 0.3, 200, 4000, -1, 12 },
             Case { 20000, 0.3, 50, 3000, 2, 12 },
             Case { 1000, 0.3, 4, 1200, 2, 12 },  // 4700 clusters
         }) {
        for (uint64_t seed : { 0, 1, 2 }) {
            FieldShape f;
            f.min           = { -c.side / 2, 0 };
            f.max           = { c.side / 2, c.side };
            f.cover         = c.cover;
            f.size_min      = c.lo;
            f.size_max      = c.hi;
            f.size_exponent = c.alpha;
            f.density       = c.density;
            f.seed          = seed;
            size_t n        = 0;
            for (const ClusterShape& s : scatter_field(f))
                n += size_t(s.count);
            double e = estimate_field_ellipsoids(f);
            CAPTURE(c.side, c.cover, c.lo, c.hi, c.alpha, seed, n, e);
            CHECK(e >= double(n) / 2);
            CHECK(e <= double(n) * 2);
        }
    }
    FieldShape bad;
    bad.cover = 1.5;
    CHECK(estimate_field_ellipsoids(bad) == 0);
}
