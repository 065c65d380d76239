// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// Revision 3 of model.md §5 (§5.2 and 5.5): `aa_phase=sidebands`
// against an independent long-double evaluation of the sideband sum with
// |n|, |m| <= 30 (its own Bessel series, its own weights and stopping
// rule), on random samples with rotated and sheared parallelograms, 2-D
// and 3-D; and `aa_ramp=expect` against a numerical integral of the ramp.

#include "gardner/plane_view.h"
#include "gardner/shading.h"
#include "gardner/texture.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace gardner;
using gardner_test::make;
using gardner_test::TestRng;

namespace {

using LD              = long double;
constexpr LD kPiL     = 3.141592653589793238462643383279502884L;
constexpr int kRefMax = 30;  // model.md §5.2: the tests' |n|, |m| <= 30

/// J_n(β) by its power series Σ_k (-1)^k (β/2)^(2k+n) / (k!(n+k)!), n >= 0.
LD
bessel_series(int n, LD beta)
{
    LD term = 1;
    for (int k = 1; k <= n; ++k)
        term *= (beta / 2) / k;  // (β/2)^n / n!
    LD sum = term;
    for (int k = 1; k < 200; ++k) {
        term *= -(beta / 2) * (beta / 2) / (LD(k) * LD(n + k));
        sum += term;
        if (std::fabs(term) < 1e-30L)
            break;
    }
    return sum;
}

/// J_n for n in [-30, 30], J_-n = (-1)^n J_n.
std::vector<LD>
bessels(LD beta)
{
    std::vector<LD> J(2 * kRefMax + 1);
    for (int n = 0; n <= kRefMax; ++n) {
        LD j           = bessel_series(n, beta);
        J[kRefMax + n] = j;
        J[kRefMax - n] = n % 2 ? -j : j;
    }
    return J;
}

LD
sinc_l(LD v)
{
    return std::fabs(v) < 1e-12L ? 1.0L - v * v / 6 : std::sin(v) / v;
}

/// model.md §5.3's weight of one sinusoid of pixel-space frequency (wu, wv).
LD
weight_l(AAMode mode, LD q, LD wu, LD wv)
{
    LD rho = std::max(std::fabs(wu), std::fabs(wv));
    switch (mode) {
    case AAMode::None: return 1;
    case AAMode::Truncate: return rho <= q * kPiL ? 1 : 0;
    case AAMode::Fade: {
        LD t = std::clamp((rho - q * kPiL) / (q * kPiL), 0.0L, 1.0L);
        return 1 - t * t * (3 - 2 * t);
    }
    case AAMode::Box:
        return rho < 2 * kPiL * q ? sinc_l(wu / 2) * sinc_l(wv / 2) : 0;
    }
    return 1;
}

struct Reference {
    LD T, sigma2;
};

/// T and σ² of model.md §5.2 and 5.5 for aa_phase=sidebands, in long double.
Reference
reference(const GardnerTexture& tex, const glm::dvec3& P, const Footprint& fp,
          bool three_d)
{
    const TextureParams& prm = tex.params();
    const std::vector<LD> J1 = bessels(prm.phase);
    const std::vector<LD> J2 = bessels(prm.zphase);
    const glm::dvec3 p       = tex.to_texture_space(P);
    const LD x = p.x, y = p.y, z = three_d ? p.z : 0.0;
    auto dot = [](LD kx, LD ky, LD kz, const glm::dvec3& v) {
        return kx * v.x + ky * v.y + kz * v.z;
    };
    const int M = three_d ? kRefMax : 0;
    LD S[2] = { 0, 0 }, V[2] = { 0, 0 }, R[2] = { 0, 0 };
    bool on[2] = { true, true };
    for (const auto& t : tex.terms()) {
        const LD FX = 2 * kPiL * t.fx, FY = 2 * kPiL * t.fy, C = t.C;
        for (int s = 0; s < 2; ++s) {
            // The x series: carrier (FX, 0, 0), θ1 = FY·y/2 + φy along
            // (0, FY/2, 0); y swaps the axes; θ2 = FX·z/2 along (0, 0, FX/2).
            LD kc[3] = { s == 0 ? FX : 0, s == 0 ? 0 : FY, 0 };
            LD k1[3] = { s == 0 ? 0 : FX / 2, s == 0 ? FY / 2 : 0, 0 };
            LD c     = s == 0 ? FX * x + 2 * kPiL * t.psix
                              : FY * y + 2 * kPiL * t.psiy;
            LD th    = s == 0 ? FY * y / 2 + 2 * kPiL * t.phiy
                              : FX * x / 2 + 2 * kPiL * t.phix;
            LD thz   = FX * z / 2;
            LD sum = 0, kappa = 0;
            bool any = false;
            if (on[s] && prm.aa == AAMode::Truncate
                && weight_l(prm.aa, prm.aa_cutoff, dot(kc[0], kc[1], 0, fp.a),
                            dot(kc[0], kc[1], 0, fp.b))
                       == 0)
                on[s] = false;  // §5.3: truncate's carrier stops the series
            for (int n = -kRefMax; n <= kRefMax && on[s]; ++n)
                for (int m = -M; m <= M; ++m) {
                    LD j  = J1[kRefMax + n] * (three_d ? J2[kRefMax + m] : 1);
                    LD kx = kc[0] + n * k1[0], ky = kc[1] + n * k1[1];
                    LD kz = m * FX / 2;
                    LD w  = weight_l(prm.aa, prm.aa_cutoff,
                                     dot(kx, ky, kz, fp.a),
                                     dot(kx, ky, kz, fp.b));
                    any |= w != 0;
                    sum += j * w * std::sin(c + n * th + m * thz);
                    kappa += j * j * w * w;
                }
            // §5.3: the series stops at its first term whose weights are all 0.
            on[s] = on[s] && any;
            if (!on[s])
                kappa = 0, sum = 0;
            S[s] += C * sum;
            V[s] += C * C * kappa / 2;
            R[s] += C * C * (1 - kappa) / 2;
        }
    }
    const LD K = tex.K(), T0 = tex.T0();
    LD T  = std::clamp(K * (S[0] + T0) * (S[1] + T0), 0.0L, 1.0L);
    LD s2 = K * K
            * ((T0 * T0 + V[1]) * R[0] + (T0 * T0 + V[0]) * R[1] + R[0] * R[1]);
    return { T, s2 };
}

/// The closed form of eq. 6/7 (every weight 1), in long double.
LD
closed_form(const GardnerTexture& tex, const glm::dvec3& P, bool three_d)
{
    const TextureParams& prm = tex.params();
    const glm::dvec3 p       = tex.to_texture_space(P);
    LD Sx = 0, Sy = 0;
    for (const auto& t : tex.terms()) {
        const LD FX = 2 * kPiL * t.fx, FY = 2 * kPiL * t.fy;
        LD Pz = three_d ? prm.zphase * std::sin(FX * LD(p.z) / 2) : 0;
        LD PX = prm.phase * std::sin(FY * LD(p.y) / 2 + 2 * kPiL * t.phiy) + Pz;
        LD PY = prm.phase * std::sin(FX * LD(p.x) / 2 + 2 * kPiL * t.phix) + Pz;
        Sx += t.C * std::sin(FX * LD(p.x) + PX + 2 * kPiL * t.psix);
        Sy += t.C * std::sin(FY * LD(p.y) + PY + 2 * kPiL * t.psiy);
    }
    return std::clamp(tex.K() * (Sx + tex.T0()) * (Sy + tex.T0()), 0.0L, 1.0L);
}

/// A rotated, sheared parallelogram: two independent random steps, each of
/// a length from far below a base period to a few periods.
Footprint
parallelogram(TestRng& rng, bool three_d)
{
    auto step = [&] {
        double len = std::exp(rng.uniform(-6, 0.5));
        return len
               * glm::dvec3(rng.uniform(-1, 1), rng.uniform(-1, 1),
                            three_d ? rng.uniform(-1, 1) : 0.0);
    };
    glm::dvec3 a = step(), b = step();
    return footprint_from_derivatives(a, b);
}

TextureParams
sideband_params(TestRng& rng, AAMode mode, int k)
{
    TextureParams p;
    p.aa         = mode;
    p.aa_phase   = AAPhase::Sidebands;
    p.seed       = k % 3 == 0 ? 0 : 40 + k;
    p.terms      = k % 3 == 0 ? 0 : (k % 3 == 1 ? 6 : 10);
    p.lacunarity = k % 2 ? 2.0 : rng.uniform(1.6, 2.4);
    p.gain       = rng.uniform(0.55, 0.8);
    p.phase      = rng.uniform(0, 3);
    p.zphase     = rng.uniform(0, 3.5);
    p.aa_cutoff  = k % 4 == 1 ? rng.uniform(1, 2) : rng.uniform(0.5, 1);
    p.offset     = glm::dvec3(rng.uniform(-9, 9), rng.uniform(-9, 9), 1.5);
    return p;
}

}  // namespace



