// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// Antialiasing by series truncation (model.md §5): the weight curves, the
// per-term phase rates, where the series stops, and that K does not move.

#include "gardner/texture.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

using namespace gardner;
using gardner_test::make;
using gardner_test::TestRng;

namespace {

const double kTestPi = 3.14159265358979323846;


/// model.md §5.3, written out independently.
double
spec_weight(AAMode mode, double q, double rho)
{
    switch (mode) {
    case AAMode::None: return 1;
    case AAMode::Truncate: return rho <= q * kTestPi ? 1 : 0;
    case AAMode::Fade: {
        double e0 = q * kTestPi, e1 = 2 * q * kTestPi;  // revision 2
        double t = std::min(std::max((rho - e0) / (e1 - e0), 0.0), 1.0);
        return 1 - t * t * (3 - 2 * t);
    }
    case AAMode::Box:
        if (rho >= 2 * kTestPi * q)
            return 0;
        return rho == 0 ? 1 : std::sin(rho / 2) / (rho / 2);
    }
    return 1;
}

double
above(double v)
{
    return std::nextafter(v, std::numeric_limits<double>::infinity());
}

double
below(double v)
{
    return std::nextafter(v, -std::numeric_limits<double>::infinity());
}

}  // namespace



TEST_CASE("AA: none weighs every term 1", "[aa]")
{
    for (double q : { 1.0, 0.5 })
        for (double rho : { 0.0, 1.0, kTestPi, 10.0, 1e6 })
            CHECK(aa_weight(AAMode::None, q, rho) == 1.0);
}



TEST_CASE("AA: truncate is 1 up to q*pi and 0 past it", "[aa]")
{
    for (double q : { 1.0, 0.5 }) {
        CAPTURE(q);
        CHECK(aa_weight(AAMode::Truncate, q, 0.0) == 1.0);
        CHECK(aa_weight(AAMode::Truncate, q, 0.5 * q * kTestPi) == 1.0);
        CHECK(aa_weight(AAMode::Truncate, q, q * kTestPi) == 1.0);
        CHECK(aa_weight(AAMode::Truncate, q, above(q * kTestPi)) == 0.0);
        CHECK(aa_weight(AAMode::Truncate, q, 2 * q * kTestPi) == 0.0);
        CHECK(aa_weight(AAMode::Truncate, q, 100.0) == 0.0);
    }
}



TEST_CASE("AA: fade is 1 below q*pi, 0 from 2q*pi, 1/2 at 3q*pi/2", "[aa]")
{
    for (double q : { 1.0, 0.5 }) {
        CAPTURE(q);
        CHECK(aa_weight(AAMode::Fade, q, 0.0) == 1.0);
        CHECK(aa_weight(AAMode::Fade, q, 0.5 * q * kTestPi) == 1.0);
        CHECK(aa_weight(AAMode::Fade, q, q * kTestPi) == 1.0);
        CHECK(aa_weight(AAMode::Fade, q, q * kTestPi * (1 + 1e-6)) < 1.0);
        CHECK(aa_weight(AAMode::Fade, q, 1.5 * q * kTestPi)
              == Approx(0.5).margin(1e-14));
        CHECK(aa_weight(AAMode::Fade, q, 2 * q * kTestPi * (1 - 1e-6)) > 0.0);
        CHECK(aa_weight(AAMode::Fade, q, 2 * q * kTestPi) == 0.0);
        CHECK(aa_weight(AAMode::Fade, q, 6 * q * kTestPi) == 0.0);
        // smoothstep in between, and never increasing
        double prev = 1;
        for (int k = 0; k <= 100; ++k) {
            double rho = 2.4 * q * kTestPi * k / 100;
            double w   = aa_weight(AAMode::Fade, q, rho);
            CAPTURE(rho);
            CHECK(w == Approx(spec_weight(AAMode::Fade, q, rho)).margin(1e-14));
            CHECK(w <= prev);
            prev = w;
        }
    }
    // a hand value: rho = 1.8 q pi, t = 0.8, smoothstep = 0.896
    CHECK(aa_weight(AAMode::Fade, 1.0, 1.8 * kTestPi)
          == Approx(1 - 0.896).margin(1e-12));
}



