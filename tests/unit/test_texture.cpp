// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The texture function (model.md §3-4, eq. 3-7) against a reference evaluator
// written here straight from the model, in long double with std::sin.

#include "gardner/texture.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

using namespace gardner;
using gardner_test::make;
using gardner_test::TestRng;

namespace {

using LD        = long double;
const LD kRefPi = 3.141592653589793238462643383279502884L;


/// The SplitMix64 finaliser, written out independently of util/hash.h.
uint64_t
ref_finalise(uint64_t z)
{
    z ^= z >> 30;
    z *= 0xbf58476d1ce4e5b9ull;
    z ^= z >> 27;
    z *= 0x94d049bb133111ebull;
    z ^= z >> 31;
    return z;
}

/// The documented phase hash (util/hash.h): finalise seed + golden, xor in
/// 4·term + slot (term 1-based; slot 0 φx, 1 φy, 2 ψx, 3 ψy), finalise again
/// after adding the golden-ratio increment; the top 53 bits are the fraction
/// of a cycle.
double
ref_phase_cycles(uint64_t seed, int term, int slot)
{
    const uint64_t golden = 0x9e3779b97f4a7c15ull;
    uint64_t h            = ref_finalise(seed + golden);
    h ^= uint64_t(4 * term + slot);
    h = ref_finalise(h + golden);
    return double(h >> 11) / 9007199254740992.0;
}

/// model.md §5.3, in long double.
LD
ref_weight(AAMode mode, LD q, LD rho)
{
    switch (mode) {
    case AAMode::None: return 1;
    case AAMode::Truncate: return rho <= q * kRefPi ? 1 : 0;
    case AAMode::Fade: {
        LD e0 = q * kRefPi, e1 = 2 * q * kRefPi;  // revision 2
        LD t = (rho - e0) / (e1 - e0);
        t    = t < 0 ? 0 : (t > 1 ? 1 : t);
        return 1 - t * t * (3 - 2 * t);
    }
    case AAMode::Box:
        if (rho >= 2 * kRefPi * q)
            return 0;
        return rho == 0 ? 1 : std::sin(rho / 2) / (rho / 2);
    }
    return 1;
}

/// model.md §5.1 and §5.3: the weight of sin(k·p + c) over the footprint
/// spanned by fp.a and fp.b, from (ω_u, ω_v) = (k·a, k·b); box is
/// sinc(ω_u/2)·sinc(ω_v/2) while ρ = max|ω| < 2πq.
LD
ref_weight(AAMode mode, LD q, LD kx, LD ky, LD kz, const Footprint& fp)
{
    LD wu  = kx * LD(fp.a.x) + ky * LD(fp.a.y) + kz * LD(fp.a.z);
    LD wv  = kx * LD(fp.b.x) + ky * LD(fp.b.y) + kz * LD(fp.b.z);
    LD rho = std::max(std::fabs(wu), std::fabs(wv));
    if (mode != AAMode::Box)
        return ref_weight(mode, q, rho);
    if (rho >= 2 * kRefPi * q)
        return 0;
    auto sinc = [](LD v) { return v == 0 ? LD(1) : std::sin(v) / v; };
    return sinc(wu / 2) * sinc(wv / 2);
}

/// Term i (1-based) of eq. 4-5 and its seeded phases (model.md §3), radians.
struct RefTerm {
    LD FX, FY, C, phx, phy, psx, psy;
};

RefTerm
ref_term(const TextureParams& p, int i)
{
    const LD scale = std::pow(LD(p.lacunarity), LD(i - 1));
    RefTerm t;
    t.FX  = 2 * kRefPi * LD(p.fx) * scale;
    t.FY  = 2 * kRefPi * LD(p.fy) * scale;
    t.C   = LD(p.c1) * std::pow(LD(p.gain), LD(i - 1));
    t.phx = t.phy = t.psx = t.psy = 0;
    if (p.seed != 0) {
        t.phx = 2 * kRefPi * ref_phase_cycles(p.seed, i, 0);
        t.phy = 2 * kRefPi * ref_phase_cycles(p.seed, i, 1);
        t.psx = 2 * kRefPi * ref_phase_cycles(p.seed, i, 2);
        t.psy = 2 * kRefPi * ref_phase_cycles(p.seed, i, 3);
    }
    return t;
}

/// The number of terms (n, and nK for K) and texture space (model.md §3-4).
struct RefSpace {
    int n, nK;
    LD x, y, z;
};

RefSpace
ref_space(const TextureParams& p, double X, double Y, double Z)
{
    const bool is_auto = p.terms == 0;
    return { is_auto ? 24 : p.terms, is_auto ? 16 : p.terms,
             LD(X) - LD(p.offset.x) - LD(p.wind.x) * LD(p.time),
             LD(Y) - LD(p.offset.y) - LD(p.wind.y) * LD(p.time),
             LD(Z) - LD(p.offset.z) - LD(p.wind.z) * LD(p.time) };
}

struct RefResult {
    LD T;          ///< clamped, eq. 3
    LD unclamped;  ///< K·(Sx+T0)·(Sy+T0)
    LD K, T0;
    int nx, ny;  ///< terms up to the first zero weight
};

/// model.md eq. 3-7 with the weights of §5, for world point (X, Y, Z).
RefResult
ref_eval(const TextureParams& p, double X, double Y, double Z, bool three_d,
         const Footprint& fp)
{
    const RefSpace sp = ref_space(p, X, Y, Z);
    const int n = sp.n, nK = sp.nK;
    const LD x = sp.x, y = sp.y, z = sp.z;
    const LD phase = p.phase, zphase = p.zphase;

    LD sumC = 0;
    for (int i = 1; i <= nK; ++i)
        sumC += LD(p.c1) * std::pow(LD(p.gain), LD(i - 1));
    RefResult r;
    r.T0 = p.t0 ? LD(*p.t0) : sumC;
    r.K  = 1 / ((sumC + r.T0) * (sumC + r.T0));
    r.nx = r.ny = n;

    LD Sx = 0, Sy = 0;
    bool x_done = false, y_done = false;
    for (int i = 1; i <= n; ++i) {
        const RefTerm rt = ref_term(p, i);
        const LD FX = rt.FX, FY = rt.FY, C = rt.C;
        const LD phx = rt.phx, phy = rt.phy, psx = rt.psx, psy = rt.psy;
        // model.md §5.2
        LD rho_x = FX * fp.dx + phase * (FY / 2) * fp.dy;
        LD rho_y = FY * fp.dy + phase * (FX / 2) * fp.dx;
        if (three_d) {
            rho_x += zphase * (FX / 2) * fp.dz;
            rho_y += zphase * (FX / 2) * fp.dz;
        }
        LD wx = x_done ? 0 : ref_weight(p.aa, p.aa_cutoff, rho_x);
        LD wy = y_done ? 0 : ref_weight(p.aa, p.aa_cutoff, rho_y);
        if (!x_done && wx == 0) {
            x_done = true;
            r.nx   = i - 1;
        }
        if (!y_done && wy == 0) {
            y_done = true;
            r.ny   = i - 1;
        }
        // eq. 6 and 7
        LD PX = phase * std::sin(FY * y / 2 + phy);
        LD PY = phase * std::sin(FX * x / 2 + phx);
        if (three_d) {
            PX += zphase * std::sin(FX * z / 2);
            PY += zphase * std::sin(FX * z / 2);
        }
        Sx += wx * C * std::sin(FX * x + PX + psx);
        Sy += wy * C * std::sin(FY * y + PY + psy);
    }
    r.unclamped = r.K * (Sx + r.T0) * (Sy + r.T0);
    r.T         = r.unclamped < 0 ? 0 : (r.unclamped > 1 ? 1 : r.unclamped);
    return r;
}


/// J₀(x) = Σ_k (-1)^k (x/2)^(2k) / (k!)², in long double.
LD
ref_J0(LD x)
{
    LD term = 1, sum = 1, q = x * x / 4;
    for (int k = 1; k < 60; ++k) {
        term *= -q / (LD(k) * LD(k));
        sum += term;
    }
    return sum;
}

/// aa_phase=filter (model.md §5.2, texture.h, FilterWeights), written out
/// from its documentation: each term's carrier weighted by its own
/// frequency, each modulation's sidebands by the modulation's, the carrier J₀(β)·sin a
/// kept for the rest; a series stops at its first zero carrier weight.
LD
ref_eval_filtered(const TextureParams& p, double X, double Y, double Z,
                  bool three_d, const Footprint& fp)
{
    const RefSpace sp = ref_space(p, X, Y, Z);
    const int n = sp.n, nK = sp.nK;
    const LD x = sp.x, y = sp.y, z = sp.z;
    const LD phase = p.phase, zphase = three_d ? LD(p.zphase) : LD(0);
    const LD J = ref_J0(phase), Jz = ref_J0(zphase);
    LD sumC = 0;
    for (int i = 1; i <= nK; ++i)
        sumC += LD(p.c1) * std::pow(LD(p.gain), LD(i - 1));
    const LD T0 = p.t0 ? LD(*p.t0) : sumC;
    const LD K  = 1 / ((sumC + T0) * (sumC + T0));
    // One term: carrier a, modulations m1 (weight g1, carrier J1) and m2.
    auto term = [](LD a, LD m1, LD g1, LD J1, LD m2, LD g2, LD J2) {
        return g1 * g2 * std::sin(a + m1 + m2)
               + (1 - g1) * g2 * J1 * std::sin(a + m2)
               + g1 * (1 - g2) * J2 * std::sin(a + m1)
               + (1 - g1) * (1 - g2) * J1 * J2 * std::sin(a);
    };
    LD Sx = 0, Sy = 0;
    bool x_on = true, y_on = true;
    for (int i = 1; i <= n; ++i) {
        const RefTerm rt = ref_term(p, i);
        const LD FX = rt.FX, FY = rt.FY, C = rt.C;
        const LD phx = rt.phx, phy = rt.phy, psx = rt.psx, psy = rt.psy;
        // model.md §5.2: each frequency's own weight over the footprint.
        const AAMode m = p.aa;
        const LD q     = p.aa_cutoff;
        LD wcx         = ref_weight(m, q, FX, 0, 0, fp);      // carrier along x
        LD wcy         = ref_weight(m, q, 0, FY, 0, fp);      // carrier along y
        LD gx          = ref_weight(m, q, 0, FY / 2, 0, fp);  // PX_i along y
        LD gy          = ref_weight(m, q, FX / 2, 0, 0, fp);  // PY_i along x
        LD gz = three_d ? ref_weight(m, q, 0, 0, FX / 2, fp) : 1;  // eq. 7
        x_on  = x_on && wcx != 0;
        y_on  = y_on && wcy != 0;
        LD mz = zphase * std::sin(FX * z / 2);  // eq. 7
        if (x_on)
            Sx += wcx * C
                  * term(FX * x + psx, phase * std::sin(FY * y / 2 + phy), gx,
                         J, mz, gz, Jz);
        if (y_on)
            Sy += wcy * C
                  * term(FY * y + psy, phase * std::sin(FX * x / 2 + phx), gy,
                         J, mz, gz, Jz);
    }
    LD T = K * (Sx + T0) * (Sy + T0);
    return T < 0 ? 0 : (T > 1 ? 1 : T);
}

TextureParams
aa_none(TextureParams p)
{
    p.aa = AAMode::None;
    return p;
}

/// The largest |eval - reference| over `count` random points in the box
/// [-extent, extent]³.
double
max_error(const TextureParams& p, bool three_d, const Footprint& fp,
          double extent, int count, uint64_t rng_seed = 1)
{
    // aa_phase=sidebands (the default) has its reference in
    // test_sidebands.cpp; with aa=none every aa_phase is the closed form.
    REQUIRE((p.aa_phase != AAPhase::Sidebands || p.aa == AAMode::None));
    GardnerTexture tex = make(p);
    TestRng rng(rng_seed);
    double worst = 0;
    for (int k = 0; k < count; ++k) {
        double X   = rng.uniform(-extent, extent);
        double Y   = rng.uniform(-extent, extent);
        double Z   = rng.uniform(-extent, extent);
        double got = three_d ? tex.eval3d({ X, Y, Z }, fp)
                             : tex.eval2d(X, Y, fp);
        // model.md §5.2: revision 2's filtered series or Carson's.
        double want = p.aa_phase == AAPhase::Filter
                          ? double(ref_eval_filtered(p, X, Y, Z, three_d, fp))
                          : double(ref_eval(p, X, Y, Z, three_d, fp).T);
        worst       = std::max(worst, std::fabs(got - want));
    }
    return worst;
}

/// The parameter sets the reference comparisons run over.
std::vector<TextureParams>
reference_sets()
{
    std::vector<TextureParams> sets;
    TextureParams p;  // defaults: terms 6, lacunarity 2, t0 auto
    sets.push_back(p);
    p.terms = 1;
    sets.push_back(p);
    p.terms = 16;
    sets.push_back(p);
    p            = TextureParams();
    p.lacunarity = 2.5;
    p.terms      = 8;
    p.fx         = 0.7;
    p.fy         = 1.3;
    p.c1         = 0.5;
    p.gain       = 0.5;
    p.t0         = 1.5;  // explicit
    sets.push_back(p);
    p       = TextureParams();
    p.phase = 0;
    sets.push_back(p);
    p            = TextureParams();
    p.t0         = 0.0;  // the product goes negative and is clamped to 0
    p.terms      = 16;
    p.lacunarity = 2.5;
    sets.push_back(p);
    for (auto& s : sets)
        s.aa = AAMode::None;
    return sets;
}

}  // namespace