TEST_CASE("Sidebands: T and sigma^2 match a long-double evaluation, 2-D and 3-D",
          "[sidebands]")
{
    TestRng rng(5022);
    double worst_T = 0, worst_s2 = 0;
    for (AAMode mode : { AAMode::Box, AAMode::Fade, AAMode::Truncate })
        for (bool three_d : { false, true })
            for (int k = 0; k < 6; ++k) {
                GardnerTexture tex = make(sideband_params(rng, mode, k));
                for (int j = 0; j < 40; ++j) {
                    glm::dvec3 P(rng.uniform(-50, 50), rng.uniform(-50, 50),
                                 three_d ? rng.uniform(-50, 50) : 0.0);
                    Footprint fp = parallelogram(rng, three_d);
                    double s2    = -1;
                    double T     = three_d ? tex.eval3d(P, fp, &s2)
                                           : tex.eval2d(P.x, P.y, fp, &s2);
                    Reference r  = reference(tex, P, fp, three_d);
                    CAPTURE(aa_mode_name(mode), three_d, k, j, T, double(r.T),
                            s2, double(r.sigma2));
                    // model.md §5.2's tolerance; σ² to the same order.
                    CHECK(std::fabs(T - double(r.T)) <= 2e-4);
                    CHECK(std::fabs(s2 - double(r.sigma2)) <= 2e-4);
                    worst_T  = std::max(worst_T, std::fabs(T - double(r.T)));
                    worst_s2 = std::max(worst_s2,
                                        std::fabs(s2 - double(r.sigma2)));
                }
            }
    INFO("largest |dT| " << worst_T << ", |d sigma^2| " << worst_s2);
    CHECK(worst_T <= 2e-4);
}