TEST_CASE("AA: revision 1's fade is fade with aa_cutoff halved", "[aa]")
{
    // model.md §5.6: revision 1 faded over q*pi/2 .. q*pi.
    for (double q : { 1.0, 0.5, 1.7 })
        for (int k = 0; k <= 200; ++k) {
            double rho = 1.2 * q * kTestPi * k / 200;
            double t
                = std::min(std::max((rho - q * kTestPi / 2) / (q * kTestPi / 2),
                                    0.0),
                           1.0);
            CAPTURE(q, rho);
            CHECK(aa_weight(AAMode::Fade, q / 2, rho)
                  == Approx(1 - t * t * (3 - 2 * t)).margin(1e-14));
        }
}



TEST_CASE("AA: box is sinc(rho/2) below 2*pi*q and 0 from there", "[aa]")
{
    for (double q : { 1.0, 0.5 }) {
        CAPTURE(q);
        CHECK(aa_weight(AAMode::Box, q, 0.0) == 1.0);
        CHECK(aa_weight(AAMode::Box, q, 2 * kTestPi * q) == 0.0);
        CHECK(aa_weight(AAMode::Box, q, 3 * kTestPi * q) == 0.0);
        double rho = below(2 * kTestPi * q);
        CHECK(aa_weight(AAMode::Box, q, rho)
              == Approx(std::sin(rho / 2) / (rho / 2)).margin(1e-14));
        for (int k = 1; k < 50; ++k) {
            rho = 2 * kTestPi * q * k / 50;
            CAPTURE(rho);
            CHECK(aa_weight(AAMode::Box, q, rho)
                  == Approx(std::sin(rho / 2) / (rho / 2)).margin(1e-14));
        }
    }
    // hand values: sinc(pi/2) = 2/pi (rho = pi), sinc(pi/4) (rho = pi/2)
    CHECK(aa_weight(AAMode::Box, 1.0, kTestPi)
          == Approx(2 / kTestPi).margin(1e-14));
    CHECK(aa_weight(AAMode::Box, 0.5, kTestPi / 2)
          == Approx(std::sqrt(0.5) / (kTestPi / 4)).margin(1e-14));
    CHECK(aa_weight(AAMode::Box, 0.5, kTestPi) == 0.0);
    CHECK(aa_weight(AAMode::Box, 0.5, below(kTestPi))
          == Approx(2 / kTestPi).margin(1e-12));
}



TEST_CASE("AA: box over a turned parallelogram is its box filter", "[aa]")
{
    // model.md §5.1: the mean of sin(k·p + c) over p0 + s·a + t·b,
    // s, t in [-1/2, 1/2], by a 256 × 256 midpoint rule, is
    // w·sin(k·p0 + c); c is chosen so that sin(k·p0 + c) = 1.
    TestRng rng(31);
    for (int n = 0; n < 60; ++n) {
        glm::dvec3 a(rng.uniform(-1, 1), rng.uniform(-1, 1),
                     rng.uniform(-1, 1));
        glm::dvec3 b(rng.uniform(-1, 1), rng.uniform(-1, 1),
                     rng.uniform(-1, 1));
        glm::dvec3 k(rng.uniform(-3, 3), rng.uniform(-3, 3),
                     rng.uniform(-3, 3));
        const double q = n % 3 == 0 ? 0.5 : 1.0;
        Footprint fp   = footprint_from_derivatives(a, b);
        const int M    = 256;
        double mean    = 0;
        for (int i = 0; i < M; ++i)
            for (int j = 0; j < M; ++j) {
                double s = (i + 0.5) / M - 0.5, t = (j + 0.5) / M - 0.5;
                mean += std::cos(s * glm::dot(k, a) + t * glm::dot(k, b));
            }
        mean /= double(M) * M;
        double wu = glm::dot(k, a), wv = glm::dot(k, b);
        double rho = std::max(std::fabs(wu), std::fabs(wv));
        CAPTURE(n, wu, wv, rho);
        double w = aa_weight(AAMode::Box, q, k, fp);
        if (rho < 2 * kTestPi * q)
            CHECK(w == Approx(mean).margin(2e-5));
        else
            CHECK(w == 0.0);
        // The other modes take rho = max(|w_u|, |w_v|) (model.md §5.3).
        for (AAMode m : { AAMode::None, AAMode::Truncate, AAMode::Fade })
            CHECK(aa_weight(m, q, k, fp) == spec_weight(m, q, rho));
    }
    // Axis-aligned steps: the one-dimensional sinc of revision 1.
    Footprint fp { 0.01, 0.02, 0.03 };
    for (double F : { 1.0, 30.0, 200.0, 400.0 }) {
        CAPTURE(F);
        CHECK(aa_weight(AAMode::Box, 1.0, { F, 0, 0 }, fp)
              == aa_weight(AAMode::Box, 1.0, F * 0.01));
        CHECK(aa_weight(AAMode::Box, 1.0, { 0, F, 0 }, fp)
              == aa_weight(AAMode::Box, 1.0, F * 0.02));
        CHECK(aa_weight(AAMode::Box, 1.0, { 0, 0, F }, fp)
              == aa_weight(AAMode::Box, 1.0, F * 0.03));
    }
}