TEST_CASE("Texture: eval2d matches the model formulas, seed 0", "[texture]")
{
    int index = 0;
    for (const TextureParams& p : reference_sets()) {
        CAPTURE(index++, p.terms, p.lacunarity, p.phase, p.t0.value_or(-1));
        CHECK(max_error(p, false, Footprint {}, 10, 300) <= 1e-6);
    }
}



TEST_CASE("Texture: eval3d matches the model formulas incl. eq. 7", "[texture]")
{
    int index = 0;
    for (TextureParams p : reference_sets()) {
        CAPTURE(index++);
        CHECK(max_error(p, true, Footprint {}, 10, 200) <= 1e-6);
        p.zphase = 0.7;
        CHECK(max_error(p, true, Footprint {}, 10, 200) <= 1e-6);
    }
}



TEST_CASE("Texture: eval3d with zphase 0 equals eval2d", "[texture]")
{
    TextureParams p    = aa_none(TextureParams());
    p.zphase           = 0;
    GardnerTexture tex = make(p);
    TestRng rng(7);
    for (int k = 0; k < 100; ++k) {
        double X = rng.uniform(-5, 5), Y = rng.uniform(-5, 5);
        double Z = rng.uniform(-5, 5);
        CHECK(tex.eval3d({ X, Y, Z }, Footprint {})
              == Approx(tex.eval2d(X, Y, Footprint {})).margin(1e-12));
    }
}



