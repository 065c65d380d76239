// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// gardner-aa's measurement (tools/gardner-aa): the 2-D DFT behind the
// aliased energy (fft.h) against known transforms and a direct sum, and a
// small run (suite.h) whose figures do not depend on the thread count and
// whose filtered modes remove aliased energy.

#include "fft.h"
#include "suite.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

using namespace gardner::aa;

namespace {

constexpr double kTwoPi = 6.28318530717958647692;

std::vector<std::complex<float>>
transform(const std::vector<float>& x, int W, int H, int threads = 0)
{
    std::vector<std::complex<float>> X;
    gardner::Status s = dft2d(x, W, H, X, threads);
    REQUIRE(s.ok());
    REQUIRE(X.size() == x.size());
    return X;
}

/// A small run: the sky and the zoom at a few pixels, no TextureSystem.
Options
small_options(int threads)
{
    Options o;
    o.setups         = { "sky", "zoom" };
    o.width          = 32;
    o.height         = 24;
    o.zoom_width     = 16;
    o.zoom_height    = 16;
    o.zoom_frames    = 2;
    o.ref            = 4;
    o.frames         = 3;
    o.frame_width    = 16;
    o.frame_height   = 12;
    o.frame_ref      = 2;
    o.revision1      = false;
    o.texture_system = false;
    o.time           = 0;
    o.threads        = threads;
    o.command        = "gardner-aa (unit test)";
    return o;
}

const ChannelStats&
stats_of(const Results& r, const std::string& name, const std::string& mode,
         int channel)
{
    for (const Row& row : r.rows)
        if (row.setup == name && row.mode == mode)
            return row.stats[channel];
    FAIL("no row " << name << " " << mode);
    return r.rows[0].stats[0];
}

}  // namespace

TEST_CASE("aa dft2d: a sinusoid is two bins of magnitude sqrt(N)/2", "[aa]")
{
    // Not powers of two: 48 = 2^4·3, 30 = 2·3·5.
    const int W = 48, H = 30, k0 = 5, l0 = 3;
    std::vector<float> x(size_t(W) * H);
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i)
            x[size_t(j) * W + i] = float(
                std::cos(kTwoPi * (double(k0) * i / W + double(l0) * j / H)));
    std::vector<std::complex<float>> X = transform(x, W, H);
    // cos = (e^{iθ} + e^{-iθ})/2: bins (k0, l0) and (-k0, -l0), each
    // N/2 unnormalised, √N/2 unitary, real.
    const double peak = std::sqrt(double(W) * H) / 2;
    const std::complex<double> a(X[size_t(l0) * W + k0]);
    const std::complex<double> b(X[size_t(H - l0) * W + (W - k0)]);
    CHECK(a.real() == Approx(peak).epsilon(1e-5));
    CHECK(b.real() == Approx(peak).epsilon(1e-5));
    CHECK(std::abs(a.imag()) < 1e-4);
    CHECK(std::abs(b.imag()) < 1e-4);
    double rest = 0;
    for (int q = 0; q < H; ++q)
        for (int p = 0; p < W; ++p)
            if (!(p == k0 && q == l0) && !(p == W - k0 && q == H - l0))
                rest = std::max(rest, double(std::abs(X[size_t(q) * W + p])));
    CHECK(rest < 1e-4);
}

