// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// aa_widen (beyond the paper): the variance the antialiasing weights remove
// (GardnerTexture::removed_variance) against a brute-force average over the
// footprints of a whole period of the texture, and widen_ramp() against
// eq. 9 widened about its midpoint, written out here.

#include "gardner/params.h"
#include "gardner/shading.h"
#include "gardner/texture.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace gardner;
using gardner_test::make;
using gardner_test::TestRng;

TEST_CASE("Widen: removed_variance is the spread of T inside the footprint",
          "[widen]")
{
    // The quantity aa_widen needs is how far T varies, inside a pixel's
    // footprint, around the antialiased value.  With aa=box and no phase
    // modulation every weight is the exact box average of its sinusoid
    // (sin(FΔ/2)/(FΔ/2)) and the box average of the product of the
    // independent x and y series is the product of their averages, so T_box
    // is the footprint's mean of T; the mean over the footprint of
    // (T - T_box)², averaged over one whole base period (which makes the
    // harmonics orthogonal), is then exactly removed_variance().  Checked
    // here by brute force: 32 × 32 positions × 32 × 32 midpoint samples.
    for (double fpx : { 0.02, 0.05, 0.09 }) {
        TextureParams p;
        p.terms            = 4;  // the fourth term has 8 cycles per unit
        p.phase            = 0;
        p.seed             = 7;
        p.aa               = AAMode::Box;
        GardnerTexture tex = make(p);
        Footprint fp { fpx, fpx * 1.3, 0 };
        const int N = 32, M = 32;
        double sum = 0;
        for (int j = 0; j < N; ++j)
            for (int i = 0; i < N; ++i) {
                double X = (i + 0.5) / N, Y = (j + 0.5) / N;
                double Tbox = tex.eval2d(X, Y, fp);
                for (int b = 0; b < M; ++b)
                    for (int a = 0; a < M; ++a) {
                        double x = X + ((a + 0.5) / M - 0.5) * fp.dx;
                        double y = Y + ((b + 0.5) / M - 0.5) * fp.dy;
                        double d = tex.eval2d(x, y, Footprint {}) - Tbox;
                        sum += d * d;
                    }
            }
        double direct = sum / (double(N) * N * M * M);
        CAPTURE(fpx, direct);
        CHECK(direct > 1e-5);  // something was removed
        // The midpoint rule's error is about (FΔ)²/(24 M²) of a term.
        CHECK(tex.removed_variance(fp, false) == Approx(direct).epsilon(2e-3));
    }
    for (AAPhase ph :
         { AAPhase::Sidebands, AAPhase::Filter, AAPhase::Carson }) {
        CAPTURE(aa_phase_name(ph));
        TextureParams p;  // box: a tiny footprint removes a tiny variance
        p.aa_phase         = ph;
        GardnerTexture tex = make(p);
        CHECK(tex.removed_variance(Footprint {}, false) == 0);
        CHECK(tex.removed_variance(Footprint {}, true) == 0);
        double tiny = tex.removed_variance(Footprint { 1e-9, 1e-9, 1e-9 },
                                           true);
        CHECK(tiny >= 0);
        CHECK(tiny < 1e-14);
        p.aa = AAMode::Fade;  // every weight exactly 1 below q·π
        GardnerTexture fade = make(p);
        CHECK(fade.removed_variance(Footprint { 1e-9, 1e-9, 1e-9 }, true) == 0);
    }
}

TEST_CASE("Widen: eval2d/eval3d give removed_variance from the same weights",
          "[widen]")
{
    // The views take T and σ² from one evaluation of the weights: the same
    // bits as eval2d()/eval3d() and removed_variance() called apart.
    TestRng rng(17);
    for (int n = 0; n < 400; ++n) {
        TextureParams p;
        p.aa               = AAMode(n % 4);
        p.aa_phase         = n % 8 < 4 ? AAPhase::Filter : AAPhase::Carson;
        p.seed             = uint64_t(n);
        p.terms            = n % 3 == 0 ? 0 : 6;
        GardnerTexture tex = make(p);
        glm::dvec3 a(rng.uniform(-1, 1), rng.uniform(-1, 1),
                     rng.uniform(-1, 1));
        glm::dvec3 b(rng.uniform(-1, 1), rng.uniform(-1, 1),
                     rng.uniform(-1, 1));
        Footprint fp
            = footprint_from_derivatives(std::exp(rng.uniform(-7, 0)) * a,
                                         std::exp(rng.uniform(-7, 0)) * b);
        glm::dvec3 P(rng.uniform(-9, 9), rng.uniform(-9, 9),
                     rng.uniform(-9, 9));
        double s2 = -1, s3 = -1;
        CAPTURE(n, aa_mode_name(p.aa), aa_phase_name(p.aa_phase));
        CHECK(tex.eval2d(P.x, P.y, fp, &s2) == tex.eval2d(P.x, P.y, fp));
        CHECK(s2 == tex.removed_variance(fp, false));
        CHECK(tex.eval3d(P, fp, &s3) == tex.eval3d(P, fp));
        CHECK(s3 == tex.removed_variance(fp, true));
    }
}

TEST_CASE("Widen: widen_ramp widens eq. 9 about its midpoint", "[widen]")
{
    TestRng rng(3);
    for (int n = 0; n < 2000; ++n) {
        double T1 = rng.uniform(-0.5, 0.8), T2 = rng.uniform(-0.5, 0.8);
        double D = rng.uniform(0.01, 1), k = rng.uniform(0.5, 20);
        double s2 = rng.uniform(0, 0.05), It = rng.uniform(-0.2, 1.2);
        double g  = rng.uniform(0, 1);
        Ramp r    = widen_ramp(Ramp { T1, T2, D }, k, s2);
        double Dw = std::sqrt(D * D + k * s2);
        CHECK(r.D == Approx(Dw).epsilon(1e-14));
        // eq. 9 widened: TR = clamp(1/2 - (It - T1 - D/2)/D', 0, 1).
        double want = std::clamp(0.5 - (It - T1 - D / 2) / Dw, 0.0, 1.0);
        CHECK(translucency_plane(It, r.T1, r.D) == Approx(want).margin(1e-12));
        // eq. 11 widened the same way about its own threshold.
        double thr    = T1 + (T2 - T1) * (1 - g);
        double want11 = std::clamp(0.5 - (It - thr - D / 2) / Dw, 0.0, 1.0);
        CHECK(translucency_ellipsoid(It, g, r.T1, r.T2, r.D)
              == Approx(want11).margin(1e-12));
    }
    // Off: the model's ramp, bit for bit.
    Ramp same = widen_ramp(Ramp { 0.1, 0.3, 0.25 }, 0, 0.02);
    CHECK((same.T1 == 0.1 && same.T2 == 0.3 && same.D == 0.25));
    same = widen_ramp(Ramp { 0.1, 0.3, 0.25 }, 12, 0);
    CHECK((same.T1 == 0.1 && same.T2 == 0.3 && same.D == 0.25));
}