TEST_CASE("Texture: seeded phases match the documented hash", "[texture]")
{
    for (uint64_t seed : { uint64_t(1), uint64_t(3), uint64_t(12345),
                           ~uint64_t(0), uint64_t(1) << 63 }) {
        CAPTURE(seed);
        TextureParams p;
        p.seed             = seed;
        p.terms            = 16;
        GardnerTexture tex = make(p);
        REQUIRE(tex.terms().size() == 16);
        for (int i = 1; i <= 16; ++i) {
            const auto& t = tex.terms()[i - 1];
            CAPTURE(i);
            CHECK(t.phix == ref_phase_cycles(seed, i, 0));
            CHECK(t.phiy == ref_phase_cycles(seed, i, 1));
            for (double ph : { t.phix, t.phiy }) {
                CHECK(ph >= 0.0);
                CHECK(ph < 1.0);
            }
            // ψ is stored with evolve·time folded in and reduced to
            // [-1/2, 1/2] cycles (texture.cpp): the drawn phase, mod 1.
            for (int slot : { 2, 3 }) {
                double drawn = ref_phase_cycles(seed, i, slot);
                double psi   = slot == 2 ? t.psix : t.psiy;
                CAPTURE(slot, drawn, psi);
                CHECK(drawn >= 0.0);
                CHECK(drawn < 1.0);
                CHECK((psi == drawn || psi == drawn - 1.0));
                CHECK(std::fabs(psi) <= 0.5);
            }
        }
    }
}



