// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "run.h"

#include "gardner/plane_view.h"
#include "gardner/scene/render.h"
#include "gardner/scene/scene.h"
#include "gardner/shading.h"
#include "gardner/sky_view.h"

#ifdef GARDNER_HAVE_LIBNOISE
#    include <libnoise/noise.h>
#endif

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gardner::bench {

namespace {

    namespace gs = gardner::scene;

    /// The scene_read rows' sizes: the second is 4 times the first, so
    /// that a reader that is not linear shows in the ratio.
    constexpr int kSceneReadSizes[] = { 25000, 100000 };

    double best_seconds(int repeat, const std::function<void()>& run)
    {
        double best = 1e300;
        for (int r = 0; r < repeat; ++r) {
            auto t0 = std::chrono::steady_clock::now();
            run();
            auto t1 = std::chrono::steady_clock::now();
            best    = std::min(best,
                               std::chrono::duration<double>(t1 - t0).count());
        }
        return best;
    }

    /// What every case shares: the grid, the output buffer, the table.
    struct Bench {
        const Options& o;
        std::FILE* out;
        std::vector<float> buf;  ///< T and TR interleaved, W×H
        double checksum = 0;     ///< printed, so that no case is optimised away
        double t_bulk   = 0;     ///< the unit of the ratios

        double pixels() const { return double(o.width) * o.height; }
        /// Add a value of the last case's output to the checksum.
        void keep() { checksum += buf[buf.size() / 3]; }
        void report(const std::string& name, double t) const
        {
            std::fprintf(out, "%-16s %10.1f %10.2f %10.2f %10.2f\n",
                         name.c_str(), t * 1e3, t * 1e9 / pixels(),
                         pixels() / t * 1e-6, t / t_bulk);
        }
        void not_run(const std::string& name, const std::string& why) const
        {
            std::fprintf(out, "%-16s (%s)\n", name.c_str(), why.c_str());
        }
    };

    /// The compositor's scene, read and set up before anything is timed;
    /// null, with no error, when the default scene is not there (an
    /// installed gardner-bench).
    Status load_renderer(const Options& o,
                         std::unique_ptr<gs::Renderer>& renderer)
    {
        if (!o.scene_given && !OIIO::Filesystem::exists(o.scene))
            return {};
        gs::Scene scene;
        Status why = gs::load_scene_file(o.scene, scene);
        // --keys on every layer and ellipsoid, as if each had them last.
        for (const KeyValue& kv : o.key_values)
            for (gs::LayerDesc& layer : scene.layers) {
                if (why.ok())
                    why = set_param(layer.params, kv.key, kv.value);
                for (gs::EllipsoidDesc& e : layer.ellipsoids)
                    if (why.ok())
                        why = set_param(e.params, kv.key, kv.value);
            }
        if (why.ok()) {
            scene.camera.width  = o.width;
            scene.camera.height = o.height;
            auto made           = gs::Renderer::Create(scene, gs::Background());
            if (made)
                renderer = std::move(*made);
            why = made.status();
        }
        if (!why.ok())
            return Status::usage("--scene: " + o.scene + ": " + why.message());
        return {};
    }

    /// bulk and bulk-sse2: PlaneView::render.
    void bulk_rows(Bench& b, PlaneView& view)
    {
        auto bulk = [&](PacketIsa isa) {
            view.set_isa(isa);
            double t = best_seconds(b.o.repeat, [&] {
                view.render(0, b.o.width, 0, b.o.height, b.buf.data(),
                            b.buf.data() + 1, 2, 2 * ptrdiff_t(b.o.width));
            });
            b.keep();
            return t;
        };
        b.t_bulk = bulk(b.o.isa);
        b.report("bulk", b.t_bulk);
        if (b.o.isa != PacketIsa::SSE2)
            b.report("bulk-sse2", bulk(PacketIsa::SSE2));
    }

    /// plugin1 and plugin2: the plug-in as a host reads it: open, read the
    /// whole image, close.
    void plugin_rows(Bench& b)
    {
        std::string name = "gardner:res=" + std::to_string(b.o.width) + "x"
                           + std::to_string(b.o.height)
                           + ":tile=none:channels=T,TR";
        if (!b.o.terms.empty())
            name += ":terms=" + b.o.terms;
        for (int nthreads : { 1, 2 }) {
            const std::string label = "plugin" + std::to_string(nthreads);
            if (!OIIO::ImageInput::open(name)) {
                OIIO::geterror();  // cleared: the row says why it is missing
                b.not_run(label, "not run: gardner.imageio is neither beside "
                                 "the program nor on OIIO_LIBRARY_PATH");
                return;
            }
            bool ok  = true;
            double t = best_seconds(b.o.repeat, [&] {
                auto in = OIIO::ImageInput::open(name);
                in->threads(nthreads);
                ok = ok
                     && in->read_image(0, 0, 0, 2, OIIO::TypeFloat,
                                       b.buf.data());
            });
            if (!ok) {
                b.not_run(label, "failed: " + OIIO::geterror());
                continue;
            }
            b.keep();
            b.report(label, t);
        }
    }

    /// The translucency of the plane view (eq. 9) into every TR of `buf`'s
    /// row `j`, from its T.
    void plane_TR(Bench& b, int j)
    {
        const auto& tr = b.o.params.translucency;
        for (int i = 0; i < b.o.width; ++i) {
            size_t k     = (size_t(j) * b.o.width + i) * 2;
            b.buf[k + 1] = float(translucency_plane(b.buf[k], tr.t1, tr.d));
        }
    }

    /// plain and packet-ISA: the same pixels per sample and in packets.
    void sample_rows(Bench& b, const PlaneView& view, const GardnerTexture& tex)
    {
        const int W = b.o.width, H = b.o.height;
        double t = best_seconds(b.o.repeat, [&] {
            for (int j = 0; j < H; ++j) {
                for (int i = 0; i < W; ++i)
                    b.buf[(size_t(j) * W + i) * 2] = float(view.plain_T(i, j));
                plane_TR(b, j);
            }
        });
        b.keep();
        b.report("plain", t);

        std::vector<glm::dvec3> ps(W);
        std::vector<double> ts(W);
        std::vector<Footprint> fps(W, view.footprint());
        t = best_seconds(b.o.repeat, [&] {
            for (int j = 0; j < H; ++j) {
                for (int i = 0; i < W; ++i)
                    ps[i] = glm::dvec3(view.x_center(i), view.y_center(j), 0.0);
                tex.eval_packet(b.o.isa, false, ps.data(), fps.data(), W,
                                ts.data(), nullptr);
                for (int i = 0; i < W; ++i)
                    b.buf[(size_t(j) * W + i) * 2] = float(ts[i]);
                plane_TR(b, j);
            }
        });
        b.keep();
        b.report("packet-" + std::string(packet_isa_name(b.o.isa)), t);
    }

    /// sky and skyplain: the sky view as the plug-in builds it for
    /// `view=sky` by default (its keys' defaults, keys.h).
    void sky_rows(Bench& b, const GardnerTexture& tex)
    {
        const SkyCamera c;  // the plug-in's view keys' defaults
        glm::dvec3 forward, up;
        Camera::orientation(c.heading, c.pitch, c.roll, forward, up);
        auto camera = Camera::pinhole(glm::dvec3(0, 0, c.camera_height),
                                      forward, up, c.fov, b.o.width,
                                      b.o.height);
        const ModelParams& p = b.o.params;
        SkyView sky(tex, p.translucency.t1, p.translucency.d, *camera,
                    c.altitude, p.shading, glm::dvec3(0, 0, 1),
                    p.translucency.aa_widen, p.translucency.aa_ramp);
        for (bool plain : { false, true }) {
            double t = best_seconds(b.o.repeat, [&] {
                auto render = plain ? &SkyView::render_plain : &SkyView::render;
                (sky.*render)(0, b.o.width, 0, b.o.height, b.buf.data(),
                              b.buf.data() + 1, nullptr, 2,
                              2 * ptrdiff_t(b.o.width));
            });
            b.keep();
            b.report(plain ? "skyplain" : "sky", t);
        }
    }

    /// composite1, composite2 and compositeplain: the scene library's
    /// render of --scene, no file written.
    void composite_rows(Bench& b, gs::Renderer* renderer)
    {
        if (!renderer) {
            b.not_run("composite",
                      "not run: " + b.o.scene + " is not there; give --scene");
            return;
        }
        gs::PixelBuffer image;
        auto composite = [&](int threads, bool packets) {
            gs::RenderOptions ro;
            ro.threads = threads;
            ro.packets = packets;
            double t   = best_seconds(b.o.repeat,
                                      [&] { renderer->render(ro, image); });
            b.checksum += image[image.size() / 3];
            return t;
        };
        b.report("composite1", composite(1, true));
        b.report("composite2", composite(2, true));
        b.report("compositeplain", composite(1, false));
    }

    /// libnoise's Perlin fBm with as many octaves as the series has terms
    /// (persistence 0.707, lacunarity 2: the same spectrum falloff).
    void libnoise_row(Bench& b, const PlaneView& view)
    {
#ifdef GARDNER_HAVE_LIBNOISE
        noise::module::Perlin perlin;
        const int terms = b.o.params.texture.terms;
        perlin.SetOctaveCount(terms ? terms : 16);
        perlin.SetPersistence(0.707);
        perlin.SetLacunarity(2.0);
        perlin.SetFrequency(1.0);
        double t = best_seconds(b.o.repeat, [&] {
            for (int j = 0; j < b.o.height; ++j)
                for (int i = 0; i < b.o.width; ++i)
                    b.buf[(size_t(j) * b.o.width + i) * 2] = float(
                        perlin.GetValue(view.x_center(i), view.y_center(j),
                                        0.0));
        });
        b.keep();
        b.report("libnoise", t);
#else
        (void)view;
        b.not_run("libnoise", "not built: libnoise-dev was not found");
#endif
    }

    /// scene_read-N: parse_scene() (reading and checking, in memory) of a
    /// scene of N ellipsoids at two sizes, with the time per ellipsoid of
    /// each against the smaller's: 1 when reading is linear in the size.
    Status scene_read_rows(Bench& b)
    {
        const int n0 = kSceneReadSizes[0];
        std::fprintf(b.out, "%-16s %10s %10s %10s %10s\n", "case", "ms",
                     "ns/ellip.", "Mellip./s",
                     ("x " + std::to_string(n0)).c_str());
        double per0 = 0;
        for (int n : kSceneReadSizes) {
            const std::string text = ellipsoid_scene_text(n);
            Status why;
            double t = best_seconds(b.o.repeat, [&] {
                gs::Scene scene;
                why = gs::parse_scene(text, "", scene);
                b.checksum += double(scene.layers.size());
            });
            if (!why.ok())
                return why.prefixed("scene_read: ");
            const double per = t / n;
            per0             = per0 ? per0 : per;
            std::fprintf(b.out, "%-16s %10.1f %10.2f %10.2f %10.2f\n",
                         ("scene_read-" + std::to_string(n)).c_str(), t * 1e3,
                         per * 1e9, 1e-6 / per, per / per0);
        }
        return {};
    }

}  // namespace

std::string
ellipsoid_scene_text(int n)
{
    std::string text = R"({"camera": {"position": [0, 0, 0], )"
                       R"("look_at": [0, 1000, 0], "vfov": 60, )"
                       R"("resolution": [8, 8]},)"
                       "\n"
                       R"( "layers": [{"name": "puffs", "type": "ellipsoids", )"
                       R"("ellipsoids": [)"
                       "\n";
    const int side   = int(std::sqrt(double(n))) + 1;
    char line[200];
    for (int k = 0; k < n; ++k) {
        std::snprintf(line, sizeof line,
                      "%s{\"center\": [%.1f, %.1f, %.1f], \"radii\": [1.2, "
                      "1.0, 0.8], \"rotation\": [0, 0, %d]%s}\n",
                      k ? "," : "", (k % side - side / 2) * 3.0,
                      1000.0 + k % 101 - 50, (k / side - side / 2) * 3.0,
                      k % 61 - 30, k % 10 ? "" : ", \"gain\": 0.6");
        text += line;
    }
    return text + "]}]}\n";
}

Status
run(const Options& o, std::FILE* out)
{
    std::unique_ptr<gs::Renderer> renderer;
    if (Status e = load_renderer(o, renderer); !e.ok())
        return e;
    auto tex = GardnerTexture::Create(o.params.texture);
    if (!tex)
        return Status::usage(tex.status().message());
    Window window { 0, 0, double(o.width) / o.height, 1 };
    const TranslucencyParams& tr = o.params.translucency;
    PlaneView view(*tex, tr.t1, tr.d, o.width, o.height, window, tr.aa_widen,
                   tr.aa_ramp);

    Bench b { o, out, std::vector<float>(size_t(o.width) * o.height * 2) };
    std::fprintf(out, "gardner-bench: %dx%d pixels, terms=%s, best of %d\n",
                 o.width, o.height,
                 o.params.texture.terms
                     ? std::to_string(o.params.texture.terms).c_str()
                     : "auto",
                 o.repeat);
    std::fprintf(out, "gardner-bench: compositor scene %s\n", o.scene.c_str());
    std::fprintf(out, "%-16s %10s %10s %10s %10s\n", "case", "ms", "ns/px",
                 "Mpix/s", "x bulk");
    bulk_rows(b, view);
    plugin_rows(b);
    sample_rows(b, view, *tex);
    sky_rows(b, *tex);
    composite_rows(b, renderer.get());
    libnoise_row(b, view);
    if (Status e = scene_read_rows(b); !e.ok())
        return e;
    std::fprintf(out, "checksum %.6f\n", b.checksum);
    return {};
}

}  // namespace gardner::bench
