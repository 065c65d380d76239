// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The packet evaluator (GardnerTexture::eval2d_packet/eval3d_packet) against
// the plain path it stands for, sample by sample: bit for bit but under
// aa=box with aa_phase=filter, within kPacketTolerance there; and each
// sample's bits independent of n, of its place in the packet and of the
// instruction set.

#include "gardner/texture.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

using namespace gardner;
using gardner_test::make;
using gardner_test::TestRng;

namespace {

/// Samples of one texture: points, footprints, and whether 3-D.
struct Samples {
    std::vector<glm::dvec3> P;
    std::vector<Footprint> fp;
};

/// A random footprint: zero, tiny, axis-aligned or a turned parallelogram,
/// from far below a pixel's worth of the base frequency to past the cutoff.
Footprint
random_footprint(TestRng& rng, bool three_d)
{
    switch (rng.next() % 5) {
    case 0: return Footprint();
    case 1: return Footprint(1e-12, 3e-13, three_d ? 2e-12 : 0.0);
    case 2:
        return Footprint(std::exp(rng.uniform(-9, 1)),
                         std::exp(rng.uniform(-9, 1)),
                         three_d ? std::exp(rng.uniform(-9, 1)) : 0.0);
    default: {
        auto step = [&] {
            double len = std::exp(rng.uniform(-9, 1));
            return len
                   * glm::dvec3(rng.uniform(-1, 1), rng.uniform(-1, 1),
                                three_d ? rng.uniform(-1, 1) : 0.0);
        };
        glm::dvec3 a = step(), b = step();
        return footprint_from_derivatives(a, b);
    }
    }
}

Samples
random_samples(TestRng& rng, int n, bool three_d)
{
    Samples s;
    for (int k = 0; k < n; ++k) {
        double range = k % 3 == 0 ? 1e5 : 50;  // model.md §3: to 1e5
        s.P.emplace_back(rng.uniform(-range, range), rng.uniform(-range, range),
                         three_d ? rng.uniform(-range, range) : 0.0);
        s.fp.push_back(random_footprint(rng, three_d));
    }
    return s;
}

/// Random texture parameters under `mode` and `phase`: terms 4, 16 or auto,
/// lacunarity 2 (whose modulations share their carriers' weights) or not,
/// cutoffs on both sides of 1.
TextureParams
random_params(TestRng& rng, AAMode mode, AAPhase phase, int k)
{
    TextureParams p;
    p.aa         = mode;
    p.aa_phase   = phase;
    p.seed       = k % 4 == 0 ? 0 : 100 + k;
    p.terms      = k % 3 == 0 ? 0 : (k % 3 == 1 ? 4 : 16);
    p.lacunarity = k % 2 ? 2.0 : rng.uniform(1.5, 2.5);
    p.gain       = rng.uniform(0.5, 0.8);
    p.phase      = rng.uniform(0, 3);
    p.zphase     = rng.uniform(0, 3.5);
    p.aa_cutoff  = k % 4 == 1 ? rng.uniform(1, 3) : rng.uniform(0.3, 1);
    p.offset     = glm::dvec3(rng.uniform(-9, 9), rng.uniform(-9, 9), 1.5);
    p.time       = k % 5 == 0 ? 2.5 : 0.0;
    p.wind       = glm::dvec3(0.3, -0.2, 0.1);
    p.evolve     = 0.4;
    return p;
}

/// The plain path at every sample.
void
plain(const GardnerTexture& tex, bool three_d, const Samples& s,
      std::vector<double>& T, std::vector<double>& R)
{
    T.resize(s.P.size());
    R.resize(s.P.size());
    for (size_t k = 0; k < s.P.size(); ++k)
        T[k] = three_d ? tex.eval3d(s.P[k], s.fp[k], &R[k])
                       : tex.eval2d(s.P[k].x, s.P[k].y, s.fp[k], &R[k]);
}

/// The packet path at every sample, on `isa`.
void
packet(const GardnerTexture& tex, bool three_d, const Samples& s,
       std::vector<double>& T, std::vector<double>& R,
       PacketIsa isa = PacketIsa::Best)
{
    T.assign(s.P.size(), -1.0);
    R.assign(s.P.size(), -1.0);
    tex.eval_packet(isa, three_d, s.P.data(), s.fp.data(), int(s.P.size()),
                    T.data(), R.data());
}

bool
same_bits(double a, double b)
{
    return std::memcmp(&a, &b, sizeof(double)) == 0;
}

}  // namespace



