// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The compositor's renderer (tools/gardner-composite): the screen bounds
// that decide which rays test an ellipsoid never miss a hit, the binned
// (culled) render equals the plain one that tests every ellipsoid for every
// ray, and the render does not depend on the thread count.

#include "render.h"
#include "scene.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace gardner;
using namespace gardner::composite;

namespace {

/// splitmix64: a portable, deterministic source of test values.
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed)
        : s(seed)
    {
    }
    double uniform(double lo = 0, double hi = 1)
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z          = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z          = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z          = z ^ (z >> 31);
        return lo + (hi - lo) * double(z >> 11) / 9007199254740992.0;
    }
};

Camera
random_camera(Rng& rng, bool ortho, int W, int H)
{
    glm::dvec3 pos(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-1, 1));
    glm::dvec3 fwd(rng.uniform(-0.5, 0.5), 1, rng.uniform(-0.4, 0.4));
    if (ortho)
        return *Camera::orthographic(pos, fwd, {0, 0, 1}, rng.uniform(2, 8), W,
                                     H);
    return *Camera::pinhole(pos, fwd, {0, 0, 1}, rng.uniform(20, 100), W, H);
}

Ellipsoid
random_ellipsoid(Rng& rng)
{
    return *Ellipsoid::from_center_radii(
        {rng.uniform(-6, 6), rng.uniform(-3, 12), rng.uniform(-4, 4)},
        {rng.uniform(0.2, 3), rng.uniform(0.2, 3), rng.uniform(0.2, 3)},
        {rng.uniform(0, 360), rng.uniform(0, 360), rng.uniform(0, 360)});
}

} // namespace

TEST_CASE("screen_bounds holds every pixel whose ray meets the ellipsoid",
          "[composite]")
{
    const int W = 64, H = 40;
    Rng rng(42);
    int tested = 0, with_hits = 0, partly_behind = 0, tight = 0;
    for (int trial = 0; trial < 400; ++trial) {
        bool ortho     = trial % 4 == 3;
        Camera camera  = random_camera(rng, ortho, W, H);
        Ellipsoid e    = random_ellipsoid(rng);
        PixelRect rect = screen_bounds(e, camera);
        int x0 = W, x1 = -1, y0 = H, y1 = -1;
        for (int j = 0; j < H; ++j)
            for (int i = 0; i < W; ++i)
                for (double f : {0.01, 0.5, 0.99}) { // sub-pixel samples
                    Ray r = camera.generate_ray(i + f, j + 1 - f);
                    if (!e.intersect(r.o, r.d))
                        continue;
                    x0 = std::min(x0, i), x1 = std::max(x1, i);
                    y0 = std::min(y0, j), y1 = std::max(y1, j);
                    INFO("trial " << trial << " pixel " << i << "," << j);
                    REQUIRE(i >= rect.x0);
                    REQUIRE(i < rect.x1);
                    REQUIRE(j >= rect.y0);
                    REQUIRE(j < rect.y1);
                }
        ++tested;
        if (x1 >= 0) {
            ++with_hits;
            bool full
                = rect.x0 == 0 && rect.x1 == W && rect.y0 == 0 && rect.y1 == H;
            partly_behind += full;
            // Tight where the silhouette is bounded: one pixel of margin,
            // one of rounding and one for the silhouette's slivers that the
            // three samples per pixel above miss, on each side.  (Orthographic
            // rays start on the image plane, so what lies behind it is in the
            // bounds but never hit.  A silhouette cut by the frame is bounded
            // whole, so only those wholly inside it are tight against their
            // hits.)
            bool inside = x0 > 0 && x1 < W - 1 && y0 > 0 && y1 < H - 1;
            if (!full && !ortho && inside) {
                ++tight;
                INFO("trial "
                     << trial << " hits x " << x0 << ".." << x1 << " y " << y0
                     << ".." << y1 << " rect " << rect.x0 << ".." << rect.x1
                     << " " << rect.y0 << ".." << rect.y1 << " centre "
                     << e.center().x << "," << e.center().y << ","
                     << e.center().z << " extent " << e.half_extent().x << ","
                     << e.half_extent().y << "," << e.half_extent().z << " eye "
                     << camera.position().x << "," << camera.position().y << ","
                     << camera.position().z);
                CHECK(rect.x0 >= x0 - 3);
                CHECK(rect.x1 <= x1 + 4);
                CHECK(rect.y0 >= y0 - 3);
                CHECK(rect.y1 <= y1 + 4);
            }
        }
    }
    CHECK(tested == 400);
    CHECK(with_hits > 100);
    CHECK(tight > 20);
    CHECK(partly_behind > 0);
}

