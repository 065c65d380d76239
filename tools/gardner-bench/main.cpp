// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner-bench: how fast the plane view is generated, against the paths
/// a user would otherwise take, measured in the same run.
///
///   gardner-bench [--res WxH] [--terms N] [--repeat N] [--isa NAME]
///
/// Cases, each on one thread over the same W×H pixel grid:
///   bulk     PlaneView::render, the separable bulk evaluator (T and TR),
///            its per-pixel sums on the instruction set `--isa` ...
///   bulk-sse2 ... and on SSE2, what a baseline x86-64 build runs without
///            run-time dispatch (same bits; not run with `--isa sse2`)
///   plugin1  the same image (`gardner:res=WxH:tile=none`, T and TR as
///            float) read whole through ImageInput::read_image() from the
///            gardner.imageio plug-in, in-process, on 1 thread (the
///            ImageInput's "threads" attribute) ...
///   plugin2  ... and on 2 threads; both when OIIO_LIBRARY_PATH reaches
///            the plug-in
///   plain    GardnerTexture::eval2d per pixel, the plain path (T and TR)
///   packet   the same pixels as `plain` through the packet evaluator
///            (GardnerTexture::eval2d_packet), a row at a time, on the
///            instruction set `--isa` (sse2, avx2, avx512f; default the
///            best this CPU runs)
///   sky      SkyView::render, the plug-in's `view=sky` with its default
///            camera (pitch 15, fov 60, altitude 10), T and TR, each row's
///            hits in packets (GardnerTexture::eval2d_packet) ...
///   skyplain ... and SkyView::render_plain, eval2d per pixel; both with
///            the model's aa_widen, so with the removed variance
///   composite1 gardner-composite's render of `--scene` (default
///            tools/scenes/bench500.json, 500 ellipsoids over sky planes) at
///            --res, packets, on 1 thread (no file written) ...
///   composite2 ... on 2 threads
///   compositeplain ... on 1 thread, every texture sample by eval2d/eval3d
///   libnoise libnoise's Perlin fBm with as many octaves as `terms`
///            (persistence 0.707, lacunarity 2: the same spectrum falloff),
///            when the build found libnoise
/// Each case runs `repeat` times; the fastest run is reported in ns per
/// pixel, with the ratio of its time to the bulk path's.  The plug-in's
/// threshold is resolved from `coverage`, the bulk case's is t1: the work
/// per pixel is the same.

#include "gardner/planeview.h"
#include "gardner/shading.h"
#include "gardner/skyview.h"
#include "gardner/texture.h"
#include "gardner/version.h"

#include "common/program.h"
#include "gardner/scene/render.h"
#include "gardner/scene/scene.h"

#ifdef GARDNER_HAVE_LIBNOISE
#    include <libnoise/noise.h>
#endif

#include <OpenImageIO/argparse.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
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
        best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    }
    return best;
}

/// `WxH` with W, H >= 1, as oiiotool writes a resolution.
bool
parse_resolution(const std::string& text, int& width, int& height)
{
    char tail = 0;
    return std::sscanf(text.c_str(), "%dx%d%c", &width, &height, &tail) == 2
           && width >= 1 && height >= 1;
}

}  // namespace