TEST_CASE("Packet: equals the plain path under every aa mode and aa_phase",
          "[packet]")
{
    TestRng rng(2024);
    for (AAPhase phase :
         { AAPhase::Filter, AAPhase::Carson, AAPhase::Sidebands })
        for (AAMode mode :
             { AAMode::None, AAMode::Truncate, AAMode::Fade, AAMode::Box })
            for (bool three_d : { false, true })
                for (int k = 0; k < 12; ++k) {
                    TextureParams p    = random_params(rng, mode, phase, k);
                    GardnerTexture tex = make(p);
                    Samples s          = random_samples(rng, 203, three_d);
                    std::vector<double> T0, R0, T1, R1;
                    plain(tex, three_d, s, T0, R0);
                    packet(tex, three_d, s, T1, R1);
                    // Only box under filter takes a sine of its own (its
                    // sinc); every other weight and the whole series are
                    // the plain path's operations.
                    const bool exact = !(mode == AAMode::Box
                                         && phase == AAPhase::Filter);
                    CAPTURE(aa_mode_name(mode), aa_phase_name(phase), three_d,
                            k);
                    int mismatches = 0;
                    for (size_t j = 0; j < T0.size(); ++j) {
                        bool ok = exact ? same_bits(T0[j], T1[j])
                                              && same_bits(R0[j], R1[j])
                                        : std::fabs(T0[j] - T1[j])
                                                  <= kPacketTolerance
                                              && std::fabs(R0[j] - R1[j])
                                                     <= kPacketTolerance;
                        if (!ok && mismatches++ < 3) {
                            CAPTURE(j, T0[j], T1[j], R0[j], R1[j]);
                            CHECK(ok);
                        }
                    }
                    CHECK(mismatches == 0);
                }
}



TEST_CASE("Packet: a zero footprint is the plain path bit for bit, box too",
          "[packet]")
{
    // sinc(0) = 1 exactly on both paths: every weight is 1.
    TestRng rng(7);
    for (bool three_d : { false, true }) {
        TextureParams p;
        p.seed             = 12;
        p.terms            = 0;
        GardnerTexture tex = make(p);
        Samples s          = random_samples(rng, 77, three_d);
        for (Footprint& f : s.fp)
            f = Footprint();
        std::vector<double> T0, R0, T1, R1;
        plain(tex, three_d, s, T0, R0);
        packet(tex, three_d, s, T1, R1);
        for (size_t j = 0; j < T0.size(); ++j) {
            CHECK(same_bits(T0[j], T1[j]));
            CHECK(R1[j] == 0.0);
        }
    }
}



TEST_CASE("Packet: a sample's bits do not depend on n or its place", "[packet]")
{
    TestRng rng(99);
    for (AAMode mode : { AAMode::Box, AAMode::Fade })
        for (bool three_d : { false, true }) {
            TextureParams p    = random_params(rng, mode, AAPhase::Filter, 3);
            GardnerTexture tex = make(p);
            const int n        = 45;  // five packets and a partial one
            Samples s          = random_samples(rng, n, three_d);
            std::vector<double> T, R;
            packet(tex, three_d, s, T, R);
            for (int j = 0; j < n; ++j) {
                // Alone (n = 1), and at every place of a packet among
                // other samples (n = 8 + place + 1, a partial second
                // packet included).
                double t1 = 0, r1 = 0;
                tex.eval_packet(PacketIsa::Best, three_d, &s.P[j], &s.fp[j], 1,
                                &t1, &r1);
                CHECK(same_bits(t1, T[j]));
                CHECK(same_bits(r1, R[j]));
                for (int place = 0; place < 2 * GardnerTexture::kPacketLanes;
                     place += 3) {
                    Samples o   = random_samples(rng, place + 1, three_d);
                    o.P[place]  = s.P[j];
                    o.fp[place] = s.fp[j];
                    std::vector<double> To, Ro;
                    packet(tex, three_d, o, To, Ro);
                    CAPTURE(j, place);
                    CHECK(same_bits(To[place], T[j]));
                    CHECK(same_bits(Ro[place], R[j]));
                }
            }
            // eval2d_packet and eval3d_packet are eval_packet on the best
            // instruction set.
            std::vector<double> T2(n), R2(n);
            if (three_d) {
                tex.eval3d_packet(s.P.data(), s.fp.data(), n, T2.data(),
                                  R2.data());
            } else {
                std::vector<double> X(n), Y(n);
                for (int j = 0; j < n; ++j)
                    X[j] = s.P[j].x, Y[j] = s.P[j].y;
                tex.eval2d_packet(X.data(), Y.data(), s.fp.data(), n, T2.data(),
                                  R2.data());
            }
            for (int j = 0; j < n; ++j) {
                CHECK(same_bits(T2[j], T[j]));
                CHECK(same_bits(R2[j], R[j]));
            }
        }
}