TEST_CASE("screen_bounds: an ellipsoid wholly behind the camera is empty",
          "[composite]")
{
    Camera camera
        = *Camera::pinhole({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, 60, 32, 24);
    Ellipsoid e
        = *Ellipsoid::from_center_radii({0, -5, 0}, {1, 1, 1}, {0, 0, 0});
    CHECK(screen_bounds(e, camera).empty());
}

namespace {

/// A scene of many overlapping ellipsoids over a plane, parsed like a file.
Scene
busy_scene(int W, int H)
{
    std::string ellipsoids;
    Rng rng(7);
    for (int k = 0; k < 60; ++k) {
        char buf[256];
        std::snprintf(
            buf, sizeof(buf),
            "%s{\"center\": [%.3f, %.3f, %.3f], \"radii\": [%.3f, "
            "%.3f, %.3f], \"rotation\": [0, %.1f, %.1f]%s}",
            k ? "," : "", rng.uniform(-8, 8), rng.uniform(8, 30),
            rng.uniform(0, 6), rng.uniform(0.5, 3), rng.uniform(0.5, 2),
            rng.uniform(0.5, 2), rng.uniform(0, 90), rng.uniform(0, 90),
            k % 7 == 0 ? ", \"t1\": 0.2, \"color\": [1, 0.8, 0.6]" : "");
        ellipsoids += buf;
    }
    std::string text = R"({
        "camera": {"position": [0, 0, 0], "heading": 0, "pitch": 8,
                   "vfov": 60, "resolution": [)"
                       + std::to_string(W) + "," + std::to_string(H) + R"(]},
        "sun": {"azimuth": 200, "elevation": 30},
        "layers": [
            {"name": "sky", "type": "plane", "altitude": 12, "fx": 0.2,
             "fy": 0.3, "seed": 4},
            {"name": "puffs", "type": "ellipsoids", "fx": 0.7, "fy": 0.7,
             "seed": 9, "t1": 0.05, "terms": "auto",
             "ellipsoids": [)"
                       + ellipsoids + "]}]}";
    Scene scene;
    std::string err = parse_scene(text, "", scene);
    INFO(err);
    REQUIRE(err.empty());
    return scene;
}

std::unique_ptr<Renderer>
make_renderer(const Scene& scene)
{
    Background bg;
    bg.kind    = BackgroundDesc::Kind::Gradient;
    bg.zenith  = {0.1, 0.2, 0.5};
    bg.horizon = {0.5, 0.6, 0.8};
    std::string err;
    auto r = Renderer::Create(scene, bg, &err);
    INFO(err);
    REQUIRE(r);
    return r;
}

} // namespace

TEST_CASE("the binned render equals the plain render that tests every "
          "ellipsoid for every ray",
          "[composite]")
{
    Scene scene = busy_scene(80, 50);
    auto r      = make_renderer(scene);
    REQUIRE(r->visible_ellipsoids() > 30);
    for (int samples : {1, 2}) {
        PixelBuffer binned, plain;
        RenderOptions o;
        o.samples = samples;
        r->render(o, binned);
        o.cull = false;
        r->render(o, plain);
        REQUIRE(binned.size() == plain.size());
        size_t differ = 0;
        for (size_t k = 0; k < binned.size(); ++k)
            differ += std::memcmp(&binned[k], &plain[k], sizeof(float)) != 0;
        INFO("samples " << samples);
        CHECK(differ == 0);
    }
}

TEST_CASE("the render does not depend on the thread count", "[composite]")
{
    Scene scene = busy_scene(72, 40);
    auto r      = make_renderer(scene);
    PixelBuffer ref;
    RenderOptions o;
    o.threads = 1;
    r->render(o, ref);
    for (int threads : {2, 3, 7}) {
        PixelBuffer img;
        o.threads = threads;
        r->render(o, img);
        INFO("threads " << threads);
        CHECK(std::memcmp(img.data(), ref.data(), ref.size() * sizeof(float))
              == 0);
    }
}

TEST_CASE("scene model keys go through set_param, named by JSON path",
          "[composite][scene]")
{
    auto error_of = [](const std::string& layer_keys) {
        std::string text = R"({"camera": {"position": [0,0,0],
            "look_at": [0,1,0]}, "layers": [{"name": "a", "type": "plane",
            "altitude": 5)" + layer_keys
                           + "}]}";
        Scene s;
        return parse_scene(text, "", s);
    };
    CHECK(error_of("").empty());
    CHECK(error_of(R"(, "comment": "anything")").empty());
    // set_param()'s own words after the path, the value as JSON.
    ModelParams p;
    std::string direct = set_param(p, "gain", "1.5");
    REQUIRE(direct.rfind("key 'gain': '1.5' ", 0) == 0);
    CHECK(error_of(R"(, "gain": 1.5)")
          == "layers[0].gain: 1.5 " + direct.substr(18));
    CHECK(error_of(R"(, "terms": "auto", "t0": "auto", "aa": "box")").empty());
    CHECK(error_of(R"(, "seed": 18446744073709551615)").empty());
    CHECK(error_of(R"(, "seed": 1.5)").find("layers[0].seed:") == 0);
    CHECK(error_of(R"(, "fx": "2")").find("not the string")
          != std::string::npos);
    CHECK(error_of(R"(, "offset": ["1", 2, 3])").find("layers[0].offset:")
          == 0);
    CHECK(error_of(R"(, "t1": 0.1, "t1": 0.2)")
          == "layers[0].t1: key given twice; each key may appear once");
}

TEST_CASE("ellipsoids inherit the layer's keys and override them",
          "[composite][scene]")
{
    std::string text = R"({"camera": {"position": [0,0,0], "look_at": [0,1,0]},
        "layers": [{"name": "a", "type": "ellipsoids", "gain": 0.5, "t2": 0.6,
        "ellipsoids": [{"center": [0,5,0], "radii": [1,1,1]},
                       {"center": [0,6,0], "radii": [1,2,1], "gain": 0.25},
                       {"q": [1,1,1,0,0,0,0,-14,0,48]}]}]})";
    Scene s;
    REQUIRE(parse_scene(text, "", s).empty());
    const LayerDesc& l = s.layers[0];
    REQUIRE(l.ellipsoids.size() == 3);
    CHECK(!l.ellipsoids[0].has_overrides);
    CHECK(l.ellipsoids[0].params.texture.gain == 0.5);
    CHECK(l.ellipsoids[1].has_overrides);
    CHECK(l.ellipsoids[1].params.texture.gain == 0.25);
    CHECK(l.ellipsoids[1].params.translucency.t2 == 0.6);
    // q: x² + y² + z² - 14y + 48 = 0 is the unit... radius-1 sphere at y=7.
    CHECK(l.ellipsoids[2].ellipsoid.center().y == Approx(7));
    CHECK(l.ellipsoids[2].ellipsoid.half_extent().x == Approx(1));
}
