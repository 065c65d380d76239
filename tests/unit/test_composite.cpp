// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The compositor's renderer (tools/gardner-composite): the screen bounds
// that decide which rays test an ellipsoid never miss a hit, the binned
// (culled) render equals the plain one that tests every ellipsoid for every
// ray, and the render does not depend on the thread count.

#include "gardner/scene/json_reader.h"
#include "gardner/scene/render.h"
#include "gardner/scene/scene.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <thread>
#include <vector>

using namespace gardner;
using namespace gardner::scene;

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
        return *Camera::orthographic(pos, fwd, { 0, 0, 1 }, rng.uniform(2, 8),
                                     W, H);
    return *Camera::pinhole(pos, fwd, { 0, 0, 1 }, rng.uniform(20, 100), W, H);
}

Ellipsoid
random_ellipsoid(Rng& rng)
{
    return *Ellipsoid::from_center_radii(
        { rng.uniform(-6, 6), rng.uniform(-3, 12), rng.uniform(-4, 4) },
        { rng.uniform(0.2, 3), rng.uniform(0.2, 3), rng.uniform(0.2, 3) },
        { rng.uniform(0, 360), rng.uniform(0, 360), rng.uniform(0, 360) });
}

}  // namespace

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
                for (double f : { 0.01, 0.5, 0.99 }) {  // sub-pixel samples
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
            bool full = rect.x0 == 0 && rect.x1 == W && rect.y0 == 0
                        && rect.y1 == H;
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
    Camera camera = *Camera::pinhole({ 0, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, 60,
                                     32, 24);
    Ellipsoid e   = *Ellipsoid::from_center_radii({ 0, -5, 0 }, { 1, 1, 1 },
                                                  { 0, 0, 0 });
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
        std::snprintf(buf, sizeof(buf),
                      "%s{\"center\": [%.3f, %.3f, %.3f], \"radii\": [%.3f, "
                      "%.3f, %.3f], \"rotation\": [0, %.1f, %.1f]%s}",
                      k ? "," : "", rng.uniform(-8, 8), rng.uniform(8, 30),
                      rng.uniform(0, 6), rng.uniform(0.5, 3),
                      rng.uniform(0.5, 2), rng.uniform(0.5, 2),
                      rng.uniform(0, 90), rng.uniform(0, 90),
                      k % 7 == 0 ? ", \"t1\": 0.2, \"color\": [1, 0.8, 0.6]"
                                 : "");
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
    std::string err = parse_scene(text, "", scene).message();
    INFO(err);
    REQUIRE(err.empty());
    return scene;
}

std::unique_ptr<Renderer>
make_renderer(const Scene& scene)
{
    Background bg;
    bg.kind    = BackgroundDesc::Kind::Gradient;
    bg.zenith  = { 0.1, 0.2, 0.5 };
    bg.horizon = { 0.5, 0.6, 0.8 };
    std::string err;
    auto r = gardner_test::take(Renderer::Create(scene, bg), &err);
    INFO(err);
    REQUIRE(r);
    return r;
}

}  // namespace

TEST_CASE("the binned render equals the plain render that tests every "
          "ellipsoid for every ray",
          "[composite]")
{
    Scene scene = busy_scene(80, 50);
    auto r      = make_renderer(scene);
    REQUIRE(r->visible_ellipsoids() > 30);
    for (int samples : { 1, 2 }) {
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
    for (int threads : { 2, 3, 7 }) {
        PixelBuffer img;
        o.threads = threads;
        r->render(o, img);
        INFO("threads " << threads);
        CHECK(std::memcmp(img.data(), ref.data(), ref.size() * sizeof(float))
              == 0);
    }
}

TEST_CASE("one render thread is the calling thread", "[composite]")
{
    Scene scene = busy_scene(40, 24);
    auto r      = make_renderer(scene);
    RenderOptions o;
    o.threads = 1;
    std::set<std::thread::id> ids;
    std::vector<int> rows;
    r->render(o, [&](int j, const float*) {
        ids.insert(std::this_thread::get_id());
        rows.push_back(j);
    });
    CHECK(ids == std::set<std::thread::id> { std::this_thread::get_id() });
    // Every row once.
    std::sort(rows.begin(), rows.end());
    REQUIRE(rows.size() == 24);
    for (int j = 0; j < 24; ++j)
        CHECK(rows[size_t(j)] == j);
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
        return parse_scene(text, "", s).message();
    };
    CHECK(error_of("").empty());
    CHECK(error_of(R"(, "comment": "anything")").empty());
    // set_param().message()'s own words after the path, the value as JSON.
    ModelParams p;
    std::string direct = set_param(p, "gain", "1.5").message();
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
    REQUIRE(parse_scene(text, "", s).message().empty());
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

namespace {

/// parse_scene().message() of a minimal scene with `extra` top-level keys.
std::string
scene_error(const std::string& extra, Scene* out = nullptr)
{
    std::string text = R"({"camera": {"position": [0,0,0], "look_at": [0,1,0]},
        "layers": [{"name": "a", "type": "plane", "altitude": 5}])"
                       + extra + "}";
    Scene s;
    std::string err = parse_scene(text, "", s).message();
    if (out)
        *out = s;
    return err;
}

}  // namespace