TEST_CASE("Packet: every instruction set gives the same bits", "[packet]")
{
    CHECK(packet_isa_supported(PacketIsa::SSE2));
    CHECK(packet_isa_supported(PacketIsa::Best));
    INFO("best here: " << packet_isa_name(PacketIsa::Best));
    TestRng rng(5);
    for (AAMode mode : { AAMode::Box, AAMode::Truncate, AAMode::Fade })
        for (bool three_d : { false, true })
            for (int k = 0; k < 4; ++k) {
                TextureParams p = random_params(rng, mode, AAPhase::Filter, k);
                GardnerTexture tex = make(p);
                Samples s          = random_samples(rng, 150, three_d);
                std::vector<double> T0, R0;
                packet(tex, three_d, s, T0, R0, PacketIsa::SSE2);
                for (PacketIsa isa : { PacketIsa::AVX2, PacketIsa::AVX512 }) {
                    if (!packet_isa_supported(isa))
                        continue;
                    std::vector<double> T1, R1;
                    packet(tex, three_d, s, T1, R1, isa);
                    CAPTURE(packet_isa_name(isa), aa_mode_name(mode), three_d,
                            k);
                    int differ = 0;
                    for (size_t j = 0; j < T0.size(); ++j)
                        differ += !same_bits(T0[j], T1[j])
                                  || !same_bits(R0[j], R1[j]);
                    CHECK(differ == 0);
                }
            }
}



TEST_CASE("Packet: infinite and NaN inputs give the plain path's values",
          "[packet]")
{
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (AAMode mode : { AAMode::Box, AAMode::Fade, AAMode::None }) {
        TextureParams p;
        p.aa               = mode;
        p.seed             = 4;
        GardnerTexture tex = make(p);
        Samples s;
        s.P  = { { 1.0, 2.0, 3.0 },
                 { inf, 2.0, 0.0 },
                 { 1.0, nan, 0.5 },
                 { 0.5, 0.25, 0.0 },
                 { 0.5, 0.25, 0.0 } };
        s.fp = { Footprint(0.01, 0.02, 0.0), Footprint(0.01, 0.01, 0.0),
                 Footprint(), Footprint(inf, 0.01, 0.0),
                 footprint_from_derivatives({ 0.0, nan, 0.0 },
                                            { 0.01, 0.0, 0.0 }) };
        for (bool three_d : { false, true }) {
            std::vector<double> T0, R0, T1, R1;
            plain(tex, three_d, s, T0, R0);
            packet(tex, three_d, s, T1, R1);
            for (size_t j = 0; j < T0.size(); ++j) {
                CAPTURE(aa_mode_name(mode), three_d, j, T0[j], T1[j]);
                if (std::isnan(T0[j]))
                    CHECK(std::isnan(T1[j]));
                else if (j == 0 && mode == AAMode::Box)
                    CHECK(std::fabs(T0[j] - T1[j]) <= kPacketTolerance);
                else
                    CHECK(T0[j] == T1[j]);
            }
        }
    }
}
