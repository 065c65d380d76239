// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// gardner-aa's setups (tools/gardner-aa/setups.h): a row of samples
// (View::sample_row(), one Shader batch call) gives every sample what
// sample() gives it alone, whatever the row's length and order, and the
// packet evaluator behind GardnerShader's batches stays within
// kPacketTolerance of the sample-by-sample plane() and ellipsoid(), under
// every aa_ramp.

#include "setups.h"

#include "gardner/texture.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

using namespace gardner;
using namespace gardner::aa;

namespace {

/// `inner`'s plane() and ellipsoid(), and the Shader's default batches:
/// one sample at a time.
class OneByOne final : public Shader {
public:
    explicit OneByOne(const Shader& inner)
        : m_inner(inner)
    {
    }
    void plane(const glm::dvec3& P, const glm::dvec3& dPdu,
               const glm::dvec3& dPdv, double& T, double& TR) const override
    {
        m_inner.plane(P, dPdu, dPdv, T, TR);
    }
    void ellipsoid(const glm::dvec3& P, const glm::dvec3& dPdu,
                   const glm::dvec3& dPdv, const LimbSample& limb, double& T,
                   double& TR) const override
    {
        m_inner.ellipsoid(P, dPdu, dPdv, limb, T, TR);
    }

private:
    const Shader& m_inner;
};

bool
same(const Sample& a, const Sample& b)
{
    return a.T == b.T && a.TR == b.TR && a.S == b.S && a.nu == b.nu
           && a.distance == b.distance && a.id == b.id;
}

/// The three views of a small run, frame 1.
std::vector<std::unique_ptr<View>>
views(const Lighting& light)
{
    SetupParams p;
    auto sky       = make_sky_view(p, light, 40, 24, 1);
    auto ellipsoid = make_ellipsoid_view(p, light, 40, 24, 1);
    REQUIRE(sky);
    REQUIRE(ellipsoid);
    std::vector<std::unique_ptr<View>> v;
    v.push_back(std::move(*sky));
    v.push_back(make_zoom_view(p, light, 24, 24, 1, 3));
    v.push_back(std::move(*ellipsoid));
    for (const auto& view : v)
        REQUIRE(view);
    return v;
}

}  // namespace

TEST_CASE("aa views: a row of samples is each sample alone", "[aa]")
{
    Lighting light;
    const AAMode modes[]   = { AAMode::None, AAMode::Fade, AAMode::Box };
    const RampKeys ramps[] = { { AARamp::Expect, 12, true },
                               { AARamp::Widen, 12, true },
                               { AARamp::None, 12, true } };
    for (AAMode mode : modes)
        for (const RampKeys& ramp : ramps) {
            TextureParams tp;
            tp.aa  = mode;
            auto t = GardnerTexture::Create(tp);
            REQUIRE(t);
            GardnerShader shader(*t, Translucency(), ramp);
            OneByOne one(shader);
            for (const auto& view : views(light)) {
                const int W = view->width(), H = view->height();
                // Every pixel centre and a jittered sample in each pixel,
                // the whole image in one row (misses included on the sky
                // and the ellipsoids), then reversed.
                std::vector<double> px, py;
                for (int j = 0; j < H; ++j)
                    for (int i = 0; i < W; ++i) {
                        px.push_back(i + 0.5);
                        py.push_back(j + 0.5);
                        px.push_back(i + std::fmod(0.37 * (i * 7 + j), 1.0));
                        py.push_back(j + std::fmod(0.61 * (i + j * 5), 1.0));
                    }
                const int n = int(px.size());
                std::vector<Sample> row(n), rev(n), loop(n);
                view->sample_row(n, px.data(), py.data(), shader, row.data());
                std::vector<double> rx(px.rbegin(), px.rend());
                std::vector<double> ry(py.rbegin(), py.rend());
                view->sample_row(n, rx.data(), ry.data(), shader, rev.data());
                view->sample_row(n, px.data(), py.data(), one, loop.data());
                int differ = 0, apart = 0, hits = 0;
                double worst = 0;
                for (int k = 0; k < n; ++k) {
                    Sample alone = view->sample(px[k], py[k], shader);
                    differ += !same(row[k], alone);
                    differ += !same(rev[n - 1 - k], alone);
                    hits += alone.id >= 0;
                    // One by one through plane() and ellipsoid().
                    const Sample& o = loop[k];
                    double d        = std::max({ std::fabs(o.T - alone.T),
                                                 std::fabs(o.TR - alone.TR),
                                                 std::fabs(o.S - alone.S) });
                    worst           = std::max(worst, d);
                    apart += !(o.nu == alone.nu && o.id == alone.id
                               && o.distance == alone.distance);
                }
                INFO("aa " << int(mode) << " aa_ramp "
                           << aa_ramp_name(ramp.aa_ramp) << ", " << W << "x"
                           << H);
                CHECK(hits > n / 4);
                CHECK(differ == 0);
                CHECK(apart == 0);
                // T and TR within the tolerance; S is eq. 8 of them.
                CHECK(worst <= 4 * kPacketTolerance);
                if (mode != AAMode::Box)
                    CHECK(worst == 0);
            }
        }
}