TEST_CASE("Texture: the test's SplitMix64 finaliser is SplitMix64's",
          "[texture]")
{
    // First output of SplitMix64 seeded with 0 (Vigna's splitmix64.c).
    CHECK(ref_finalise(0x9e3779b97f4a7c15ull) == 0xe220a8397b1dcdafull);
}



TEST_CASE("Texture: seed 0 has every phase 0", "[texture]")
{
    TextureParams p;
    p.terms            = 16;
    GardnerTexture tex = make(p);
    for (const auto& t : tex.terms()) {
        CHECK(t.phix == 0.0);
        CHECK(t.phiy == 0.0);
        CHECK(t.psix == 0.0);
        CHECK(t.psiy == 0.0);
    }
}



TEST_CASE("Texture: seeded eval matches the model formulas", "[texture]")
{
    for (uint64_t seed : { uint64_t(1), uint64_t(987654321), ~uint64_t(0) }) {
        CAPTURE(seed);
        for (TextureParams p : reference_sets()) {
            p.seed = seed;
            CHECK(max_error(p, false, Footprint {}, 10, 100, seed) <= 1e-6);
            CHECK(max_error(p, true, Footprint {}, 10, 100, seed) <= 1e-6);
        }
    }
}



TEST_CASE("Texture: same seed identical, different seeds differ", "[texture]")
{
    TextureParams p;
    p.seed               = 42;
    GardnerTexture a     = make(p);
    GardnerTexture b     = make(p);
    p.seed               = 43;
    GardnerTexture other = make(p);
    p.seed               = 0;
    GardnerTexture zero  = make(p);
    TestRng rng(3);
    int differ = 0, differ0 = 0;
    const int count = 200;
    for (int k = 0; k < count; ++k) {
        double X = rng.uniform(-4, 4), Y = rng.uniform(-4, 4);
        Footprint fp { 0.003, 0.002, 0 };
        double ta = a.eval2d(X, Y, fp), tb = b.eval2d(X, Y, fp);
        CHECK(std::memcmp(&ta, &tb, sizeof ta) == 0);
        differ += std::fabs(ta - other.eval2d(X, Y, fp)) > 1e-3;
        differ0 += std::fabs(ta - zero.eval2d(X, Y, fp)) > 1e-3;
    }
    CHECK(differ > count * 9 / 10);
    CHECK(differ0 > count * 9 / 10);
    CHECK(a.terms()[0].phix != other.terms()[0].phix);
}