TEST_CASE("AA: footprint_from_derivatives keeps a, b and their max |.|", "[aa]")
{
    Footprint fp = footprint_from_derivatives({ -0.5, 0.25, 0.0 },
                                              { 0.125, -2.0, -3.0 });
    CHECK(fp.a == glm::dvec3(-0.5, 0.25, 0.0));
    CHECK(fp.b == glm::dvec3(0.125, -2.0, -3.0));
    CHECK(fp.dx == 0.5);
    CHECK(fp.dy == 2.0);
    CHECK(fp.dz == 3.0);
    fp = footprint_from_derivatives({ 1e-3, -4.0, 7.0 }, { -2e-3, 1.0, 6.5 });
    CHECK(fp.dx == 2e-3);
    CHECK(fp.dy == 4.0);
    CHECK(fp.dz == 7.0);
    fp = footprint_from_derivatives({ 0, 0, 0 }, { -0.0, 0, 0 });
    CHECK(fp.dx == 0.0);
    CHECK(fp.dy == 0.0);
    CHECK(fp.dz == 0.0);
}



namespace {

struct WeightCase {
    TextureParams params;
    Footprint fp;
    bool three_d;
};

std::vector<WeightCase>
weight_cases()
{
    std::vector<WeightCase> cases;
    const Footprint fps[] = {
        { 0, 0, 0 },          { 1e-3, 1e-3, 0 },      { 0.01, 0.002, 0.003 },
        { 0.002, 0.02, 0.0 }, { 0.001, 0.001, 0.05 }, { 0.3, 0.3, 0.3 },
        { 5.0, 5.0, 5.0 }
    };
    for (AAMode mode :
         { AAMode::None, AAMode::Truncate, AAMode::Fade, AAMode::Box })
        for (double q : { 1.0, 0.5, 1.7 })
            for (int terms : { 6, 16, 0 })
                for (const Footprint& fp : fps)
                    for (bool three_d : { false, true }) {
                        TextureParams p;
                        p.aa         = mode;
                        p.aa_cutoff  = q;
                        p.terms      = terms;
                        p.fx         = 1.3;
                        p.fy         = 0.6;
                        p.lacunarity = terms == 6 ? 2.5 : 2.0;
                        p.zphase     = 2.0;
                        cases.push_back({ p, fp, three_d });
                    }
    return cases;
}

}  // namespace



TEST_CASE("AA: weights follow the per-term phase rates of model.md §5.2",
          "[aa]")
{
    for (const WeightCase& c : weight_cases()) {
        const TextureParams& p = c.params;
        GardnerTexture tex     = make(p);
        const int n            = p.terms == 0 ? 24 : p.terms;
        REQUIRE(int(tex.terms().size()) == n);
        double wx[24], wy[24];
        int nx = -1, ny = -1;
        tex.weights(c.fp, c.three_d, wx, &nx, wy, &ny);

        // The rates, straight from model.md §5.2.
        std::vector<double> ex(n), ey(n);
        int want_nx = n, want_ny = n;
        for (int i = 1; i <= n; ++i) {
            double FX = 2 * kTestPi * p.fx * std::pow(p.lacunarity, i - 1);
            double FY = 2 * kTestPi * p.fy * std::pow(p.lacunarity, i - 1);
            double rx = FX * c.fp.dx + p.phase * (FY / 2) * c.fp.dy;
            double ry = FY * c.fp.dy + p.phase * (FX / 2) * c.fp.dx;
            if (c.three_d) {
                rx += p.zphase * (FX / 2) * c.fp.dz;
                ry += p.zphase * (FX / 2) * c.fp.dz;
            }
            ex[i - 1] = spec_weight(p.aa, p.aa_cutoff, rx);
            ey[i - 1] = spec_weight(p.aa, p.aa_cutoff, ry);
            if (want_nx == n && ex[i - 1] == 0)
                want_nx = i - 1;
            if (want_ny == n && ey[i - 1] == 0)
                want_ny = i - 1;
        }
        CAPTURE(aa_mode_name(p.aa), p.aa_cutoff, p.terms, c.fp.dx, c.fp.dy,
                c.fp.dz, c.three_d);
        CHECK(nx == want_nx);
        CHECK(ny == want_ny);
        for (int i = 0; i < std::min(nx, want_nx); ++i) {
            CAPTURE(i);
            CHECK(wx[i] == Approx(ex[i]).margin(1e-9));
            CHECK(wx[i] != 0.0);
        }
        for (int i = 0; i < std::min(ny, want_ny); ++i) {
            CAPTURE(i);
            CHECK(wy[i] == Approx(ey[i]).margin(1e-9));
            CHECK(wy[i] != 0.0);
        }
    }
}



