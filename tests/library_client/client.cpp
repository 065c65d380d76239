// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The library's example program, built against an installed tree
// (tests/e2e/test_library_install.py).  docs/api.md quotes its marked
// regions, `// [api.md NAME]` to `// [api.md end]`, and test_api_page
// holds the page's code to them.
//
//   client [key=value ...] X Y
//       T (eq. 3) at world (X, Y), unfiltered
//   client --footprint DX,DY [key=value ...] X Y
//       T under a DX x DY footprint: the antialiased sample (model.md §5)
//   client --plane WxH [key=value ...]
//       a W x H plane view of the window 0,0,W/H,1 (model.md §8), as the
//       plug-in's default: "W H", then "T TR" per pixel, row by row
//   client --scene SCENE.json I J
//       pixel (I, J) of a scene rendered by the scene library, as
//       gardner-composite renders it: "R G B A"
//   client --version
//       the library's gardner::version()
//
// Every value is printed with 17 digits; the keys are model keys.
#include <gardner/params.h>
#include <gardner/plane_view.h>
#include <gardner/scene/render.h>
#include <gardner/scene/scene.h>
#include <gardner/shading.h>
#include <gardner/texture.h>
#include <gardner/version.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

/// The model's keys, key=value each, into `params`; false, having said
/// why, on a bad one.
bool
read_keys(int argc, char** argv, gardner::ModelParams& params)
{
    for (int i = 0; i < argc; ++i) {
        std::string kv    = argv[i];
        size_t eq         = kv.find('=');
        std::string key   = kv.substr(0, eq);
        std::string value = eq == std::string::npos ? "" : kv.substr(eq + 1);
        // [api.md keys]
        // A key as the plug-in and a scene read it; the message names it:
        // "key 'gain': '2' is out of range; expected a number in (0, 1)".
        gardner::Status s = gardner::set_param(params, key, value);
        if (!s.ok()) {
            std::fprintf(stderr, "client: %s\n", s.message().c_str());
            return false;
        }
        // [api.md end]
    }
    return true;
}

/// The texture of `params`, or nothing, having said why.
std::optional<gardner::GardnerTexture>
make_texture(const gardner::ModelParams& params)
{
    // [api.md texture]
    gardner::Expected<gardner::GardnerTexture> tex
        = gardner::GardnerTexture::Create(params.texture);
    if (!tex) {
        std::fprintf(stderr, "client: %s\n", tex.status().message().c_str());
        return std::nullopt;
    }
    // [api.md end]
    return std::move(*tex);
}

void
print_point(const gardner::GardnerTexture& tex, double X, double Y)
{
    // [api.md point]
    // T at world (X, Y) on the plane, the series unfiltered (an empty
    // footprint): eq. 3 exactly.
    double T = tex.eval2d(X, Y, gardner::Footprint());
    // [api.md end]
    std::printf("%.17g\n", T);
}

void
print_footprint(const gardner::GardnerTexture& tex, double X, double Y,
                double dx, double dy)
{
    // [api.md footprint]
    // The sample of a pixel that covers dx x dy world units: each term is
    // weighted against the footprint as the `aa` key says (model.md §5),
    // so the sample is band-limited at any scale.
    gardner::Footprint fp(dx, dy, 0);
    double T = tex.eval2d(X, Y, fp);
    // [api.md end]
    std::printf("%.17g\n", T);
}

void
print_plane(const gardner::GardnerTexture& tex,
            const gardner::ModelParams& params, int W, int H)
{
    // [api.md plane]
    // A W x H image of the part of the plane `window` covers: T (eq. 3)
    // and the translucency TR (eq. 9) of every pixel, filtered against
    // the pixel's footprint, into two buffers (strides in floats).
    gardner::Window window { 0, 0, double(W) / H, 1 };
    double T1 = gardner::resolve_t1(params.texture, params.translucency);
    gardner::PlaneView view(tex, T1, params.translucency.d, W, H, window,
                            params.translucency.aa_widen,
                            params.translucency.aa_ramp);
    std::vector<float> T(size_t(W) * H), TR(size_t(W) * H);
    view.render(0, W, 0, H, T.data(), TR.data(), 1, W);
    // [api.md end]
    std::printf("%d %d\n", W, H);
    for (size_t k = 0; k < T.size(); ++k)
        std::printf("%.17g %.17g\n", double(T[k]), double(TR[k]));
}

// [api.md scene]
// A scene file rendered as gardner-composite renders it, by the scene
// library (gardner::scene, headers gardner/scene/): one pixel's R, G, B, A.
bool
print_scene_pixel(const char* path, int i, int j)
{
    gardner::scene::Scene scene;
    gardner::Status s = gardner::scene::load_scene_file(path, scene);
    std::unique_ptr<gardner::scene::Renderer> renderer;
    if (s.ok()) {
        // A colour background, premultiplied (a plate or a gradient in a
        // colour space is the program's to convert).
        gardner::scene::Background background;
        const glm::dvec4& c = scene.background.color;
        background.color    = glm::dvec4(glm::dvec3(c) * c.a, c.a);
        auto made = gardner::scene::Renderer::Create(scene, background);
        if (made)
            renderer = std::move(*made);
        s = made.status();
    }
    if (!renderer) {
        std::fprintf(stderr, "client: %s: %s\n", path, s.message().c_str());
        return false;
    }
    gardner::scene::RenderOptions options;
    options.region = { i, i + 1, j, j + 1 };  // just this pixel
    gardner::scene::PixelBuffer pixels;       // R, G, B, A, each layer's, Z
    renderer->render(options, pixels);
    std::printf("%.9g %.9g %.9g %.9g\n", pixels[0], pixels[1], pixels[2],
                pixels[3]);
    return true;
}
// [api.md end]

int
usage()
{
    std::fprintf(stderr, "usage: client [key=value ...] X Y\n"
                         "       client --footprint DX,DY [key=value ...] X Y\n"
                         "       client --plane WxH [key=value ...]\n"
                         "       client --scene SCENE.json I J\n");
    return 2;
}

}  // namespace

int
main(int argc, char** argv)
{
    std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "--version" && argc == 2) {
        std::printf("%s\n", gardner::version());
        return 0;
    }
    if (mode == "--scene") {
        if (argc != 5)
            return usage();
        return print_scene_pixel(argv[2], std::atoi(argv[3]),
                                 std::atoi(argv[4]))
                   ? 0
                   : 1;
    }
    int first = 1;
    double dx = 0, dy = 0;
    int W = 0, H = 0;
    if (mode == "--footprint") {
        if (argc < 3 || std::sscanf(argv[2], "%lf,%lf", &dx, &dy) != 2)
            return usage();
        first = 3;
    } else if (mode == "--plane") {
        if (argc < 3 || std::sscanf(argv[2], "%dx%d", &W, &H) != 2 || W < 1
            || H < 1)
            return usage();
        first = 3;
    }
    const bool plane = mode == "--plane";
    const int nkeys  = argc - first - (plane ? 0 : 2);
    if (nkeys < 0)
        return usage();
    gardner::ModelParams params;
    if (!read_keys(nkeys, argv + first, params))
        return 1;
    std::optional<gardner::GardnerTexture> tex = make_texture(params);
    if (!tex)
        return 1;
    if (plane) {
        print_plane(*tex, params, W, H);
        return 0;
    }
    double X = std::strtod(argv[argc - 2], nullptr);
    double Y = std::strtod(argv[argc - 1], nullptr);
    if (mode == "--footprint")
        print_footprint(*tex, X, Y, dx, dy);
    else
        print_point(*tex, X, Y);
    return 0;
}