TEST_CASE("Texture: 1e-4 accuracy at coordinates to 1e5, no footprint",
          "[texture]")
{
    TextureParams p = aa_none(TextureParams());  // default frequencies
    CHECK(max_error(p, false, Footprint {}, 1e5, 300) <= 1e-4);
    CHECK(max_error(p, true, Footprint {}, 1e5, 200) <= 1e-4);
    p.terms = 16;
    CHECK(max_error(p, false, Footprint {}, 1e5, 300) <= 1e-4);
    p.seed = 77;
    CHECK(max_error(p, false, Footprint {}, 1e5, 300) <= 1e-4);
    p.terms = 0;  // auto: 24 terms
    CHECK(max_error(p, false, Footprint {}, 1e5, 300) <= 1e-4);
}



TEST_CASE("Texture: 1e-4 accuracy at coordinates to 1e5, with a footprint",
          "[texture]")
{
    for (AAPhase ph : { AAPhase::Filter, AAPhase::Carson }) {
        TextureParams p;  // aa box
        p.aa_phase = ph;
        Footprint fp { 1e-3, 2e-3, 0 };
        CHECK(max_error(p, false, fp, 1e5, 300) <= 1e-4);
        p.terms = 16;
        CHECK(max_error(p, false, fp, 1e5, 300) <= 1e-4);
        p.terms = 0;
        CHECK(max_error(p, false, fp, 1e5, 300) <= 1e-4);
        fp = Footprint { 1e-3, 2e-3, 1e-3 };
        CHECK(max_error(p, true, fp, 1e5, 200) <= 1e-4);
        p.aa = AAMode::Fade;
        CHECK(max_error(p, false, fp, 1e5, 300) <= 1e-4);
    }
}



TEST_CASE("Texture: large offset equals large coordinates", "[texture]")
{
    TextureParams p = aa_none(TextureParams());
    p.terms         = 16;
    p.offset        = { 1e5, -1e5, 0 };
    CHECK(max_error(p, false, Footprint {}, 2, 300) <= 1e-4);
}



TEST_CASE("Texture: K is 1/(sum C + T0)^2", "[texture]")
{
    for (const TextureParams& p : reference_sets()) {
        GardnerTexture tex = make(p);
        RefResult r        = ref_eval(p, 0, 0, 0, false, Footprint {});
        CAPTURE(p.terms, p.gain, p.c1);
        CHECK(tex.K() == Approx(double(r.K)).epsilon(1e-13));
        CHECK(tex.T0() == Approx(double(r.T0)).epsilon(1e-13));
    }
}



TEST_CASE("Texture: with t0 auto, T <= 1 and the unclamped product <= 1",
          "[texture]")
{
    for (int terms : { 1, 2, 6, 16 }) {
        for (double gain : { 0.3, 0.707, 0.95 }) {
            TextureParams p    = aa_none(TextureParams());
            p.terms            = terms;
            p.gain             = gain;
            p.seed             = uint64_t(terms * 100 + int(gain * 10));
            GardnerTexture tex = make(p);
            // The bound of eq. 3: |Sx|, |Sy| <= ΣC = T0, so
            // (Sx+T0)(Sy+T0) <= (2ΣC)² = 1/K.
            double sumC = 0;
            for (const auto& t : tex.terms())
                sumC += t.C;
            CHECK(tex.T0() == Approx(sumC).epsilon(1e-14));
            CHECK(tex.K() == Approx(1 / (4 * sumC * sumC)).epsilon(1e-14));
            TestRng rng(uint64_t(terms) * 31 + 5);
            double max_T = 0, max_product = -1;
            for (int k = 0; k < 400; ++k) {
                double X = rng.uniform(-20, 20), Y = rng.uniform(-20, 20);
                double T    = tex.eval2d(X, Y, Footprint {});
                max_T       = std::max(max_T, T);
                RefResult r = ref_eval(p, X, Y, 0, false, Footprint {});
                max_product = std::max(max_product, double(r.unclamped));
                CHECK(T >= 0.0);
            }
            CAPTURE(terms, gain);
            CHECK(max_T <= 1.0);
            CHECK(max_product <= 1.0);
        }
    }
}