TEST_CASE("a large scene is read whole, its paths exact", "[composite][scene]")
{
    // That reading is linear in the size is gardner-bench's scene_read
    // rows' to show (docs/benchmarks.md).
    const int n      = 20000;
    std::string text = "{\"e\": [";
    for (int k = 0; k < n; ++k)
        text += std::string(k ? "," : "") + "{\"center\": [" + std::to_string(k)
                + ", 1, 2], \"radii\": [1, 1, 1]}";
    text += "]}";
    Json j = parse_json(text);
    REQUIRE(j["e"].size() == size_t(n));
    CHECK(j["e"][n - 1]["center"][0].get<int>() == n - 1);
    // The paths the parser names are still exact, deep in a large document.
    text.insert(text.size() - 3, ", \"radii\": 2");
    CHECK_THROWS_WITH(parse_json(text),
                      "e[" + std::to_string(n - 1)
                          + "].radii: key given twice; each key may appear "
                            "once");
}

TEST_CASE("the sun's direction is normalised whatever its scale",
          "[composite][scene]")
{
    const double h = std::sqrt(0.5);
    for (const char* d : { "[1e200, 0, 1e200]", "[1e-200, 0, 1e-200]",
                           "[1.7e308, 0, 1.7e308]", "[5e-324, 0, 5e-324]" }) {
        Scene s;
        INFO(d);
        REQUIRE(
            scene_error(std::string(", \"sun\": {\"direction\": ") + d + "}", &s)
                .empty());
        CHECK(s.sun.direction.x == Approx(h).epsilon(1e-15));
        CHECK(s.sun.direction.y == 0);
        CHECK(s.sun.direction.z == Approx(h).epsilon(1e-15));
    }
    CHECK(scene_error(R"(, "sun": {"direction": [0, 0, 0]})")
          == "sun.direction: expected a non-zero vector [x, y, z] towards "
             "the sun");
    // azimuth and elevation each default (0 and 45).
    Scene s;
    REQUIRE(scene_error(R"(, "sun": {"elevation": -90})", &s).empty());
    CHECK(s.sun.direction.x == 0);
    CHECK(s.sun.direction.y == Approx(0).margin(1e-15));
    CHECK(s.sun.direction.z == -1);
    REQUIRE(scene_error(R"(, "sun": {"azimuth": 90})", &s).empty());
    CHECK(s.sun.direction.x == Approx(h).epsilon(1e-15));
    CHECK(s.sun.direction.y == Approx(0).margin(1e-15));
    CHECK(s.sun.direction.z == Approx(h).epsilon(1e-15));
}

TEST_CASE("colours that would make the image infinite are refused",
          "[composite][scene]")
{
    CHECK(scene_error(R"(, "background": {"color": [1e308, 1e308, 1e308]})")
          == "background.color: expected [r, g, b] or [r, g, b, a] with r, "
             "g, b in [0, 65504] and a in [0, 1], got [1e+308,1e+308,1e+308]");
    CHECK(scene_error(R"(, "background": {"color": [65504, 0, 0]})").empty());
    CHECK(scene_error(
              R"(, "background": {"gradient": {"zenith": [1e300, 0, 0]}})")
          == "background.gradient.zenith: expected three numbers [r, g, b] "
             "in [0, 65504], got [1e+300,0,0]");
    CHECK(
        scene_error(R"(, "sun": {"color": [1e200, 1, 1], "intensity": 1e200})")
        == "sun.intensity: the sun's color × intensity is more than "
           "65504 (the largest half float); lower one of them");
    CHECK(scene_error(R"(, "sun": {"color": [65504, 1, 1]})").empty());
}

