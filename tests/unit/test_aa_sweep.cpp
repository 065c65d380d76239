// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// gardner-aa's sweep skies (tools/gardner-aa/setups.h, sweep_sky()) and
// the targets they are held to (report.h, format_targets()): the draws are
// SplitMix64's from the documented state, in their ranges, and every setup
// is judged by issue 22's limits for its kind.

#include "report.h"
#include "setups.h"
#include "suite.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

using namespace gardner::aa;

namespace {

/// SplitMix64 as Steele, Lea and Flood give it, written out here apart from
/// util/hash.h: x += γ, then the finaliser.
uint64_t
splitmix64(uint64_t& x)
{
    uint64_t z = (x += 0x9e3779b97f4a7c15ull);
    z          = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z          = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

double
unit(uint64_t h)
{
    return double(h >> 11) / 9007199254740992.0;  // top 53 bits / 2^53
}

/// A row whose RMSE on every channel is `rmse` and, if `flicker` >= 0,
/// whose mean flicker is `flicker`.
Row
row(const std::string& setup, const std::string& mode, double rmse,
    double flicker, double ns)
{
    Row r;
    r.setup        = setup;
    r.mode         = mode;
    r.ns_per_pixel = ns;
    for (ChannelStats& s : r.stats) {
        s.n    = 1;
        s.sum2 = rmse * rmse;
        if (flicker >= 0) {
            s.flicker   = flicker;
            s.flicker_n = 1;
        }
    }
    return r;
}

}  // namespace

TEST_CASE("aa sweep: six skies drawn by SplitMix64 from state 22", "[aa]")
{
    uint64_t x = 22;
    for (int k = 1; k <= kSweepSkies; ++k) {
        INFO("sweep" << k);
        SweepSky s = sweep_sky(k);
        CHECK(s.seed == splitmix64(x));
        CHECK(s.heading == 360 * unit(splitmix64(x)));
        CHECK(s.roll == -30 + 60 * unit(splitmix64(x)));
        CHECK(s.pitch == 5 + 15 * unit(splitmix64(x)));
        CHECK((s.heading >= 0 && s.heading < 360));
        CHECK((s.roll >= -30 && s.roll < 30));
        CHECK((s.pitch >= 5 && s.pitch < 20));
    }
    // The values docs/aa.md lists.
    CHECK(sweep_sky(1).seed == 14415425345905102346ull);
    CHECK(std::fabs(sweep_sky(1).heading - 336.94) < 0.005);
    CHECK(std::fabs(sweep_sky(6).pitch - 14.04) < 0.005);
}

TEST_CASE("aa sweep: a sweep sky is the sky at its seed and camera", "[aa]")
{
    CHECK(sweep_index("sweep1") == 1);
    CHECK(sweep_index("sweep6") == 6);
    CHECK(sweep_index("sweep7") == 0);
    CHECK(sweep_index("sky") == 0);
    Options o;
    o.setup.fov          = 30;
    o.model.texture.seed = 3;
    Options s            = sweep_options(o, 4);
    const SweepSky sky   = sweep_sky(4);
    CHECK(s.model.texture.seed == sky.seed);
    CHECK((s.setup.heading == sky.heading && s.setup.roll == sky.roll
           && s.setup.pitch == sky.pitch));
    CHECK(s.setup.fov == 30);  // the sky's other keys stay the run's
    CHECK((s.width == o.sweep_width && s.height == o.sweep_height));
    // Its scene is the sky's with those keys.
    CHECK(setup_scene_text(o, "sweep4") == setup_scene_text(s, "sky"));
}

TEST_CASE("aa targets: each setup is held to issue 22's limits", "[aa]")
{
    CHECK(target_kind("sky") == TargetKind::Sky);
    CHECK(target_kind("sky_rotated") == TargetKind::Sky);
    CHECK(target_kind("sweep3") == TargetKind::Sky);
    CHECK(target_kind("zoom") == TargetKind::Zoom);
    CHECK(target_kind("ellipsoids") == TargetKind::Ellipsoids);
    const double sky[] = { 0.5, 0.9, 0.9 }, ell[] = { 1.0, 1.5, 1.5 };
    for (int c = 0; c < kChannels; ++c) {
        CHECK(rmse_target(TargetKind::Sky, c).against == "ts aniso");
        CHECK(rmse_target(TargetKind::Sky, c).limit == sky[c]);
        CHECK(rmse_target(TargetKind::Zoom, c).against == "ts aniso");
        CHECK(rmse_target(TargetKind::Zoom, c).limit == 0.6);
        CHECK(rmse_target(TargetKind::Ellipsoids, c).against == "none 4x4");
        CHECK(rmse_target(TargetKind::Ellipsoids, c).limit == ell[c]);
    }

    // A sweep sky at 0.4 of ts aniso's RMSE (T met; TR, S met), flicker
    // at 0.9 of the 4x4 render's (missed), time 1/10 (met).
    std::vector<Row> rows = { row("sweep2", "box", 0.04, 0.009, 100),
                              row("sweep2", "none 4x4", 0.05, 0.010, 1000),
                              row("sweep2", "ts aniso", 0.10, 0.005, 500) };
    std::string t         = format_targets(rows);
    INFO(t);
    CHECK(t.find("sweep2       time/4x4 0.10 (met, <= 0.125)")
          != std::string::npos);
    CHECK(t.find("sweep2       T   rmse/ts aniso 0.40 (met, <= 0.5)  "
                 "flicker/4x4 0.90 (MISSED, <= 0.8)")
          != std::string::npos);
    CHECK(t.find("sweep2       TR  rmse/ts aniso 0.40 (met, <= 0.9)")
          != std::string::npos);
    CHECK(t.find("targets met: 4, missed: 3") != std::string::npos);
}