TEST_CASE("Texture: offset, wind and time translate texture space", "[texture]")
{
    TextureParams base  = aa_none(TextureParams());
    base.seed           = 5;
    base.terms          = 8;
    TextureParams moved = base;
    moved.offset        = { 0.37, -1.25, 2.5 };
    moved.wind          = { 3.0, 0.5, -0.25 };
    moved.time          = 1.75;
    GardnerTexture a = make(base), b = make(moved);
    const glm::dvec3 shift = moved.offset + moved.wind * moved.time;
    TestRng rng(11);
    Footprint fp { 0.01, 0.004, 0.002 };
    double worst2 = 0, worst3 = 0;
    for (int k = 0; k < 200; ++k) {
        glm::dvec3 P(rng.uniform(-5, 5), rng.uniform(-5, 5),
                     rng.uniform(-5, 5));
        glm::dvec3 Q = P + shift;
        worst2       = std::max(worst2, std::fabs(b.eval2d(Q.x, Q.y, fp)
                                                  - a.eval2d(P.x, P.y, fp)));
        worst3 = std::max(worst3, std::fabs(b.eval3d(Q, fp) - a.eval3d(P, fp)));
    }
    CHECK(worst2 <= 1e-9);
    CHECK(worst3 <= 1e-9);
    // and the texture itself did move
    CHECK(std::fabs(b.eval2d(0.3, 0.4, fp) - a.eval2d(0.3, 0.4, fp)) > 1e-4);
}



TEST_CASE("Texture: evolve with time 0 changes nothing", "[texture]")
{
    TextureParams p  = aa_none(TextureParams());
    p.seed           = 9;
    TextureParams q  = p;
    q.evolve         = 2.5;
    GardnerTexture a = make(p), b = make(q);
    TestRng rng(13);
    for (int k = 0; k < 100; ++k) {
        double X = rng.uniform(-5, 5), Y = rng.uniform(-5, 5);
        double ta = a.eval2d(X, Y, Footprint {});
        double tb = b.eval2d(X, Y, Footprint {});
        CHECK(std::memcmp(&ta, &tb, sizeof ta) == 0);
    }
}



namespace {

/// Mean and second moment of T over one full period [0,2)² of a texture
/// with fx = fy = 1 and lacunarity 2 (every term's x and y period divides
/// 2): both are invariant under any translation of texture space.
std::pair<double, double>
period_moments(const GardnerTexture& tex)
{
    const int n = 256;
    double m1 = 0, m2 = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            double T = tex.eval2d(2.0 * (i + 0.5) / n, 2.0 * (j + 0.5) / n,
                                  Footprint {});
            m1 += T;
            m2 += T * T;
        }
    return { m1 / (n * n), m2 / (n * n) };
}

}  // namespace



TEST_CASE("Texture: evolve changes the shape, not just the position",
          "[texture]")
{
    TextureParams p      = aa_none(TextureParams());
    p.terms              = 4;
    GardnerTexture still = make(p);

    // Control: a pure translation keeps the moments over a period.
    TextureParams shifted = p;
    shifted.offset        = { 0.3, 0.7, 0 };
    shifted.wind          = { 0.1, 0, 0 };
    shifted.time          = 1.3;
    auto m_still          = period_moments(still);
    auto m_shifted        = period_moments(make(shifted));
    CHECK(m_shifted.first == Approx(m_still.first).margin(1e-6));
    CHECK(m_shifted.second == Approx(m_still.second).margin(1e-6));

    TextureParams evolving = p;
    evolving.evolve        = 1.0;
    evolving.time          = 0.8;
    GardnerTexture evolved = make(evolving);
    // It changed ...
    double diff = 0;
    TestRng rng(17);
    for (int k = 0; k < 100; ++k) {
        double X = rng.uniform(0, 2), Y = rng.uniform(0, 2);
        diff = std::max(diff, std::fabs(evolved.eval2d(X, Y, Footprint {})
                                        - still.eval2d(X, Y, Footprint {})));
    }
    CHECK(diff > 1e-2);
    // ... and not by a translation: the translation-invariant moments moved.
    auto m_evolved = period_moments(evolved);
    CAPTURE(m_still.first, m_still.second, m_evolved.first, m_evolved.second);
    CHECK(std::fabs(m_evolved.second - m_still.second)
              + std::fabs(m_evolved.first - m_still.first)
          > 1e-4);
}