TEST_CASE("model keys take their JSON type", "[composite][scene]")
{
    CHECK(scene_error(R"(, "comment": {"keyframes": "x"})").empty());
    auto layer_error = [](const std::string& keys) {
        std::string text = R"({"camera": {"position": [0,0,0],
            "look_at": [0,1,0]}, "layers": [{"name": "a", "type": "plane",
            "altitude": 5)" + keys
                           + "}]}";
        Scene s;
        return parse_scene(text, "", s).message();
    };
    CHECK(layer_error(R"(, "fx": [1])")
          == "layers[0].fx: expected a single value, not an array, got [1]");
    CHECK(layer_error(R"(, "color": "1,1,1")")
          == "layers[0].color: expected an array of 3 numbers, got "
             "\"1,1,1\"");
    CHECK(layer_error(R"(, "wind": 2)")
          == "layers[0].wind: expected an array of 3 numbers, got 2");
    CHECK(layer_error(R"(, "color": [1, 0.5, 1], "wind": [1, 2, 3])").empty());
}

TEST_CASE("names with a NUL are refused, not cut short", "[composite][scene]")
{
    CHECK(scene_error(R"(, "background": {"image": "a.exr\u0000b"})")
          == "background.image: expected a string without \\u0000, got "
             "\"a.exr\\u0000b\"");
}

TEST_CASE("a scene file is read only when it can be, with the reason",
          "[composite][scene]")
{
    std::string text, base;
    CHECK(read_scene_file("/nonexistent/scene.json", text, base).message()
          == "cannot read the scene file: No such file or directory");
    CHECK(read_scene_file("/", text, base).message()
          == "is a folder; expected a JSON scene file");
    CHECK(read_scene_file("/dev/zero", text, base).message()
          == "is not a regular file (a device or socket); expected a JSON "
             "scene file, a FIFO or - for standard input");
}