TEST_CASE("aa dft2d: Parseval, and a direct sum, at prime sizes", "[aa]")
{
    const int W = 37, H = 29;  // primes: no fast radix at all
    gardner_test::TestRng rng(17);
    std::vector<float> x(size_t(W) * H);
    double energy = 0;
    for (float& v : x) {
        v = float(rng.uniform(-1, 1));
        energy += double(v) * v;
    }
    std::vector<std::complex<float>> X = transform(x, W, H);
    double sum                         = 0;
    for (const std::complex<float>& v : X)
        sum += std::norm(std::complex<double>(v));
    CHECK(sum == Approx(energy).epsilon(1e-5));

    // X[q][p] = Σ x[j][i] e^{-2πi(p·i/W + q·j/H)} / √(W·H), in double.
    double worst = 0;
    for (int q = 0; q < H; q += 4)
        for (int p = 0; p < W; p += 3) {
            std::complex<double> s = 0;
            for (int j = 0; j < H; ++j)
                for (int i = 0; i < W; ++i)
                    s += double(x[size_t(j) * W + i])
                         * std::polar(1.0, -kTwoPi
                                               * (double(p) * i / W
                                                  + double(q) * j / H));
            s /= std::sqrt(double(W) * H);
            worst = std::max(worst, std::abs(s
                                             - std::complex<double>(
                                                 X[size_t(q) * W + p])));
        }
    CHECK(worst < 2e-5);
}

TEST_CASE("aa dft2d: the same result on 1 and 2 threads", "[aa]")
{
    const int W = 60, H = 44;
    gardner_test::TestRng rng(5);
    std::vector<float> x(size_t(W) * H);
    for (float& v : x)
        v = float(rng.uniform(-1, 1));
    std::vector<std::complex<float>> one = transform(x, W, H, 1);
    std::vector<std::complex<float>> two = transform(x, W, H, 2);
    CHECK(one == two);
}

TEST_CASE("aa run: the figures do not depend on the thread count", "[aa]")
{
    Results r1, r2;
    Options o1 = small_options(1), o2 = small_options(2);
    auto quiet = [](const std::string&) {};
    REQUIRE(run(o1, quiet, nullptr, r1).ok());
    REQUIRE(run(o2, quiet, nullptr, r2).ok());
    // Per setup: the reference, the four modes, box r2, box+erf and none 4x4.
    REQUIRE(r1.rows.size() == 2 * 8);
    REQUIRE(r2.rows.size() == r1.rows.size());
    for (size_t k = 0; k < r1.rows.size(); ++k) {
        const Row &a = r1.rows[k], &b = r2.rows[k];
        CHECK(a.setup == b.setup);
        CHECK(a.mode == b.mode);
        for (int c = 0; c < kChannels; ++c) {
            INFO(a.setup << " " << a.mode << " " << kChannelNames[c]);
            CHECK(a.stats[c].sum2 == b.stats[c].sum2);
            CHECK(a.stats[c].max == b.stats[c].max);
            CHECK(a.stats[c].alias_power == b.stats[c].alias_power);
            CHECK(a.stats[c].flicker == b.stats[c].flicker);
            CHECK(a.stats[c].pop == b.stats[c].pop);
        }
    }
    for (size_t k = 0; k < r1.images.size(); ++k) {
        CHECK(r1.images[k].second.reference == r2.images[k].second.reference);
        CHECK(r1.images[k].second.renders == r2.images[k].second.renders);
    }
}

TEST_CASE("aa run: filtering removes aliased energy", "[aa]")
{
    Results r;
    REQUIRE(run(
                small_options(0), [](const std::string&) {}, nullptr, r)
                .ok());
    for (const char* name : { "sky", "zoom" })
        for (int c = 0; c < kChannels; ++c) {
            INFO(name << " " << kChannelNames[c]);
            double none = stats_of(r, name, "none", c).alias_rms();
            REQUIRE(none > 0);
            for (const char* mode : { "truncate", "box" })
                CHECK(stats_of(r, name, mode, c).alias_rms() < 0.8 * none);
        }
    CHECK(r.table.find("gardner-aa (unit test)") == 0);
}

TEST_CASE("aa run: a failure is returned, with its kind", "[aa]")
{
    Results r;
    Options o         = small_options(1);
    o.setup.pitch     = -30;  // looks down: no sky plane
    gardner::Status f = run(
        o, [](const std::string&) {}, nullptr, r);
    CHECK_FALSE(f.ok());
    CHECK(f.message().find("setup 'sky': ") == 0);
    CHECK(f.message().find("sees no plane") != std::string::npos);
    CHECK(f.exit_status() == 1);
    CHECK(r.rows.empty());
}