TEST_CASE("AA: the 3-D rate adds the zphase term, 2-D ignores dz", "[aa]")
{
    TextureParams p;
    p.aa               = AAMode::Truncate;
    p.terms            = 16;
    GardnerTexture tex = make(p);
    double wx[24], wy[24];
    int nx2, ny2, nx3, ny3, nxf, nyf;
    // dx = dy = 1/64: 2-D rate of term i is 2π·2^(i-1)/64·(1 + π/4).
    tex.weights({ 1.0 / 64, 1.0 / 64, 0.0 }, false, wx, &nxf, wy, &nyf);
    tex.weights({ 1.0 / 64, 1.0 / 64, 1.0 / 16 }, false, wx, &nx2, wy, &ny2);
    tex.weights({ 1.0 / 64, 1.0 / 64, 1.0 / 16 }, true, wx, &nx3, wy, &ny3);
    // 2π·2^(i-1)/64·1.785 <= π  <=>  2^(i-1) <= 17.9: terms 1..5 survive.
    CHECK(nxf == 5);
    CHECK(nyf == 5);
    CHECK(nx2 == nxf);
    CHECK(ny2 == nyf);
    // + π·(FX/2)/16 = π²·2^(i-1)/16: total 2π·2^(i-1)·(0.02789 + 0.09817)
    // <= π  <=>  2^(i-1) <= 3.97: terms 1..2 survive.
    CHECK(nx3 == 2);
    CHECK(ny3 == 2);
}



namespace {

/// Revision 3 in 3-D at Footprint{10, 10, 10}, a = (10, 0, 10) and
/// b = (0, 10, 0): sideband (n, m) = (0, -2) of every x-series term has
/// k·a = 10·FX - 2·(FX/2)·10 = 0 and k·b = 0, so it keeps the weight 1
/// (model.md §5.2, 5.3) while every other sideband is past the cutoff:
/// T = K·(Sx + T0)·T0 with Sx = Σ C_i·J_0(phase)·J_2(zphase)·sin(FX_i·(x -
/// z) + ψx_i) (J_-2 = J_2).  Truncate's carriers stop both series.
double
sidebands_huge_3d(const GardnerTexture& tex, const glm::dvec3& p)
{
    const TextureParams& prm = tex.params();
    if (prm.aa == AAMode::Truncate)
        return tex.K() * tex.T0() * tex.T0();
    const double J = std::cyl_bessel_j(0.0, prm.phase)
                     * std::cyl_bessel_j(2.0, prm.zphase);
    double Sx = 0;
    for (const GardnerTexture::Term& t : tex.terms())
        Sx += t.C * J * std::sin(2 * kTestPi * (t.fx * (p.x - p.z) + t.psix));
    return std::clamp(tex.K() * (Sx + tex.T0()) * tex.T0(), 0.0, 1.0);
}

}  // namespace