namespace {

/// Every look that changes how a hit is shaded, over the busy scene's
/// kind of sky: a turned plane, the ground, haze, and ellipsoids with
/// shadows, turned textures, overrides (three materials) and `aa_widen`;
/// `aa` and `aa_phase` as given for every layer.
Scene
look_scene(int W, int H, const std::string& aa)
{
    std::string ellipsoids;
    Rng rng(11);
    for (int k = 0; k < 40; ++k) {
        char buf[256];
        std::snprintf(buf, sizeof(buf),
                      "%s{\"center\": [%.3f, %.3f, %.3f], \"radii\": [%.3f, "
                      "%.3f, %.3f], \"texture_rotation\": [%.1f, 20, 35]%s}",
                      k ? "," : "", rng.uniform(-8, 8), rng.uniform(8, 30),
                      rng.uniform(1, 6), rng.uniform(0.5, 3),
                      rng.uniform(0.5, 2), rng.uniform(0.5, 2),
                      rng.uniform(0, 90),
                      k % 5 == 0   ? ", \"t1\": 0.2"
                      : k % 7 == 0 ? ", \"color\": [1, 0.8, 0.6]"
                                   : "");
        ellipsoids += buf;
    }
    std::string text = R"({
        "camera": {"position": [0, 0, 2], "heading": 0, "pitch": 4,
                   "vfov": 60, "resolution": [)"
                       + std::to_string(W) + "," + std::to_string(H) + R"(]},
        "sun": {"azimuth": 200, "elevation": 30},
        "haze": {"visibility": 40, "color": [0.7, 0.75, 0.8]},
        "layers": [
            {"name": "sky", "type": "plane", "altitude": 12, "fx": 0.2,
             "fy": 0.3, "seed": 4, "texture_rotation": 30)"
                       + aa + R"(},
            {"name": "floor", "type": "ground", "fx": 0.5, "fy": 0.5,
             "seed": 2)"
                       + aa + R"(},
            {"name": "puffs", "type": "ellipsoids", "fx": 0.7, "fy": 0.7,
             "seed": 9, "t1": 0.05, "terms": "auto", "aa_widen": 4,
             "shadow_density": 0.4)"
                       + aa + R"(, "ellipsoids": [)" + ellipsoids + "]}]}";
    Scene scene;
    std::string err = parse_scene(text, "", scene).message();
    INFO(err);
    REQUIRE(err.empty());
    return scene;
}

/// Renders `r` with and without packets, the packet one on `threads`.
void
render_both(const Renderer& r, int samples, int threads, PixelBuffer& packets,
            PixelBuffer& plain)
{
    RenderOptions o;
    o.samples = samples;
    o.threads = threads;
    r.render(o, packets);
    o.packets = false;
    o.threads = 1;
    r.render(o, plain);
    REQUIRE(packets.size() == plain.size());
}

}  // namespace

TEST_CASE("the packet render equals the per-sample render bit for bit where "
          "the packet evaluator does",
          "[composite]")
{
    // aa=fade and aa_phase=carson: the packet evaluator's T is eval2d()'s
    // and eval3d()'s bit for bit, so every channel of every pixel is.
    for (const char* aa :
         { R"(, "aa": "fade")", R"(, "aa_phase": "carson")" }) {
        auto r = make_renderer(look_scene(64, 40, aa));
        for (int samples : { 1, 2 }) {
            PixelBuffer packets, plain;
            render_both(*r, samples, 2, packets, plain);
            size_t differ = 0;
            for (size_t k = 0; k < plain.size(); ++k)
                differ += std::memcmp(&packets[k], &plain[k], sizeof(float))
                          != 0;
            INFO(aa << ", samples " << samples);
            CHECK(differ == 0);
        }
    }
}

TEST_CASE("the packet render equals the per-sample render within "
          "kPacketTolerance under aa=box, aa_phase=filter",
          "[composite]")
{
    // T within 1e-14 moves a channel (colour, alpha and haze are smooth in
    // T, with derivatives of order 1) by far less than a float's half
    // ulp, so each float is the plain one or its neighbour.
    auto r = make_renderer(look_scene(64, 40, ""));
    for (int samples : { 1, 3 }) {
        PixelBuffer packets, plain;
        render_both(*r, samples, 3, packets, plain);
        size_t beyond = 0, shaded = 0;
        for (size_t k = 0; k < plain.size(); ++k) {
            float a = packets[k], b = plain[k];
            bool near = a == b || a == std::nextafter(b, HUGE_VALF)
                        || a == std::nextafter(b, -HUGE_VALF);
            beyond += !near;
            shaded += b != 0;
        }
        INFO("samples " << samples);
        CHECK(beyond == 0);
        CHECK(shaded > plain.size() / 2);  // the scene is not empty
    }
}

TEST_CASE("revision 3's keys: the packet render equals the per-sample render, "
          "and aa_ramp=expect changes the translucency",
          "[composite]")
{
    // aa_phase=sidebands takes the per-sample path in packets, so the two
    // renders agree bit for bit; aa_ramp=expect (model.md §5.5, with g's
    // change per pixel step on the ellipsoids) is not aa_ramp=widen's.
    const char* r3 = R"(, "aa_phase": "sidebands", "aa_ramp": "expect")";
    auto r         = make_renderer(look_scene(48, 30, r3));
    PixelBuffer packets, plain;
    render_both(*r, 1, 2, packets, plain);
    size_t differ = 0;
    for (size_t k = 0; k < plain.size(); ++k)
        differ += std::memcmp(&packets[k], &plain[k], sizeof(float)) != 0;
    CHECK(differ == 0);
    auto widen = make_renderer(
        look_scene(48, 30, R"(, "aa_phase": "sidebands", "aa_ramp": "widen")"));
    PixelBuffer other;
    RenderOptions o;
    widen->render(o, other);
    REQUIRE(other.size() == plain.size());
    double moved = 0;
    for (size_t k = 0; k < plain.size(); ++k)
        moved = std::max(moved, double(std::fabs(other[k] - plain[k])));
    CHECK(moved > 1e-3);
}