TEST_CASE("Sidebands: a filtered footprint changes T (the test can fail)",
          "[sidebands]")
{
    // The reference against a texture with the box weights of a footprint of
    // half a base period: far from the closed form, so the comparison above
    // checks the weights and not only the carrier.
    TextureParams p    = TextureParams();
    p.aa_phase         = AAPhase::Sidebands;
    p.seed             = 3;
    GardnerTexture tex = make(p);
    Footprint fp       = footprint_from_derivatives({ 0.3, 0.2, 0.0 },
                                                    { -0.1, 0.4, 0.0 });
    double worst_gap   = 0;
    TestRng rng(7);
    for (int j = 0; j < 50; ++j) {
        glm::dvec3 P(rng.uniform(-9, 9), rng.uniform(-9, 9), 0.0);
        double T = tex.eval2d(P.x, P.y, fp);
        CHECK(std::fabs(T - double(reference(tex, P, fp, false).T)) <= 2e-4);
        worst_gap = std::max(worst_gap,
                             std::fabs(T - double(closed_form(tex, P, false))));
    }
    CHECK(worst_gap > 0.02);
}



TEST_CASE("Sidebands: axis-aligned footprints, rates exactly at the cutoff",
          "[sidebands]")
{
    // The plane view's footprint a = (Δx, 0, 0), b = (0, Δy, 0) (model.md
    // §8), and Footprint(Δx, Δy, Δz)'s a = (Δx, 0, Δz): the x series'
    // sidebands all share one ω_u (and in 2-D the y series' one ω_v).  In
    // 2-D at Δ = 2^-k, lacunarity 2 (the plug-in's default window at a
    // power-of-two height), a carrier's ρ is q·π or 2q·π exactly, where
    // truncate's weight is still 1 (ρ <= q·π, §5.3).  In 3-D a sideband's
    // ρ there is a sum that rounds either way (in the reference too), so
    // truncate's 3-D footprints stay off the cutoff (0.9·2^-k).
    TestRng rng(2025);
    for (AAMode mode : { AAMode::Truncate, AAMode::Fade, AAMode::Box })
        for (bool three_d : { false, true })
            for (int k = 3; k <= 7; ++k)
                for (int terms : { 6, 0 }) {
                    TextureParams p;
                    p.aa               = mode;
                    p.aa_phase         = AAPhase::Sidebands;
                    p.terms            = terms;
                    p.seed             = 3;
                    GardnerTexture tex = make(p);
                    const double d     = std::ldexp(
                            three_d && mode == AAMode::Truncate ? 0.9 : 1.0, -k);
                    const Footprint fp(d, d, three_d ? d : 0.0);
                    for (int j = 0; j < 4; ++j) {
                        glm::dvec3 P(rng.uniform(-5, 5), rng.uniform(-5, 5),
                                     three_d ? rng.uniform(-5, 5) : 0.0);
                        double s2   = -1;
                        double T    = three_d ? tex.eval3d(P, fp, &s2)
                                              : tex.eval2d(P.x, P.y, fp, &s2);
                        Reference r = reference(tex, P, fp, three_d);
                        CAPTURE(aa_mode_name(mode), three_d, k, terms, j, T,
                                double(r.T), s2, double(r.sigma2));
                        CHECK(std::fabs(T - double(r.T)) <= 2e-4);
                        CHECK(std::fabs(s2 - double(r.sigma2)) <= 2e-4);
                    }
                }
}



