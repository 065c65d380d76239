// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// Shading (model.md §6, eq. 8) and translucency (model.md §7, eq. 9 and 11),
// and the coverage solver.

#include "gardner/shading.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace gardner;
using gardner_test::TestRng;

namespace {


double
dot3(const glm::dvec3& a, const glm::dvec3& b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

double
clamp_unit(double v)
{
    return v < 0 ? 0 : (v > 1 ? 1 : v);
}

}  // namespace



TEST_CASE("Shading: eq. 8 at hand-expanded values", "[shading]")
{
    ShadingParams p;  // a 0.5, t 0.4, s 0.25
    // (1-s)Id + s Is = 0.75·0.8 + 0.25·0.3 = 0.675
    // (1-t)·0.675 + t·It = 0.6·0.675 + 0.4·0.6 = 0.645
    // (1-a)·0.645 + a = 0.8225
    CHECK(shade(p, 0.8, 0.3, 0.6) == Approx(0.8225).margin(1e-15));
    // a = 0.2, t = 0.1, s = 0.5, Id = 1, Is = 0, It = 0.5:
    // 0.8·(0.9·0.5 + 0.05) + 0.2 = 0.6
    p.ambient = 0.2;
    p.texmix  = 0.1;
    p.specmix = 0.5;
    CHECK(shade(p, 1.0, 0.0, 0.5) == Approx(0.6).margin(1e-15));
}



TEST_CASE("Shading: eq. 8 weights each term as the model does", "[shading]")
{
    TestRng rng(1);
    for (int k = 0; k < 200; ++k) {
        ShadingParams p;
        p.ambient = rng.uniform(0, 1);
        p.texmix  = rng.uniform(0, 1);
        p.specmix = rng.uniform(0, 1);
        double Id = rng.uniform(0, 1), Is = rng.uniform(0, 1);
        double It      = rng.uniform(0, 1);
        const double a = p.ambient, t = p.texmix, s = p.specmix;
        // eq. 8 multiplied out
        double want = (1 - a) * (1 - t) * (1 - s) * Id
                      + (1 - a) * (1 - t) * s * Is + (1 - a) * t * It + a;
        CHECK(shade(p, Id, Is, It) == Approx(want).margin(1e-14));
    }
    // the corners pick one term each
    ShadingParams p;
    p.ambient = 0;
    p.texmix  = 0;
    p.specmix = 0;
    CHECK(shade(p, 0.3, 0.9, 0.7) == 0.3);
    p.specmix = 1;
    CHECK(shade(p, 0.3, 0.9, 0.7) == 0.9);
    p.texmix = 1;
    CHECK(shade(p, 0.3, 0.9, 0.7) == 0.7);
    p.ambient = 1;
    CHECK(shade(p, 0.3, 0.9, 0.7) == 1.0);
}

TEST_CASE("Shading: a sun transmittance scales the terms it names", "[shading]")
{
    ShadingParams p;
    p.ambient       = 0.2;
    p.texmix        = 0.35;
    p.specmix       = 0.15;
    const double Id = 0.8, Is = 0.3, It = 0.6, tau = 0.25;
    // Direct: (1-a)((1-t)((1-s)Id·τ + s·Is·τ) + t·It) + a, expanded.
    double direct
        = 0.8 * (0.65 * (0.85 * 0.8 * tau + 0.15 * 0.3 * tau) + 0.35 * 0.6)
          + 0.2;
    CHECK(shade_shadowed(p, Id, Is, It, tau, ShadowTerms::Direct)
          == Approx(direct).margin(1e-15));
    // DirectTexture: (1-a)·τ·((1-t)((1-s)Id + s·Is) + t·It) + a.
    double both = 0.8 * tau * (0.65 * (0.85 * 0.8 + 0.15 * 0.3) + 0.35 * 0.6)
                  + 0.2;
    CHECK(shade_shadowed(p, Id, Is, It, tau, ShadowTerms::DirectTexture)
          == Approx(both).margin(1e-15));
    // Full shadow leaves the ambient term alone under DirectTexture.
    CHECK(shade_shadowed(p, Id, Is, It, 0, ShadowTerms::DirectTexture)
          == Approx(0.2).margin(1e-15));
    // No shadow is eq. 8 for both.
    for (ShadowTerms k : { ShadowTerms::Direct, ShadowTerms::DirectTexture })
        CHECK(shade_shadowed(p, Id, Is, It, 1, k)
              == Approx(shade(p, Id, Is, It)).margin(1e-15));
}

TEST_CASE("Shading: lambert is max(0, N.L)", "[shading]")
{
    glm::dvec3 N(0, 0, 1);
    CHECK(lambert(N, { 0, 0, 1 }) == 1.0);
    CHECK(lambert(N, { 0.6, 0, 0.8 }) == Approx(0.8).margin(1e-15));
    CHECK(lambert(N, { 1, 0, 0 }) == 0.0);
    CHECK(lambert(N, { 0, 0.6, -0.8 }) == 0.0);
    // the sky plane seen from below
    CHECK(lambert({ 0, 0, -1 }, { 0, 0.6, -0.8 }) == Approx(0.8).margin(1e-15));
    TestRng rng(2);
    for (int k = 0; k < 100; ++k) {
        glm::dvec3 n = rng.unit_vector(), l = rng.unit_vector();
        CHECK(lambert(n, l) == Approx(std::max(0.0, dot3(n, l))).margin(1e-15));
    }
}



TEST_CASE("Shading: phong mirrors L about N", "[shading]")
{
    // N = z, L at 30° from N in the xz plane: R = (-sin, 0, cos).
    const double s30 = 0.5, c30 = std::sqrt(0.75);
    glm::dvec3 N(0, 0, 1), L(s30, 0, c30);
    CHECK(phong(N, L, { -s30, 0, c30 }, 8) == Approx(1.0).margin(1e-14));
    CHECK(phong(N, L, { 0, 0, 1 }, 8)
          == Approx(std::pow(c30, 8)).margin(1e-14));
    // V = L lies 60° from R: R·V = cos 60° = 1/2
    CHECK(phong(N, L, { s30, 0, c30 }, 3)
          == Approx(std::pow(0.5, 3)).margin(1e-14));
    CHECK(phong(N, L, { s30, 0, -c30 }, 8) == 0.0);  // R·V < 0

    TestRng rng(3);
    for (int k = 0; k < 100; ++k) {
        glm::dvec3 n = rng.unit_vector(), l = rng.unit_vector();
        glm::dvec3 v     = rng.unit_vector();
        double shininess = rng.uniform(0.5, 40);
        double nl        = dot3(n, l);
        glm::dvec3 r(2 * nl * n.x - l.x, 2 * nl * n.y - l.y,
                     2 * nl * n.z - l.z);
        double want = std::pow(std::max(0.0, dot3(r, v)), shininess);
        CHECK(phong(n, l, v, shininess) == Approx(want).margin(1e-13));
    }
}



TEST_CASE("Translucency: eq. 9 and its clamping", "[shading]")
{
    const double T1 = 0.25, D = 0.25;
    CHECK(translucency_plane(T1, T1, D) == 1.0);
    CHECK(translucency_plane(T1 + D / 2, T1, D) == Approx(0.5).margin(1e-15));
    CHECK(translucency_plane(T1 + D, T1, D) == Approx(0.0).margin(1e-15));
    CHECK(translucency_plane(0.0, T1, D) == 1.0);  // unclamped: 2
    CHECK(translucency_plane(1.0, T1, D) == 0.0);  // unclamped: -2
    for (double It = -0.2; It <= 1.2; It += 0.01)
        for (double d : { 0.05, 0.25, 1.0 }) {
            CAPTURE(It, d);
            CHECK(translucency_plane(It, 0.3, d)
                  == Approx(clamp_unit(1 - (It - 0.3) / d)).margin(1e-14));
        }
}



TEST_CASE("Translucency: eq. 11, clamping, and g = 1 gives eq. 9", "[shading]")
{
    const double T1 = 0.25, T2 = 0.45, D = 0.25;
    for (double It = 0; It <= 1.0; It += 0.02) {
        CAPTURE(It);
        // g = 1, the centre of the silhouette: eq. 9
        CHECK(translucency_ellipsoid(It, 1.0, T1, T2, D)
              == translucency_plane(It, T1, D));
        // g = 0, the limb: eq. 9 with T2 for T1
        CHECK(translucency_ellipsoid(It, 0.0, T1, T2, D)
              == Approx(translucency_plane(It, T2, D)).margin(1e-14));
        for (double g : { 0.1, 0.5, 0.9 }) {
            double want = clamp_unit(1 - (It - T1 - (T2 - T1) * (1 - g)) / D);
            CHECK(translucency_ellipsoid(It, g, T1, T2, D)
                  == Approx(want).margin(1e-14));
        }
    }
    // both clamps: far below and far above the thresholds
    CHECK(translucency_ellipsoid(0.0, 0.5, T1, T2, D) == 1.0);
    CHECK(translucency_ellipsoid(1.0, 0.5, T1, T2, D) == 0.0);
    // hand value: It 0.5, g 0.5: 1 - (0.5 - 0.25 - 0.1)/0.25 = 0.4
    CHECK(translucency_ellipsoid(0.5, 0.5, T1, T2, D)
          == Approx(0.4).margin(1e-14));
}



namespace {

TextureParams
coverage_set(int which)
{
    TextureParams p;
    if (which == 1) {
        p.seed  = 17;
        p.fx    = 3;
        p.fy    = 0.5;
        p.terms = 8;
    } else if (which == 2) {
        p.lacunarity = 2.5;
        p.terms      = 16;
        p.gain       = 0.6;
        p.t0         = 3.0;  // > ΣC = 2.5: T never clamps to 0
        p.seed       = 5;
    }
    p.aa = AAMode::Fade;  // the solver must ignore it
    return p;
}

/// T at `count` independent random points (aa none) over a wide area.
std::vector<double>
random_samples(const TextureParams& params, int count, uint64_t seed)
{
    TextureParams p = params;
    p.aa            = AAMode::None;
    auto tex        = GardnerTexture::Create(p);
    REQUIRE(tex);
    TestRng rng(seed);
    std::vector<double> T(count);
    for (double& t : T)
        t = tex->eval2d(rng.uniform(-37 / p.fx, 41 / p.fx),
                        rng.uniform(-43 / p.fy, 35 / p.fy), Footprint {});
    return T;
}

double
fraction_above(const std::vector<double>& T, double T1)
{
    size_t n = 0;
    for (double t : T)
        n += t > T1;
    return double(n) / double(T.size());
}

}  // namespace



TEST_CASE("Coverage: the solved T1 leaves that fraction of the plane",
          "[shading]")
{
    for (int which : { 0, 1, 2 }) {
        TextureParams p       = coverage_set(which);
        std::vector<double> T = random_samples(p, 20000, 100 + which);
        double last_T1        = HUGE_VAL;
        for (double c : { 0.2, 0.5, 0.8 }) {
            double T1 = solve_t1_for_coverage(p, c);
            CAPTURE(which, c, T1);
            CHECK(fraction_above(T, T1) == Approx(c).margin(0.03));
            CHECK(T1 < last_T1);  // more coverage, lower threshold
            last_T1 = T1;
        }
        CHECK(fraction_above(T, solve_t1_for_coverage(p, 0.0)) <= 0.03);
        CHECK(fraction_above(T, solve_t1_for_coverage(p, 1.0)) >= 0.97);
    }
}



TEST_CASE("Coverage: 0 and 1 give the max and min of the estimator's T",
          "[shading]")
{
    // The documented estimator: 256 × 256 points (k+0.5)/N, frac((k+0.5)φ)
    // of a rank-1 lattice over 8/fx × 8/fy units, aa none.
    for (int which : { 0, 1 }) {
        TextureParams p = coverage_set(which);
        TextureParams q = p;
        q.aa            = AAMode::None;
        auto tex        = GardnerTexture::Create(q);
        REQUIRE(tex);
        const int N      = 256 * 256;
        const double phi = (std::sqrt(5.0) - 1) / 2;
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (int k = 0; k < N; ++k) {
            double u = (k + 0.5) / N;
            double v = (k + 0.5) * phi;
            v -= std::floor(v);
            double T = tex->eval2d(u * 8 / p.fx, v * 8 / p.fy, Footprint {});
            lo       = std::min(lo, T);
            hi       = std::max(hi, T);
        }
        CAPTURE(which);
        CHECK(solve_t1_for_coverage(p, 0.0) == Approx(hi).margin(1e-12));
        CHECK(solve_t1_for_coverage(p, 1.0) == Approx(lo).margin(1e-12));
    }
}



TEST_CASE("Coverage: deterministic, and resolve_t1 uses it only when set",
          "[shading]")
{
    TextureParams p = coverage_set(1);
    double a        = solve_t1_for_coverage(p, 0.4);
    double b        = solve_t1_for_coverage(p, 0.4);
    CHECK(a == b);
    TranslucencyParams tp;
    tp.t1 = 0.123;
    CHECK(resolve_t1(p, tp) == 0.123);
    tp.coverage = 0.4;
    CHECK(resolve_t1(p, tp) == a);
}