TEST_CASE("Texture: terms=auto with aa none uses 24 terms, K 16", "[texture]")
{
    TextureParams p    = aa_none(TextureParams());
    p.terms            = 0;
    p.seed             = 21;
    GardnerTexture tex = make(p);
    REQUIRE(tex.terms().size() == 24);
    double sum16 = 0;
    for (int i = 0; i < 16; ++i)
        sum16 += std::pow(0.707, i);
    CHECK(tex.T0() == Approx(sum16).epsilon(1e-13));
    CHECK(tex.K() == Approx(1 / (4 * sum16 * sum16)).epsilon(1e-13));
    double w[24], v[24];
    int nx = -1, ny = -1;
    tex.weights(Footprint { 0.01, 0.01, 0 }, false, w, &nx, v, &ny);
    CHECK(nx == 24);
    CHECK(ny == 24);
    CHECK(max_error(p, false, Footprint {}, 3, 200) <= 1e-6);
    // The 24th term is really there: the 16-term texture differs.
    TextureParams p16  = p;
    p16.terms          = 16;
    GardnerTexture t16 = make(p16);
    double diff        = 0;
    TestRng rng(23);
    for (int k = 0; k < 200; ++k) {
        double X = rng.uniform(-3, 3), Y = rng.uniform(-3, 3);
        diff = std::max(diff, std::fabs(tex.eval2d(X, Y, Footprint {})
                                        - t16.eval2d(X, Y, Footprint {})));
    }
    CHECK(diff > 1e-5);
}



TEST_CASE("Texture: terms=auto stops where the footprint truncates it",
          "[texture]")
{
    TextureParams p;  // aa box
    p.terms    = 0;
    p.aa_phase = AAPhase::Carson;  // weights() is Carson's
    for (double d : { 1.0 / 64, 1.0 / 512, 1.0 / 4096, 1e-9 }) {
        CAPTURE(d);
        Footprint fp { d, 0.5 * d, 0 };
        GardnerTexture tex = make(p);
        double wx[24], wy[24];
        int nx = -1, ny = -1;
        tex.weights(fp, false, wx, &nx, wy, &ny);
        RefResult r = ref_eval(p, 0, 0, 0, false, fp);
        CHECK(nx == r.nx);
        CHECK(ny == r.ny);
        if (d > 1e-6) {
            CHECK(nx < 24);
        } else {
            CHECK(nx == 24);  // the model's cap
        }
        CHECK(max_error(p, false, fp, 3, 100) <= 1e-6);
    }
}



TEST_CASE("Texture: per-term constants follow eq. 4 and 5", "[texture]")
{
    TextureParams p;
    p.terms            = 16;
    p.fx               = 0.3;
    p.fy               = 1.7;
    p.lacunarity       = 2.5;
    p.c1               = 0.8;
    p.gain             = 0.6;
    GardnerTexture tex = make(p);
    REQUIRE(tex.terms().size() == 16);
    for (int i = 1; i <= 16; ++i) {
        const auto& t = tex.terms()[i - 1];
        CAPTURE(i);
        CHECK(t.fx == Approx(0.3 * std::pow(2.5, i - 1)).epsilon(1e-14));
        CHECK(t.fy == Approx(1.7 * std::pow(2.5, i - 1)).epsilon(1e-14));
        CHECK(t.C == Approx(0.8 * std::pow(0.6, i - 1)).epsilon(1e-14));
    }
}



TEST_CASE("Texture: Create refuses invalid parameters and names them",
          "[texture]")
{
    TextureParams p;
    p.gain = 1.5;
    std::string err;
    CHECK_FALSE(gardner_test::take(GardnerTexture::Create(p), &err));
    CHECK_THAT(err, Catch::Matchers::Contains("gain"));
    p       = TextureParams();
    p.terms = 17;
    err.clear();
    CHECK_FALSE(gardner_test::take(GardnerTexture::Create(p), &err));
    CHECK_THAT(err, Catch::Matchers::Contains("terms"));
    p    = TextureParams();
    p.fx = std::nan("");
    err.clear();
    CHECK_FALSE(gardner_test::take(GardnerTexture::Create(p), &err));
    CHECK_THAT(err, Catch::Matchers::Contains("fx"));
}



