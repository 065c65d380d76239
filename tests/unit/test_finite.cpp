// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// A value that is accepted never yields a non-finite pixel.  Random
/// parameter sets, each key drawn log-uniformly over its accepted range
/// (1e-300 to 1e300 in magnitude, with either sign where the range allows
/// it), go through the plug-in's name parser (every per-key and cross-key
/// check); those accepted are rendered as a small plane-view image by the
/// bulk evaluator and pixel by pixel, and T, TR and I must all be finite.
/// The seed is fixed: the same draws in every run.

#include "gardner_name.h"

#include "gardner/plane_view.h"
#include "gardner/shading.h"
#include "gardner/texture.h"

#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace gardner;

namespace {

/// A magnitude log-uniform in [1e-300, 1e300], or one of a few ordinary
/// values (so that the other keys of a draw stay in play).
std::string
draw_number(gardner_test::TestRng& rng, bool negative_ok)
{
    double v;
    if (rng.uniform(0, 1) < 0.5)
        v = std::pow(10.0, rng.uniform(-300, 300));
    else
        v = rng.uniform(0.01, 10);
    if (negative_ok && rng.uniform(0, 1) < 0.5)
        v = -v;
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

/// The model's numeric keys; `signed` where negative values are accepted.
struct KeyDraw {
    const char* key;
    int components;
    bool negative_ok;
};
const KeyDraw kKeys[] = {
    { "fx", 1, false },         { "fy", 1, false },
    { "lacunarity", 1, false },  // refused below 1: the parser decides
    { "c1", 1, false },         { "gain", 1, false },
    { "t0", 1, false },         { "phase", 1, false },
    { "zphase", 1, false },     { "offset", 3, true },
    { "time", 1, true },        { "wind", 3, true },
    { "evolve", 1, true },      { "aa_cutoff", 1, false },
    { "ambient", 1, false },    { "texmix", 1, false },
    { "specmix", 1, false },    { "shininess", 1, false },
    { "t1", 1, true },          { "t2", 1, true },
    { "d", 1, false },          { "aa_widen", 1, false },
    { "window", 4, true },
};
const char* const kModes[] = { "aa=none", "aa=truncate", "aa=fade", "aa=box" };

/// The accepted names among the draws whose pixels are not all finite, by
/// the bulk evaluator (`bulk`) or the per-sample path.
std::vector<std::string>
non_finite_names(bool bulk, int& accepted, int& tried)
{
    gardner_test::TestRng rng(20240615);
    std::vector<std::string> failures;
    accepted = tried = 0;
    for (int draw = 0; draw < 3000; ++draw) {
        // A few keys per draw, so that most draws are accepted.
        std::string name = "gardner:res=4x3";
        name += std::string(":") + kModes[rng.next() % 4];
        if (rng.next() % 3 == 0)
            name += ":terms=auto";
        if (rng.next() % 2 == 0)
            name += ":aa_phase=filter";
        bool used[sizeof kKeys / sizeof kKeys[0]] = {};
        for (int k = 0; k < 4; ++k) {
            size_t which = rng.next() % (sizeof kKeys / sizeof kKeys[0]);
            if (used[which])
                continue;
            used[which]      = true;
            const KeyDraw& d = kKeys[which];
            name += std::string(":") + d.key + "=";
            for (int c = 0; c < d.components; ++c)
                name += (c ? "," : "") + draw_number(rng, d.negative_ok);
        }
        ++tried;
        ImageRequest r;
        if (!parse_gardner_name(name, r).message().empty())
            continue;
        auto tex = GardnerTexture::Create(r.model.texture);
        if (!tex)
            continue;
        ++accepted;
        const double T1 = resolve_t1(r.model.texture, r.model.translucency);
        PlaneView view(*tex, T1, r.model.translucency.d, r.width, r.height,
                       r.resolved_window(), r.model.translucency.aa_widen,
                       r.model.translucency.aa_ramp);
        std::vector<float> T(size_t(r.width) * r.height),
            TR(size_t(r.width) * r.height);
        if (bulk)
            view.render(0, r.width, 0, r.height, T.data(), TR.data(), 1,
                        r.width);
        const glm::dvec3 N(0.0, 0.0, -1.0);
        bool finite = true;
        for (int j = 0; j < r.height; ++j)
            for (int i = 0; i < r.width; ++i) {
                size_t k  = size_t(j) * r.width + i;
                double t  = bulk ? T[k] : view.plain_T(i, j);
                double tr = bulk ? TR[k] : view.plain_TR(i, j);
                double I  = shade_surface(r.model.shading, N, N, r.sun, t);
                finite    = finite && std::isfinite(t) && std::isfinite(tr)
                         && std::isfinite(I);
            }
        if (!finite)
            failures.push_back(name);
    }
    return failures;
}

void
check_finite(bool bulk)
{
    int accepted = 0, tried = 0;
    std::vector<std::string> failures = non_finite_names(bulk, accepted, tried);
    std::string list;
    for (size_t k = 0; k < failures.size() && k < 12; ++k)
        list += "\n" + failures[k];
    INFO(failures.size() << " of " << accepted
                         << " accepted names have a non-finite pixel; the "
                            "first:"
                         << list);
    CHECK(failures.empty());
    // The draws reach far: many are accepted, not all.
    CHECK(accepted > tried / 3);
    CHECK(accepted < tried);
}

}  // namespace

TEST_CASE("Finite: accepted random values give finite T, TR and I, per "
          "sample",
          "[finite]")
{
    check_finite(false);
}

// The bulk evaluator (PlaneView::render) works in float: where an accepted
// t0 = 1e76 or a ramp widened to D = 1e142 would overflow to inf and then
// NaN, it scales the amplitudes and T0 by √K (eq. 3 is homogeneous in them)
// and evaluates eq. 9 in double (plane_view.h, m_scale and m_double_ramp).
TEST_CASE("Finite: accepted random values give finite T, TR and I, plane "
          "view bulk",
          "[finite]")
{
    check_finite(true);
}
