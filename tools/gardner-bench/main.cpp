// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner-bench: how fast the plane view is generated, against the paths
/// a user would otherwise take, measured in the same run.
///
///   gardner-bench [--res WxH] [--terms N] [--repeat N]
///
/// Cases, each on one thread over the same W×H pixel grid:
///   bulk     PlaneView::render, the separable bulk evaluator (T and TR)
///   plain    GardnerTexture::eval2d per pixel, the plain path (T and TR)
///   libnoise libnoise's Perlin fBm with as many octaves as `terms`
///            (persistence 0.707, lacunarity 2: the same spectrum falloff),
///            when the build found libnoise
/// Each case runs `repeat` times; the fastest run is reported, with the
/// ratio of its time to the bulk path's.

#include "gardner/planeview.h"
#include "gardner/shading.h"
#include "gardner/texture.h"

#ifdef GARDNER_HAVE_LIBNOISE
#    include <libnoise/noise.h>
#endif

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace {

double
best_seconds(int repeat, const std::function<void()>& run)
{
    double best = 1e300;
    for (int r = 0; r < repeat; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        run();
        auto t1 = std::chrono::steady_clock::now();
        best    = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    }
    return best;
}

[[noreturn]] void
usage(const char* why)
{
    std::fprintf(stderr,
                 "gardner-bench: %s\n"
                 "usage: gardner-bench [--res WxH] [--terms N] [--repeat N]\n",
                 why);
    std::exit(2);
}

}  // namespace



int
main(int argc, char** argv)
{
    int width = 2048, height = 1024, repeat = 3;
    gardner::ModelParams params;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (i + 1 >= argc)
            usage(("missing value after " + a).c_str());
        std::string v = argv[++i];
        if (a == "--res") {
            if (std::sscanf(v.c_str(), "%dx%d", &width, &height) != 2
                || width < 1 || height < 1)
                usage("--res expects WxH with W, H >= 1");
        } else if (a == "--repeat") {
            repeat = std::atoi(v.c_str());
            if (repeat < 1)
                usage("--repeat expects an integer >= 1");
        } else if (a == "--terms") {
            std::string err = gardner::set_param(params, "terms", v);
            if (!err.empty())
                usage(err.c_str());
        } else
            usage(("unknown option " + a).c_str());
    }

    std::string err;
    auto tex = gardner::GardnerTexture::Create(params.texture, &err);
    if (!tex)
        usage(err.c_str());
    gardner::Window window { 0, 0, double(width) / height, 1 };
    gardner::PlaneView view(*tex, params.translucency.t1, params.translucency.d,
                            width, height, window);
    std::vector<float> buf(size_t(width) * height * 2);
    double checksum = 0;

    std::printf("gardner-bench: %dx%d pixels, terms=%s, best of %d\n", width,
                height, params.texture.terms ? std::to_string(params.texture.terms).c_str() : "auto",
                repeat);
    std::printf("%-10s %10s %10s %10s\n", "case", "ms", "Mpix/s", "x bulk");

    double t_bulk = best_seconds(repeat, [&] {
        view.render(0, width, 0, height, buf.data(), buf.data() + 1, 2,
                    2 * ptrdiff_t(width));
    });
    checksum += buf[buf.size() / 3];
    auto report = [&](const char* name, double t) {
        std::printf("%-10s %10.1f %10.2f %10.2f\n", name, t * 1e3,
                    double(width) * height / t * 1e-6, t / t_bulk);
    };
    report("bulk", t_bulk);

    double t_plain = best_seconds(repeat, [&] {
        for (int j = 0; j < height; ++j)
            for (int i = 0; i < width; ++i) {
                size_t k   = (size_t(j) * width + i) * 2;
                buf[k]     = float(view.plain_T(i, j));
                buf[k + 1] = float(gardner::translucency_plane(
                    buf[k], params.translucency.t1, params.translucency.d));
            }
    });
    checksum += buf[buf.size() / 3];
    report("plain", t_plain);

#ifdef GARDNER_HAVE_LIBNOISE
    noise::module::Perlin perlin;
    perlin.SetOctaveCount(params.texture.terms ? params.texture.terms : 16);
    perlin.SetPersistence(0.707);
    perlin.SetLacunarity(2.0);
    perlin.SetFrequency(1.0);
    double t_noise = best_seconds(repeat, [&] {
        for (int j = 0; j < height; ++j)
            for (int i = 0; i < width; ++i)
                buf[(size_t(j) * width + i) * 2] = float(
                    perlin.GetValue(view.x_center(i), view.y_center(j), 0.0));
    });
    checksum += buf[buf.size() / 3];
    report("libnoise", t_noise);
#else
    std::printf("%-10s (not built: libnoise-dev was not found)\n", "libnoise");
#endif
    // Printed so that no case can be optimised away.
    std::printf("checksum %.6f\n", checksum);
    return 0;
}