TEST_CASE("Texture: eval with a footprint is the model-weighted series",
          "[texture]")
{
    const Footprint fps[] = { { 0.004, 0.004, 0.0 },
                              { 0.02, 0.003, 0.01 },
                              { 0.001, 0.03, 0.002 } };
    for (AAPhase ph : { AAPhase::Filter, AAPhase::Carson })
        for (AAMode mode :
             { AAMode::Truncate, AAMode::Fade, AAMode::Box, AAMode::None })
            for (double q : { 1.0, 0.5 })
                for (const Footprint& fp : fps) {
                    TextureParams p;
                    p.aa        = mode;
                    p.aa_cutoff = q;
                    p.aa_phase  = ph;
                    p.terms     = 16;
                    p.seed      = 8;
                    CAPTURE(aa_mode_name(mode), aa_phase_name(ph), q, fp.dx,
                            fp.dy, fp.dz);
                    CHECK(max_error(p, false, fp, 10, 60) <= 1e-6);
                    CHECK(max_error(p, true, fp, 10, 60) <= 1e-6);
                }
}



TEST_CASE("Texture: aa_phase=filter keeps J0 of each modulated carrier",
          "[texture]")
{
    for (double beta : { 0.0, 0.5, 1.5707963267948966, 3.141592653589793 }) {
        TextureParams p;
        p.phase            = beta;
        p.zphase           = beta * 0.7;
        GardnerTexture tex = make(p);
        CHECK(tex.J0() == Approx(double(ref_J0(beta))).margin(1e-15));
        CHECK(tex.J0z() == Approx(double(ref_J0(beta * 0.7))).margin(1e-15));
    }
    // J₀(π/2) = 0.472, J₀(π) = -0.304 (Abramowitz and Stegun, table 9.1).
    CHECK(double(ref_J0(1.5707963267948966L)) == Approx(0.47200).margin(1e-5));
    CHECK(double(ref_J0(kRefPi)) == Approx(-0.30424).margin(1e-5));
}

TEST_CASE("Texture: aa_phase=filter matches the filtered series", "[texture]")
{
    TestRng rng(11);
    for (AAMode mode : { AAMode::Truncate, AAMode::Fade, AAMode::Box })
        for (bool three_d : { false, true })
            for (int k = 0; k < 300; ++k) {
                TextureParams p;
                p.aa        = mode;
                p.aa_phase  = AAPhase::Filter;
                p.terms     = k % 3 == 0 ? 0 : 8;
                p.seed      = 1 + k;
                p.phase     = rng.uniform(0, 3);
                p.zphase    = rng.uniform(0, 3.5);
                p.aa_cutoff = rng.uniform(0.5, 2);
                Footprint fp { std::exp(rng.uniform(-7, 0)),
                               std::exp(rng.uniform(-7, 0)),
                               three_d ? std::exp(rng.uniform(-7, 0)) : 0 };
                if (k % 2) {
                    // A parallelogram footprint turned against the axes
                    // (model.md §5.1): a and b of random directions.
                    auto step = [&] {
                        double len = std::exp(rng.uniform(-7, 0));
                        glm::dvec3 v(rng.uniform(-1, 1), rng.uniform(-1, 1),
                                     three_d ? rng.uniform(-1, 1) : 0.0);
                        return len * v;
                    };
                    glm::dvec3 a = step(), b = step();
                    fp = footprint_from_derivatives(a, b);
                }
                double X = rng.uniform(-50, 50), Y = rng.uniform(-50, 50);
                double Z           = rng.uniform(-50, 50);
                GardnerTexture tex = make(p);
                double got         = three_d ? tex.eval3d({ X, Y, Z }, fp)
                                             : tex.eval2d(X, Y, fp);
                double want        = double(
                    ref_eval_filtered(p, X, Y, Z, three_d, fp));
                CAPTURE(aa_mode_name(mode), three_d, k, fp.dx, fp.dy, fp.dz);
                CHECK(got == Approx(want).margin(1e-9));
            }
}

TEST_CASE("Texture: aa_phase=filter with every weight 1 is the model's series",
          "[texture]")
{
    TestRng rng(5);
    for (int k = 0; k < 500; ++k) {
        TextureParams p;
        p.seed           = k;
        p.aa             = AAMode::Fade;
        p.aa_phase       = AAPhase::Carson;
        p.terms          = 10;
        TextureParams q  = p;
        q.aa_phase       = AAPhase::Filter;
        GardnerTexture a = make(p), b = make(q);
        double X = rng.uniform(-20, 20), Y = rng.uniform(-20, 20);
        double Z = rng.uniform(-20, 20);
        CHECK(b.eval2d(X, Y, Footprint {})
              == Approx(a.eval2d(X, Y, Footprint {})).margin(1e-12));
        CHECK(b.eval3d({ X, Y, Z }, Footprint {})
              == Approx(a.eval3d({ X, Y, Z }, Footprint {})).margin(1e-12));
    }
}