TEST_CASE("Sidebands: aa=none is the closed form of eq. 6/7", "[sidebands]")
{
    TestRng rng(11);
    for (bool three_d : { false, true })
        for (int k = 0; k < 6; ++k) {
            GardnerTexture tex = make(sideband_params(rng, AAMode::None, k));
            for (int j = 0; j < 40; ++j) {
                glm::dvec3 P(rng.uniform(-50, 50), rng.uniform(-50, 50),
                             three_d ? rng.uniform(-50, 50) : 0.0);
                Footprint fp = parallelogram(rng, three_d);
                double s2    = -1;
                double T     = three_d ? tex.eval3d(P, fp, &s2)
                                       : tex.eval2d(P.x, P.y, fp, &s2);
                CAPTURE(three_d, k, j);
                CHECK(std::fabs(T - double(closed_form(tex, P, three_d)))
                      <= 1e-9);
                CHECK(s2 == 0);  // nothing removed
            }
        }
}



TEST_CASE("Sidebands: the packet path equals the per-sample path on every "
          "instruction set",
          "[sidebands]")
{
    TestRng rng(12);
    for (AAMode mode :
         { AAMode::Box, AAMode::Fade, AAMode::Truncate, AAMode::None })
        for (bool three_d : { false, true })
            for (int k = 0; k < 4; ++k) {
                GardnerTexture tex = make(sideband_params(rng, mode, k));
                std::vector<glm::dvec3> P;
                std::vector<Footprint> fp;
                for (int j = 0; j < 37; ++j) {
                    P.emplace_back(rng.uniform(-50, 50), rng.uniform(-50, 50),
                                   three_d ? rng.uniform(-50, 50) : 0.0);
                    fp.push_back(parallelogram(rng, three_d));
                }
                for (PacketIsa isa : { PacketIsa::SSE2, PacketIsa::AVX2,
                                       PacketIsa::AVX512, PacketIsa::Best }) {
                    std::vector<double> T(P.size()), R(P.size());
                    tex.eval_packet(isa, three_d, P.data(), fp.data(),
                                    int(P.size()), T.data(), R.data());
                    for (size_t j = 0; j < P.size(); ++j) {
                        double s2 = 0;
                        double t  = three_d
                                        ? tex.eval3d(P[j], fp[j], &s2)
                                        : tex.eval2d(P[j].x, P[j].y, fp[j], &s2);
                        CAPTURE(aa_mode_name(mode), three_d, k, j,
                                packet_isa_name(isa));
                        CHECK(std::fabs(
                                  T[j]
                                  - double(
                                      reference(tex, P[j], fp[j], three_d).T))
                              <= 2e-4);
                        // The packets take the per-sample path with the
                        // full sums of `isa`'s build, which gives every
                        // instruction set the same bits
                        // (texture_sidebands_kernel.inc).
                        CHECK(T[j] == t);
                        CHECK(R[j] == s2);
                    }
                }
            }
}



TEST_CASE("Sidebands: each way of summing a term is within 2e-4 of the "
          "exact sum",
          "[sidebands]")
{
    // texture_sidebands.cpp's three ways, each by the footprints that take
    // it: tiny (every weight 1 under truncate and fade, the polynomial under
    // box), about a pixel per finest period (the sum below the cutoff) and
    // long and thin (most sidebands past the cutoff).
    TestRng rng(31);
    double worst = 0;
    for (AAMode mode : { AAMode::Box, AAMode::Fade, AAMode::Truncate })
        for (bool three_d : { false, true })
            for (double len : { 1e-4, 3e-3, 0.03, 0.3 }) {
                GardnerTexture tex = make(sideband_params(rng, mode, 1));
                for (int j = 0; j < 25; ++j) {
                    glm::dvec3 P(rng.uniform(-50, 50), rng.uniform(-50, 50),
                                 three_d ? rng.uniform(-50, 50) : 0.0);
                    glm::dvec3 a
                        = len
                          * glm::dvec3(rng.uniform(-1, 1), rng.uniform(-1, 1),
                                       three_d ? rng.uniform(-1, 1) : 0.0);
                    glm::dvec3 b
                        = (j % 2 ? 10 * len : len)
                          * glm::dvec3(rng.uniform(-1, 1), rng.uniform(-1, 1),
                                       three_d ? rng.uniform(-1, 1) : 0.0);
                    Footprint fp = footprint_from_derivatives(a, b);
                    double s2    = 0;
                    double T     = three_d ? tex.eval3d(P, fp, &s2)
                                           : tex.eval2d(P.x, P.y, fp, &s2);
                    Reference r  = reference(tex, P, fp, three_d);
                    CAPTURE(aa_mode_name(mode), three_d, len, j);
                    CHECK(std::fabs(T - double(r.T)) <= 2e-4);
                    CHECK(std::fabs(s2 - double(r.sigma2)) <= 2e-4);
                    worst = std::max(worst, std::fabs(T - double(r.T)));
                }
            }
    INFO("largest |dT| " << worst);
    CHECK(worst <= 2e-4);
}