int
main(int argc, char** argv)
{
    using gardner::tools::usage_error;
    gardner::tools::set_program_name("gardner-bench");
    OIIO::ArgParse ap;
    ap.intro("gardner-bench -- the plane view's speed against the paths a "
             "user would otherwise take, measured in the same run")
        .usage("gardner-bench [--res WxH] [--terms N] [--repeat N] "
               "[--isa NAME] [--scene FILE]")
        .epilog("\nExamples:\n"
                "  A quick run: a small grid, each case once (with no "
                "options,\n"
                "  every case at docs/benchmarks.md's size: minutes):\n"
                "    $ gardner-bench --res 256x128 --repeat 1\n"
                "  The bulk and packet cases with SSE2 only, 16 terms:\n"
                "    $ gardner-bench --res 256x128 --repeat 1 --isa sse2 "
                "--terms 16\n")
        .add_version(gardner::version())
        .exit_on_error(false);
    ap.arg("--res %s:WxH").help("the pixel grid (default 2048x1024)");
    ap.arg("--terms %s:N")
        .help("terms of each series: 1..16 or auto "
              "(default: the model's, 6)");
    ap.arg("--repeat %s:N")
        .help("runs of each case; the fastest is reported "
              "(default 3)");
    ap.arg("--isa %s:NAME")
        .help("the bulk and packet cases' instruction set: "
              "sse2, avx2 or avx512f (default: the best "
              "this CPU runs)");
    ap.arg("--scene %s:FILE")
        .help("the compositor cases' scene, rendered at "
              "--res (default tools/scenes/bench500.json)");
    ap["res"]    = "2048x1024";
    ap["scene"]  = GARDNER_BENCH_SCENE;
    ap["repeat"] = "3";
    if (ap.parse_args(argc, (const char**)argv) < 0)
        usage_error(gardner::tools::argparse_error(ap.geterror()));
    if (ap.aborted())  // --help or --version, already answered
        return 0;

    const std::string res   = ap["res"].get();
    const std::string terms = ap["terms"].get();
    int width = 0, height = 0;
    if (!parse_resolution(res, width, height))
        usage_error("--res: '" + res + "'; expected WxH with W, H >= 1");
    const std::string repeat_text = ap["repeat"].get();
    int repeat                    = OIIO::Strutil::stoi(repeat_text);
    if (!OIIO::Strutil::string_is_int(repeat_text) || repeat < 1)
        usage_error("--repeat: '" + repeat_text
                    + "'; expected an integer >= 1");
    const std::string isa_name = ap["isa"].get();
    gardner::PacketIsa isa     = gardner::PacketIsa::Best;
    if (!isa_name.empty()) {
        bool known = false;
        for (auto candidate :
             { gardner::PacketIsa::SSE2, gardner::PacketIsa::AVX2,
               gardner::PacketIsa::AVX512 })
            if (isa_name == gardner::packet_isa_name(candidate)) {
                isa   = candidate;
                known = true;
            }
        if (!known)
            usage_error("--isa: '" + isa_name
                        + "'; expected sse2, avx2 or avx512f");
        if (!gardner::packet_isa_supported(isa))
            usage_error("--isa: this CPU does not run " + isa_name);
    }
    gardner::ModelParams params;
    if (!terms.empty()) {
        std::string err = gardner::set_param(params, "terms", terms);
        if (!err.empty())
            usage_error("--terms: " + err);
    }

    // The compositor's scene, read before anything is timed.  The default
    // is the source tree's bench500.json: where it is not there (an
    // installed gardner-bench), its rows are left out, saying why.
    namespace gc           = gardner::scene;
    std::string scene_path = ap["scene"].get();
    const bool scene_given = scene_path != GARDNER_BENCH_SCENE;
    std::unique_ptr<gc::Renderer> renderer;
    if (scene_given || OIIO::Filesystem::exists(scene_path)) {
        gc::Scene scene;
        std::string why = gc::load_scene_file(scene_path, scene);
        if (!why.empty())
            usage_error("--scene: " + scene_path + ": " + why);
        scene.camera.width  = width;
        scene.camera.height = height;
        renderer = gc::Renderer::Create(scene, gc::Background(), &why);
        if (!renderer)
            usage_error("--scene: " + scene_path + ": " + why);
    }

    std::string err;
    auto tex = gardner::GardnerTexture::Create(params.texture, &err);
    if (!tex)
        usage_error(err);
    gardner::Window window { 0, 0, double(width) / height, 1 };
    gardner::PlaneView view(*tex, params.translucency.t1, params.translucency.d,
                            width, height, window);
    std::vector<float> buf(size_t(width) * height * 2);
    double checksum = 0;

    std::printf("gardner-bench: %dx%d pixels, terms=%s, best of %d\n", width,
                height,
                params.texture.terms
                    ? std::to_string(params.texture.terms).c_str()
                    : "auto",
                repeat);
    std::printf("%-14s %10s %10s %10s %10s\n", "case", "ms", "ns/px", "Mpix/s",
                "x bulk");

    auto bulk = [&](gardner::PacketIsa bulk_isa) {
        view.set_isa(bulk_isa);
        double t = best_seconds(repeat, [&] {
            view.render(0, width, 0, height, buf.data(), buf.data() + 1, 2,
                        2 * ptrdiff_t(width));
        });
        checksum += buf[buf.size() / 3];
        return t;
    };
    double t_bulk = bulk(isa);
    auto report   = [&](const char* name, double t) {
        std::printf("%-14s %10.1f %10.2f %10.2f %10.2f\n", name, t * 1e3,
                      t * 1e9 / (double(width) * height),
                      double(width) * height / t * 1e-6, t / t_bulk);
    };
    report("bulk", t_bulk);
    if (isa != gardner::PacketIsa::SSE2)
        report("bulk-sse2", bulk(gardner::PacketIsa::SSE2));

    // The plug-in, as a host reads it: open, read the whole image, close.
    std::string name = "gardner:res=" + res + ":tile=none:channels=T,TR";
    if (!terms.empty())
        name += ":terms=" + terms;
    for (int nthreads : { 1, 2 }) {
        const std::string label = "plugin" + std::to_string(nthreads);
        auto probe              = OIIO::ImageInput::open(name);
        if (!probe) {
            OIIO::geterror();  // cleared: the row says why it is missing
            std::printf("%-14s (not run: OIIO_LIBRARY_PATH does not reach "
                        "gardner.imageio)\n",
                        label.c_str());
            break;
        }
        probe.reset();
        bool ok  = true;
        double t = best_seconds(repeat, [&] {
            auto in = OIIO::ImageInput::open(name);
            in->threads(nthreads);
            ok = ok && in->read_image(0, 0, 0, 2, OIIO::TypeFloat, buf.data());
        });
        if (!ok) {
            std::printf("%-14s (failed: %s)\n", label.c_str(),
                        OIIO::geterror().c_str());
            continue;
        }
        checksum += buf[buf.size() / 3];
        report(label.c_str(), t);
    }

    double t_plain = best_seconds(repeat, [&] {
        for (int j = 0; j < height; ++j)
            for (int i = 0; i < width; ++i) {
                size_t k   = (size_t(j) * width + i) * 2;
                buf[k]     = float(view.plain_T(i, j));
                buf[k + 1] = float(
                    gardner::translucency_plane(buf[k], params.translucency.t1,
                                                params.translucency.d));
            }
    });
    checksum += buf[buf.size() / 3];
    report("plain", t_plain);

    std::vector<glm::dvec3> ps(width);
    std::vector<double> ts(width);
    std::vector<gardner::Footprint> fps(width, view.footprint());
    double t_packet = best_seconds(repeat, [&] {
        for (int j = 0; j < height; ++j) {
            for (int i = 0; i < width; ++i)
                ps[i] = glm::dvec3(view.x_center(i), view.y_center(j), 0.0);
            tex->eval_packet(isa, false, ps.data(), fps.data(), width,
                             ts.data(), nullptr);
            for (int i = 0; i < width; ++i) {
                size_t k   = (size_t(j) * width + i) * 2;
                buf[k]     = float(ts[i]);
                buf[k + 1] = float(
                    gardner::translucency_plane(buf[k], params.translucency.t1,
                                                params.translucency.d));
            }
        }
    });
    checksum += buf[buf.size() / 3];
    report(("packet-" + std::string(gardner::packet_isa_name(isa))).c_str(),
           t_packet);

    // The sky view as the plug-in builds it for `view=sky` by default.
    glm::dvec3 forward, up;
    gardner::Camera::orientation(0, 15, 0, forward, up);
    auto camera = gardner::Camera::pinhole(glm::dvec3(0.0), forward, up, 60,
                                           width, height);
    gardner::SkyView sky(*tex, params.translucency.t1, params.translucency.d,
                         *camera, 10, params.shading, glm::dvec3(0, 0, 1),
                         params.translucency.aa_widen);
    double t_sky = best_seconds(repeat, [&] {
        sky.render(0, width, 0, height, buf.data(), buf.data() + 1, nullptr, 2,
                   2 * ptrdiff_t(width));
    });
    checksum += buf[buf.size() / 3];
    report("sky", t_sky);
    double t_skyplain = best_seconds(repeat, [&] {
        sky.render_plain(0, width, 0, height, buf.data(), buf.data() + 1,
                         nullptr, 2, 2 * ptrdiff_t(width));
    });
    checksum += buf[buf.size() / 3];
    report("skyplain", t_skyplain);

    gc::PixelBuffer image;
    auto composite = [&](int threads, bool packets) {
        gc::RenderOptions ro;
        ro.threads = threads;
        ro.packets = packets;
        double t   = best_seconds(repeat, [&] { renderer->render(ro, image); });
        checksum += image[image.size() / 3];
        return t;
    };
    if (renderer) {
        report("composite1", composite(1, true));
        report("composite2", composite(2, true));
        report("compositeplain", composite(1, false));
    } else {
        std::printf("%-14s (not run: %s is not there; give --scene)\n",
                    "composite", scene_path.c_str());
    }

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
    std::printf("%-14s (not built: libnoise-dev was not found)\n", "libnoise");
#endif
    // Printed so that no case can be optimised away.
    std::printf("checksum %.6f\n", checksum);
    return 0;
}
