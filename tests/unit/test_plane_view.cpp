// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The plane view (model.md §8) and its bulk evaluator: equal to the plain path,
// and the same bits for every region, stride and thread count.

#include "gardner/plane_view.h"
#include "gardner/shading.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace gardner;

namespace {

struct ViewCase {
    std::string name;
    TextureParams params;
    Window window;
    int width = 37, height = 23;
    double T1 = 0.25, D = 0.25;
};

/// A texture and a view of it, kept together (PlaneView holds a reference).
struct Built {
    std::unique_ptr<GardnerTexture> texture;
    std::unique_ptr<PlaneView> view;
};

Built
build(const ViewCase& c)
{
    std::string err;
    auto tex = gardner_test::take(GardnerTexture::Create(c.params), &err);
    INFO(c.name << ": " << err);
    REQUIRE(tex);
    Built b;
    b.texture = std::make_unique<GardnerTexture>(*tex);
    b.view    = std::make_unique<PlaneView>(*b.texture, c.T1, c.D, c.width,
                                         c.height, c.window, 0,
                                         AARamp::Widen);  // eq. 9 itself
    return b;
}

std::vector<ViewCase>
view_cases()
{
    std::vector<ViewCase> cases;
    ViewCase c;
    c.name   = "defaults (fade), default window";
    c.window = { 0, 0, 37.0 / 23.0, 1 };
    cases.push_back(c);

    c              = ViewCase();
    c.name         = "none, 16 terms, seed 3";
    c.params.aa    = AAMode::None;
    c.params.terms = 16;
    c.params.seed  = 3;
    c.window       = { 0, 0, 1.6, 1 };
    cases.push_back(c);

    c               = ViewCase();
    c.name          = "truncate, seed 99, offset, wind, time";
    c.params.aa     = AAMode::Truncate;
    c.params.seed   = 99;
    c.params.offset = { 0.3, -2, 0.5 };
    c.params.wind   = { 1.5, 0.25, 0 };
    c.params.time   = 3.5;
    c.params.terms  = 12;
    c.window        = { -0.5, -0.25, 0.3, 0.4 };
    c.T1            = 0.4;
    c.D             = 0.1;
    cases.push_back(c);

    c                  = ViewCase();
    c.name             = "box, q 0.5, flipped window";
    c.params.aa        = AAMode::Box;
    c.params.aa_cutoff = 0.5;
    c.params.seed      = 12345;
    c.params.terms     = 16;
    c.window           = { 2, 1, -1, -0.5 };
    cases.push_back(c);

    c              = ViewCase();
    c.name         = "fade, terms auto, window near 1e5";
    c.params.terms = 0;
    c.params.seed  = 8;
    c.window       = { 1e5, -1e5, 1e5 + 0.2, -1e5 + 0.13 };
    cases.push_back(c);

    c              = ViewCase();
    c.name         = "none, terms auto (24), flipped window near -1e5";
    c.params.aa    = AAMode::None;
    c.params.terms = 0;
    c.window       = { -1e5 + 1.5, 1e5 + 1, -1e5, 1e5 };
    cases.push_back(c);

    c                   = ViewCase();
    c.name              = "fade, lacunarity 2.5, t0 0, phase 0";
    c.params.lacunarity = 2.5;
    c.params.t0         = 0.0;
    c.params.phase      = 0;
    c.params.terms      = 10;
    c.window            = { -3, -2, 3, 2 };
    c.D                 = 0.05;
    cases.push_back(c);

    c               = ViewCase();
    c.name          = "fade, large offset, small window, high detail";
    c.params.terms  = 16;
    c.params.offset = { -99999.5, 77777.25, 0 };
    c.params.seed   = ~uint64_t(0);
    c.window        = { 0, 0, 0.01, 0.01 };
    cases.push_back(c);

    c           = ViewCase();
    c.name      = "truncate, huge window: every term removed";
    c.params.aa = AAMode::Truncate;
    c.window    = { 0, 0, 1000, 700 };
    cases.push_back(c);

    c           = ViewCase();
    c.name      = "none, fx 3, fy 0.4, 1x1 image";
    c.params.aa = AAMode::None;
    c.params.fx = 3;
    c.params.fy = 0.4;
    c.width     = 1;
    c.height    = 1;
    c.window    = { 0.1, 0.2, 0.7, 0.3 };
    cases.push_back(c);
    return cases;
}

/// Render the whole image, T and TR planar.
void
render_full(const PlaneView& v, std::vector<float>& T, std::vector<float>& TR)
{
    const int W = v.width(), H = v.height();
    T.assign(size_t(W) * H, -1.0f);
    TR.assign(size_t(W) * H, -1.0f);
    v.render(0, W, 0, H, T.data(), TR.data(), 1, W);
}

bool
same_bits(const std::vector<float>& a, const std::vector<float>& b)
{
    return a.size() == b.size()
           && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace



TEST_CASE("PlaneView: pixel centres and footprint per model.md §8",
          "[planeview]")
{
    const Window windows[] = { { 0, 0, 2, 1 },
                               { -1, 2, 3, -4 },
                               { 5, 5, -5, 6 },
                               { 1e5, -1e5, 1e5 + 1, -1e5 + 0.5 } };
    TextureParams p;
    auto tex = GardnerTexture::Create(p);
    REQUIRE(tex);
    for (const Window& w : windows) {
        const int W = 37, H = 23;
        PlaneView v(*tex, 0.25, 0.25, W, H, w, 0, AARamp::Widen);
        CAPTURE(w.x0, w.y0, w.x1, w.y1);
        for (int i = 0; i < W; ++i) {
            long double want = (long double)w.x0
                               + (i + 0.5L) * ((long double)w.x1 - w.x0) / W;
            CHECK(
                v.x_center(i)
                == Approx(double(want)).margin(1e-15 * (1 + std::fabs(w.x0))));
        }
        for (int j = 0; j < H; ++j) {
            long double want = (long double)w.y0
                               + (j + 0.5L) * ((long double)w.y1 - w.y0) / H;
            CHECK(
                v.y_center(j)
                == Approx(double(want)).margin(1e-15 * (1 + std::fabs(w.y0))));
        }
        CHECK(v.footprint().dx == std::fabs(w.x1 - w.x0) / W);
        CHECK(v.footprint().dy == std::fabs(w.y1 - w.y0) / H);
        CHECK(v.footprint().dz == 0.0);
        // model.md §5.6: a = (Δx, 0, 0), b = (0, Δy, 0).
        CHECK(v.footprint().a == glm::dvec3(v.footprint().dx, 0.0, 0.0));
        CHECK(v.footprint().b == glm::dvec3(0.0, v.footprint().dy, 0.0));
        // the first and last centres sit half a pixel inside the window
        CHECK(v.x_center(0) - w.x0
              == Approx((w.x1 - w.x0) / (2 * W)).margin(1e-9));
        CHECK(w.y1 - v.y_center(H - 1)
              == Approx((w.y1 - w.y0) / (2 * H)).margin(1e-9));
    }
}



TEST_CASE("PlaneView: the plain path samples the pixel centre", "[planeview]")
{
    for (const ViewCase& c : view_cases()) {
        Built b         = build(c);
        const Window& w = c.window;
        Footprint fp { std::fabs(w.x1 - w.x0) / c.width,
                       std::fabs(w.y1 - w.y0) / c.height, 0 };
        CAPTURE(c.name);
        for (int j = 0; j < c.height; j += 5)
            for (int i = 0; i < c.width; i += 7) {
                double x = w.x0 + (i + 0.5) * (w.x1 - w.x0) / c.width;
                double y = w.y0 + (j + 0.5) * (w.y1 - w.y0) / c.height;
                double T = b.texture->eval2d(x, y, fp);
                CHECK(b.view->plain_T(i, j) == Approx(T).margin(1e-12));
                CHECK(
                    b.view->plain_TR(i, j)
                    == Approx(translucency_plane(T, c.T1, c.D)).margin(1e-11));
            }
    }
}



TEST_CASE("PlaneView: render equals the plain path within 2e-6", "[planeview]")
{
    for (const ViewCase& c : view_cases()) {
        Built b = build(c);
        std::vector<float> T, TR;
        render_full(*b.view, T, TR);
        double worst_T = 0, worst_TR = 0;
        for (int j = 0; j < c.height; ++j)
            for (int i = 0; i < c.width; ++i) {
                size_t k = size_t(j) * c.width + i;
                worst_T  = std::max(worst_T,
                                    std::fabs(T[k] - b.view->plain_T(i, j)));
                worst_TR = std::max(worst_TR,
                                    std::fabs(TR[k] - b.view->plain_TR(i, j)));
            }
        CAPTURE(c.name);
        CHECK(worst_T <= 2e-6);
        CHECK(worst_TR <= 2e-6);
    }
}



TEST_CASE("PlaneView: render equals the plain path for every aa mode and "
          "seed",
          "[planeview]")
{
    for (AAPhase phase :
         { AAPhase::Carson, AAPhase::Filter, AAPhase::Sidebands })
        for (AAMode mode :
             { AAMode::None, AAMode::Truncate, AAMode::Fade, AAMode::Box })
            for (uint64_t seed : { uint64_t(0), uint64_t(2), uint64_t(31337) })
                for (int terms : { 1, 6, 0 }) {
                    ViewCase c;
                    c.name            = "mode sweep";
                    c.params.aa       = mode;
                    c.params.aa_phase = phase;
                    c.params.seed     = seed;
                    c.params.terms    = terms;
                    c.params.offset   = { 0.5 * double(seed % 7), -1.25, 0 };
                    c.width           = 19;
                    c.height          = 11;
                    c.window          = { -0.7, 0.4, 0.9, -0.3 };
                    Built b           = build(c);
                    std::vector<float> T, TR;
                    render_full(*b.view, T, TR);
                    double worst = 0;
                    for (int j = 0; j < c.height; ++j)
                        for (int i = 0; i < c.width; ++i) {
                            size_t k = size_t(j) * c.width + i;
                            worst    = std::max(
                                   { worst,
                                     std::fabs(T[k] - b.view->plain_T(i, j)),
                                     std::fabs(TR[k] - b.view->plain_TR(i, j)) });
                        }
                    CAPTURE(aa_phase_name(phase), aa_mode_name(mode), seed,
                            terms);
                    CHECK(worst <= 2e-6);
                }
}



TEST_CASE("PlaneView: the same window at 3x the resolution samples the same "
          "texture",
          "[planeview]")
{
    // model.md §8: pixel (i, j) at W × H and pixel (3i+1, 3j+1) at 3W × 3H share
    // a centre; with aa none only the band limit could differ, and it does
    // not apply.
    ViewCase c;
    c.params.aa   = AAMode::None;
    c.params.seed = 6;
    c.width       = 13;
    c.height      = 7;
    c.window      = { -0.3, 0.2, 1.1, -0.6 };
    ViewCase fine = c;
    fine.width    = 39;
    fine.height   = 21;
    Built a = build(c), b = build(fine);
    std::vector<float> T, TR, T3, TR3;
    render_full(*a.view, T, TR);
    render_full(*b.view, T3, TR3);
    double worst = 0;
    for (int j = 0; j < c.height; ++j)
        for (int i = 0; i < c.width; ++i)
            worst = std::max(
                worst, double(std::fabs(
                           T[size_t(j) * c.width + i]
                           - T3[size_t(3 * j + 1) * fine.width + 3 * i + 1])));
    CHECK(worst <= 2e-6);
}



TEST_CASE("PlaneView: sub-regions render the same bits as the full image",
          "[planeview]")
{
    for (const ViewCase& c : view_cases()) {
        Built b            = build(c);
        const PlaneView& v = *b.view;
        const int W = c.width, H = c.height;
        std::vector<float> T, TR;
        render_full(v, T, TR);
        CAPTURE(c.name);

        // Tiles of 8 × 5 (ragged at the right and bottom edges), each into
        // its own buffer, copied back.
        std::vector<float> tT(size_t(W) * H, -2.0f), tTR(size_t(W) * H, -2.0f);
        for (int y0 = 0; y0 < H; y0 += 5)
            for (int x0 = 0; x0 < W; x0 += 8) {
                int x1 = std::min(W, x0 + 8), y1 = std::min(H, y0 + 5);
                int tw = x1 - x0;
                std::vector<float> bt(size_t(tw) * (y1 - y0)),
                    btr(size_t(tw) * (y1 - y0));
                v.render(x0, x1, y0, y1, bt.data(), btr.data(), 1, tw);
                for (int j = y0; j < y1; ++j)
                    for (int i = x0; i < x1; ++i) {
                        tT[size_t(j) * W + i] = bt[size_t(j - y0) * tw + i - x0];
                        tTR[size_t(j) * W + i]
                            = btr[size_t(j - y0) * tw + i - x0];
                    }
            }
        CHECK(same_bits(tT, T));
        CHECK(same_bits(tTR, TR));

        // Single rows, written in place in the full-size buffer.
        std::vector<float> rT(size_t(W) * H, -2.0f), rTR(size_t(W) * H, -2.0f);
        for (int j = H - 1; j >= 0; --j)
            v.render(0, W, j, j + 1, &rT[size_t(j) * W], &rTR[size_t(j) * W], 1,
                     W);
        CHECK(same_bits(rT, T));
        CHECK(same_bits(rTR, TR));

        // Single columns and single pixels.
        std::vector<float> cT(size_t(W) * H, -2.0f);
        for (int i = 0; i < W; ++i)
            v.render(i, i + 1, 0, H, &cT[i], nullptr, 1, W);
        CHECK(same_bits(cT, T));
        std::vector<float> pTR(size_t(W) * H, -2.0f);
        for (int j = 0; j < H; j += 3)
            for (int i = 0; i < W; ++i)
                v.render(i, i + 1, j, j + 1, nullptr, &pTR[size_t(j) * W + i],
                         1, W);
        bool pixels_same = true;
        for (int j = 0; j < H; j += 3)
            pixels_same = pixels_same
                          && std::memcmp(&pTR[size_t(j) * W],
                                         &TR[size_t(j) * W], W * sizeof(float))
                                 == 0;
        CHECK(pixels_same);
    }
}



TEST_CASE("PlaneView: strided, interleaved and one-channel output",
          "[planeview]")
{
    for (const ViewCase& c : view_cases()) {
        Built b            = build(c);
        const PlaneView& v = *b.view;
        const int W = c.width, H = c.height;
        std::vector<float> T, TR;
        render_full(v, T, TR);
        CAPTURE(c.name);

        // Interleaved T,TR with one spare float per row: nothing else is
        // written.
        const std::ptrdiff_t ystride = 2 * W + 1;
        std::vector<float> buf(size_t(ystride) * H, 7.0f);
        v.render(0, W, 0, H, &buf[0], &buf[1], 2, ystride);
        std::vector<float> gotT(size_t(W) * H), gotTR(size_t(W) * H);
        bool spare_untouched = true;
        for (int j = 0; j < H; ++j) {
            for (int i = 0; i < W; ++i) {
                gotT[size_t(j) * W + i]  = buf[size_t(j * ystride + 2 * i)];
                gotTR[size_t(j) * W + i] = buf[size_t(j * ystride + 2 * i + 1)];
            }
            spare_untouched = spare_untouched
                              && buf[size_t(j * ystride + 2 * W)] == 7.0f;
        }
        CHECK(same_bits(gotT, T));
        CHECK(same_bits(gotTR, TR));
        CHECK(spare_untouched);

        // Only T, then only TR: the other channel's slots stay untouched.
        std::vector<float> onlyT(size_t(2 * W) * H, 7.0f);
        v.render(0, W, 0, H, onlyT.data(), nullptr, 2, 2 * W);
        std::vector<float> onlyTR(size_t(2 * W) * H, 7.0f);
        v.render(0, W, 0, H, nullptr, onlyTR.data() + 1, 2, 2 * W);
        bool ok = true;
        for (size_t k = 0; k < size_t(W) * H; ++k) {
            ok = ok && std::memcmp(&onlyT[2 * k], &T[k], sizeof(float)) == 0
                 && onlyT[2 * k + 1] == 7.0f
                 && std::memcmp(&onlyTR[2 * k + 1], &TR[k], sizeof(float)) == 0
                 && onlyTR[2 * k] == 7.0f;
        }
        CHECK(ok);

        // A strided sub-region: rows 3..9, columns 5..W-2, into an
        // interleaved tile buffer.
        if (W >= 8 && H >= 10) {
            const int x0 = 5, x1 = W - 2, y0 = 3, y1 = 10, tw = x1 - x0;
            std::vector<float> tile(size_t(2 * tw) * (y1 - y0), 7.0f);
            v.render(x0, x1, y0, y1, &tile[0], &tile[1], 2, 2 * tw);
            bool tile_ok = true;
            for (int j = y0; j < y1; ++j)
                for (int i = x0; i < x1; ++i) {
                    size_t at = size_t((j - y0) * 2 * tw + 2 * (i - x0));
                    size_t k  = size_t(j) * W + i;
                    tile_ok   = tile_ok && std::memcmp(&tile[at], &T[k], 4) == 0
                              && std::memcmp(&tile[at + 1], &TR[k], 4) == 0;
                }
            CHECK(tile_ok);
        }

        // Empty regions write nothing.
        std::vector<float> none(4, 7.0f);
        v.render(3, 3, 0, H, none.data(), none.data() + 1, 2, 2);
        v.render(0, W, 2, 2, none.data(), none.data() + 1, 2, 2);
        CHECK(none == std::vector<float>(4, 7.0f));
    }
}



TEST_CASE("PlaneView: 1, 2 and 4 threads give the same bits", "[planeview]")
{
    for (const ViewCase& c : view_cases()) {
        Built b            = build(c);
        const PlaneView& v = *b.view;
        const int W = c.width, H = c.height;
        std::vector<float> T, TR;
        render_full(v, T, TR);
        CAPTURE(c.name);
        for (int threads : { 1, 2, 4 }) {
            // Thread t renders the bands of 3 rows whose index ≡ t mod n.
            const int band = 3;
            std::vector<float> mT(size_t(W) * H, -3.0f),
                mTR(size_t(W) * H, -3.0f);
            std::vector<std::thread> pool;
            for (int t = 0; t < threads; ++t)
                pool.emplace_back([&, t] {
                    for (int y0 = t * band; y0 < H; y0 += threads * band) {
                        int y1 = std::min(H, y0 + band);
                        v.render(0, W, y0, y1, &mT[size_t(y0) * W],
                                 &mTR[size_t(y0) * W], 1, W);
                    }
                });
            for (auto& th : pool)
                th.join();
            CAPTURE(threads);
            CHECK(same_bits(mT, T));
            CHECK(same_bits(mTR, TR));
        }
    }
}



TEST_CASE("PlaneView: two runs and two builds give the same bits",
          "[planeview]")
{
    for (const ViewCase& c : view_cases()) {
        Built a = build(c), b = build(c);
        std::vector<float> T1, TR1, T2, TR2, T3, TR3;
        render_full(*a.view, T1, TR1);
        render_full(*a.view, T2, TR2);
        render_full(*b.view, T3, TR3);
        CAPTURE(c.name);
        CHECK(same_bits(T1, T2));
        CHECK(same_bits(TR1, TR2));
        CHECK(same_bits(T1, T3));
        CHECK(same_bits(TR1, TR3));
    }
}



TEST_CASE("PlaneView: TR follows eq. 9 from the rendered T", "[planeview]")
{
    ViewCase c;
    c.params.seed = 4;
    c.T1          = 0.3;
    c.D           = 0.2;
    c.window      = { 0, 0, 2, 1 };
    Built b       = build(c);
    std::vector<float> T, TR;
    render_full(*b.view, T, TR);
    double worst = 0;
    int opaque = 0, clear = 0;
    for (size_t k = 0; k < T.size(); ++k) {
        double want = std::min(1.0, std::max(0.0, 1 - (T[k] - 0.3) / 0.2));
        worst       = std::max(worst, std::fabs(TR[k] - want));
        opaque += TR[k] == 0.0f;
        clear += TR[k] == 1.0f;
    }
    CHECK(worst <= 1e-6);
    // the parameters reach both clamps somewhere in the image
    CHECK(opaque > 0);
    CHECK(clear > 0);
}



TEST_CASE("PlaneView: every instruction set gives the same bits, in every "
          "output layout",
          "[planeview]")
{
    // 301 columns: two blocks (256 + 45), chunks of 32 and 8 and single
    // columns; the last case's D puts eq. 9 in double.
    std::vector<ViewCase> cases = view_cases();
    ViewCase wide;
    wide.name = "fade, D 1e31: eq. 9 in double";
    wide.D    = 1e31;
    cases.push_back(wide);
    // Interleaved T,TR; planes; TR alone every third float.
    auto render_layouts = [](const PlaneView& v, std::vector<float>& out) {
        const int W = v.width(), H = v.height();
        const size_t n = size_t(W) * H;
        out.assign(7 * n, -1.0f);
        float* pair = out.data();
        float* T    = pair + 2 * n;
        float* TR   = T + n;
        float* TR3  = TR + n;
        v.render(0, W, 0, H, pair, pair + 1, 2, 2 * std::ptrdiff_t(W));
        v.render(0, W, 0, H, T, TR, 1, W);
        v.render(0, W, 0, H, nullptr, TR3, 3, 3 * std::ptrdiff_t(W));
    };
    for (ViewCase c : cases) {
        c.width  = 301;
        c.height = 5;
        Built b  = build(c);
        b.view->set_isa(PacketIsa::SSE2);
        std::vector<float> base;
        render_layouts(*b.view, base);
        // The layouts hold the same bits.
        const size_t n = size_t(c.width) * c.height;
        auto same      = [&](size_t i, size_t j) {
            return std::memcmp(&base[i], &base[j], sizeof(float)) == 0;
        };
        bool layouts_agree = true;
        for (size_t k = 0; k < n; ++k)
            layouts_agree = layouts_agree && same(2 * k, 2 * n + k)
                            && same(2 * k + 1, 3 * n + k)
                            && same(2 * k + 1, 4 * n + 3 * k);
        CAPTURE(c.name);
        CHECK(layouts_agree);
        for (PacketIsa isa :
             { PacketIsa::AVX2, PacketIsa::AVX512, PacketIsa::Best }) {
            if (!packet_isa_supported(isa))
                continue;
            b.view->set_isa(isa);
            std::vector<float> other;
            render_layouts(*b.view, other);
            CAPTURE(packet_isa_name(isa));
            CHECK(same_bits(base, other));
        }
    }
}



TEST_CASE("PlaneView: aa_ramp=expect is the ramp's expectation at the view's "
          "sigma^2",
          "[planeview]")
{
    // model.md §5.5 on the plane: s² = σ², the variance the weights removed
    // at the view's footprint; aa_widen plays no part.
    for (AAPhase phase : { AAPhase::Filter, AAPhase::Sidebands }) {
        TextureParams p;
        p.aa_phase         = phase;
        p.seed             = 5;
        GardnerTexture tex = *GardnerTexture::Create(p);
        const int W = 23, H = 9;
        PlaneView view(tex, 0.3, 0.25, W, H, Window { 0, 0, 12, 3 }, 12,
                       AARamp::Expect);
        std::vector<float> T(W * H), TR(W * H);
        view.render(0, W, 0, H, T.data(), TR.data(), 1, W);
        const double s2 = tex.removed_variance(view.footprint(), false);
        REQUIRE(s2 > 1e-4);  // the footprint filters: the test can fail
        double worst = 0, moved = 0;
        for (int j = 0; j < H; ++j)
            for (int i = 0; i < W; ++i) {
                double t    = tex.eval2d(view.x_center(i), view.y_center(j),
                                         view.footprint());
                double want = ramp_expectation(t, 0.3, 0.25, s2);
                worst       = std::max(worst, std::fabs(TR[j * W + i] - want));
                moved       = std::max(moved,
                                       std::fabs(want
                                                 - translucency_plane(t, 0.3, 0.25)));
            }
        CAPTURE(aa_phase_name(phase));
        CHECK(worst <= 1e-5);  // revision 3: evaluators agree to 1e-5
        CHECK(moved > 1e-3);
    }
}