TEST_CASE("Sidebands: the plane view's bulk path matches the exact sum and "
          "the per-sample path",
          "[sidebands]")
{
    // model.md §5.6 (SPEC 5.7): the bulk path's separable sums against the
    // long-double reference (2e-4) and eval2d() (1e-5), T and TR, every
    // mode and ramp, footprints from far below to above a base period.
    TestRng rng(44);
    for (AAMode mode :
         { AAMode::Box, AAMode::Fade, AAMode::Truncate, AAMode::None })
        for (AARamp ramp : { AARamp::Expect, AARamp::Widen, AARamp::None })
            for (int k = 0; k < 3; ++k) {
                GardnerTexture tex = make(sideband_params(rng, mode, k));
                const int W = 37, H = 11;
                const double span = std::exp(rng.uniform(-1, 4));
                const Window win { rng.uniform(-9, 9), rng.uniform(-9, 9),
                                   rng.uniform(-9, 9) + span,
                                   rng.uniform(-9, 9) + span * 0.4 };
                PlaneView view(tex, 0.3, 0.25, W, H, win, 12, ramp);
                std::vector<float> T(W * H), TR(W * H);
                view.render(0, W, 0, H, T.data(), TR.data(), 1, W);
                for (int j = 0; j < H; ++j)
                    for (int i = 0; i < W; i += 3) {
                        glm::dvec3 P(view.x_center(i), view.y_center(j), 0.0);
                        CAPTURE(aa_mode_name(mode), aa_ramp_name(ramp), k, i, j,
                                span);
                        CHECK(std::fabs(
                                  T[j * W + i]
                                  - double(
                                      reference(tex, P, view.footprint(), false)
                                          .T))
                              <= 2e-4);
                        CHECK(std::fabs(T[j * W + i] - view.plain_T(i, j))
                              <= 1e-5);
                        CHECK(std::fabs(TR[j * W + i] - view.plain_TR(i, j))
                              <= 1e-5);
                    }
            }
}



TEST_CASE("Ramp expectation: matches a numerical integral of the ramp",
          "[sidebands]")
{
    // model.md §5.5: E[1 - clamp((X - τ)/D, 0, 1)], X ~ N(T, s²), by the
    // midpoint rule over ±12 s.
    auto integral = [](double T, double thr, double D, double s2) {
        const double s = std::sqrt(s2);
        const int n    = 200000;
        double sum = 0, wsum = 0;
        for (int k = 0; k < n; ++k) {
            double z = -12 + 24 * (k + 0.5) / n;
            double w = std::exp(-0.5 * z * z);
            double X = T + s * z;
            sum += w * (1 - std::clamp((X - thr) / D, 0.0, 1.0));
            wsum += w;
        }
        return sum / wsum;
    };
    const double cases[][4] = { { 0.3, 0.25, 0.25, 0.01 },
                                { 0.1, 0.25, 0.25, 0.0004 },
                                { 0.9, 0.25, 0.25, 0.04 },
                                { 0.4, 0.3, 0.05, 0.002 },
                                { 0.37, 0.35, 0.25, 1e-8 } };
    for (auto& c : cases) {
        CAPTURE(c[0], c[1], c[2], c[3]);
        CHECK(std::fabs(ramp_expectation(c[0], c[1], c[2], c[3])
                        - integral(c[0], c[1], c[2], c[3]))
              <= 1e-7);
    }
    // s = 0 is eq. 9 exactly.
    CHECK(ramp_expectation(0.3, 0.25, 0.25, 0)
          == translucency_plane(0.3, 0.25, 0.25));
    CHECK(ramp_variance(0.01, 0.25, 0.45, 0.3, -0.4)
          == Approx(0.01 + 0.04 * 0.25 / 12).epsilon(1e-12));
}