TEST_CASE("AA: removing every term leaves T = K*T0^2, K unchanged", "[aa]")
{
    for (AAPhase phase :
         { AAPhase::Carson, AAPhase::Filter, AAPhase::Sidebands }) {
        for (AAMode mode : { AAMode::Truncate, AAMode::Fade, AAMode::Box }) {
            for (int terms : { 1, 6, 16 }) {
                for (double t0 : { -1.0, 0.5, 3.0 }) {  // -1: auto
                    TextureParams p;
                    p.aa_phase = phase;
                    p.aa       = mode;
                    p.terms    = terms;
                    p.gain     = 0.6;
                    p.c1       = 1.5;
                    p.seed     = 4;
                    if (t0 >= 0)
                        p.t0 = t0;
                    GardnerTexture tex = make(p);
                    double sumC        = 0;
                    for (int i = 0; i < terms; ++i)
                        sumC += 1.5 * std::pow(0.6, i);
                    double T0   = t0 >= 0 ? t0 : sumC;
                    double want = T0 * T0 / ((sumC + T0) * (sumC + T0));
                    Footprint huge { 10.0, 10.0, 10.0 };
                    double wx[24], wy[24];
                    int nx, ny;
                    tex.weights(huge, false, wx, &nx, wy, &ny);
                    REQUIRE(nx == 0);
                    REQUIRE(ny == 0);
                    CAPTURE(aa_phase_name(phase), aa_mode_name(mode), terms,
                            t0);
                    CHECK(tex.eval2d(0.3, 0.7, huge)
                          == Approx(want).epsilon(1e-12));
                    const glm::dvec3 p3 { 0.3, 0.7, 0.2 };
                    if (phase != AAPhase::Sidebands) {
                        CHECK(tex.eval3d(p3, huge)
                              == Approx(want).epsilon(1e-12));
                    } else {
                        // Within model.md §5.2's tolerance of the sum.
                        CHECK(
                            tex.eval3d(p3, huge)
                            == Approx(sidebands_huge_3d(tex, p3)).margin(2e-4));
                    }
                    if (t0 < 0) {
                        CHECK(tex.eval2d(-1.1, 2.9, huge)
                              == Approx(0.25).epsilon(1e-12));
                    }
                }
            }
        }
    }
}



TEST_CASE("AA: a truncated series keeps the K of all n terms", "[aa]")
{
    // Truncate, dx = dy = 0.1: rate of term i is 2π·2^(i-1)·0.1·(1 + π/4),
    // <= π for i <= 2 only.  T = K·(Sx₂+T0)·(Sy₂+T0) with K of all 6 terms.
    TextureParams p;
    p.aa               = AAMode::Truncate;
    p.aa_phase         = AAPhase::Carson;  // model.md §5.2's first revision
    GardnerTexture tex = make(p);
    double sumC        = 0;
    for (int i = 0; i < 6; ++i)
        sumC += std::pow(0.707, i);
    const double K = 1 / (4 * sumC * sumC), T0 = sumC;
    const double ph = kTestPi / 2;
    Footprint fp { 0.1, 0.1, 0 };
    for (double x : { 0.1, 0.37, -1.3, 2.9 })
        for (double y : { -0.2, 0.55, 1.7 }) {
            double Sx = 0, Sy = 0;
            for (int i = 1; i <= 2; ++i) {
                double F = 2 * kTestPi * std::pow(2.0, i - 1);
                double C = std::pow(0.707, i - 1);
                Sx += C * std::sin(F * x + ph * std::sin(F * y / 2));
                Sy += C * std::sin(F * y + ph * std::sin(F * x / 2));
            }
            double want = K * (Sx + T0) * (Sy + T0);
            CAPTURE(x, y);
            CHECK(tex.eval2d(x, y, fp) == Approx(want).margin(1e-9));
        }
    // The K the texture reports does not depend on any footprint.
    CHECK(tex.K() == Approx(K).epsilon(1e-14));
}



TEST_CASE("AA: a footprint only ever removes detail", "[aa]")
{
    // Fade, growing footprints: each series' term count never increases.
    TextureParams p;
    p.terms            = 0;  // auto
    GardnerTexture tex = make(p);
    int last_nx = 1000, last_ny = 1000;
    for (double d = 1e-8; d < 10; d *= 1.7) {
        double wx[24], wy[24];
        int nx, ny;
        tex.weights({ d, d, 0 }, false, wx, &nx, wy, &ny);
        CAPTURE(d);
        CHECK(nx <= last_nx);
        CHECK(ny <= last_ny);
        CHECK(nx <= 24);
        last_nx = nx;
        last_ny = ny;
    }
    CHECK(last_nx == 0);
}
