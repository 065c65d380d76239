// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner-aa: is the series filtered against the footprint (model.md §5) an
/// antialiasing filter?  Renders four scenes in every `aa` mode at one
/// sample per pixel, with the model's keys (revision 2 by default) and as
/// revision 1 had them, and measures them against a brute-force
/// supersampled aa=none reference, next to a 4×4-supersampled aa=none
/// render and to what a user would do instead (bake, maketx,
/// TextureSystem).
///
///   gardner-aa [options] [key=value ...]
///   gardner-aa --out out/aa      # table.txt, table.csv, profile.csv, EXRs
///   /usr/bin/python3 tools/gardner-aa/plot.py out/aa   # the PNGs

#include "cleanup.h"
#include "measure.h"
#include "options.h"
#include "report.h"
#include "sampling.h"
#include "scenes.h"
#include "shaders.h"

#include "gardner/params.h"
#include "gardner/shading.h"
#include "gardner/texture.h"

#include <OpenImageIO/texture.h>

#include <glm/geometric.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

using namespace gardner;
using namespace gardner::aa;

namespace {

[[noreturn]] void
fatal(const std::string& why)
{
    cleanup_now(); // no partial outputs
    std::fprintf(stderr, "gardner-aa: %s\n", why.c_str());
    std::exit(1);
}

/// A folder for the baked texture, removed at exit.
struct ScratchDir {
    std::string path;
    ScratchDir()
    {
        const char* tmp = std::getenv("TMPDIR");
        std::string t
            = std::string(tmp && *tmp ? tmp : "/tmp") + "/gardner-aa.XXXXXX";
        std::vector<char> buf(t.begin(), t.end());
        buf.push_back('\0');
        if (mkdtemp(buf.data())) {
            path = buf.data();
            cleanup_register(path);
            // make_texture writes bake.temp.tx, then renames it bake.tx.
            cleanup_register(path + "/bake.temp.tx");
            cleanup_register(path + "/bake.tx");
        }
    }
    ~ScratchDir()
    {
        if (!path.empty()) {
            std::remove((path + "/bake.tx").c_str());
            std::remove((path + "/bake.temp.tx").c_str());
            rmdir(path.c_str());
        }
    }
};

/// One render the table compares.
struct Variant {
    std::string name;
    const Shader* shader = nullptr;
    int n                = 1; ///< n × n stratified samples (1: the centre)
    bool planar_only     = false;
};

/// Everything shared by the scenes.
struct Setup {
    const Options* o = nullptr;
    Lighting light;
    std::vector<Variant> variants; ///< the table's rows after the reference
    const Shader* none = nullptr;  ///< aa=none, for the references
    std::string log;               ///< notes for the table's header
};

class Progress {
public:
    explicit Progress(bool quiet)
        : m_quiet(quiet)
        , m_t0(std::chrono::steady_clock::now())
    {
    }
    void operator()(const std::string& what) const
    {
        if (m_quiet)
            return;
        double t = std::chrono::duration<double>(
                       std::chrono::steady_clock::now() - m_t0)
                       .count();
        std::fprintf(stderr, "gardner-aa: [%6.1fs] %s\n", t, what.c_str());
    }

private:
    bool m_quiet;
    std::chrono::steady_clock::time_point m_t0;
};

/// Images of one scene, frames stacked top to bottom.
struct SceneImages {
    int width = 0, height = 0;    ///< of the stack
    std::vector<float> reference; ///< T, TR, S, nu, distance, measured
    std::vector<std::vector<float>> renders; ///< per variant: T, TR, S
};

void
append(std::vector<float>& dst, const Frame& f, bool geometry)
{
    for (size_t k = 0; k < f.size(); ++k) {
        dst.push_back(f.T[k]);
        dst.push_back(f.TR[k]);
        dst.push_back(f.S[k]);
        if (geometry) {
            dst.push_back(std::isfinite(f.nu[k]) ? f.nu[k] : 0.f);
            dst.push_back(f.distance[k]);
            dst.push_back(f.uniform[k] ? 1.f : 0.f);
        }
    }
}

std::string
file_name(const std::string& mode)
{
    std::string s;
    for (char c : mode)
        s += (c == ' ' || c == '+') ? '_' : c;
    return s;
}

std::unique_ptr<View>
make_view(const Setup& setup, const std::string& scene, int frame, int W, int H,
          int nframes)
{
    std::string err;
    std::unique_ptr<View> v;
    if (scene == "sky")
        v = make_sky_view(setup.o->scene, setup.light, W, H, frame, &err);
    else if (scene == "sky_rotated") {
        SceneParams p = setup.o->scene;
        p.heading += kRotatedHeading;
        p.roll += kRotatedRoll;
        v = make_sky_view(p, setup.light, W, H, frame, &err);
    }
    else if (scene == "zoom")
        v = make_zoom_view(setup.o->scene, setup.light, W, H, frame, nframes);
    else
        v = make_ellipsoid_view(setup.o->scene, setup.light, W, H, frame, &err);
    if (!v)
        fatal("scene '" + scene + "': " + err);
    return v;
}

/// The table's rows of one scene, its bins and images.
void
measure_scene(const Setup& setup, const std::string& scene,
              const Progress& progress, std::vector<Row>& rows,
              std::vector<std::pair<std::string, Bins>>& all_bins,
              SceneImages& images)
{
    const Options& o  = *setup.o;
    const bool zoom   = scene == "zoom";
    const int W       = zoom ? o.zoom_width : o.width;
    const int H       = zoom ? o.zoom_height : o.height;
    const int nframes = zoom ? o.zoom_frames : 1;
    constexpr int s   = 4; // fine-grid points per pixel for the spectrum

    std::vector<const Variant*> variants;
    for (const Variant& v : setup.variants)
        if (!(v.planar_only && scene == "ellipsoids"))
            variants.push_back(&v);
    Row ref_row;
    ref_row.scene     = scene;
    ref_row.mode      = "reference";
    ref_row.spp       = o.ref * o.ref;
    ref_row.reference = true;
    std::vector<Row> vrows(variants.size());
    for (size_t k = 0; k < variants.size(); ++k) {
        vrows[k].scene = scene;
        vrows[k].mode  = variants[k]->name;
        vrows[k].spp   = variants[k]->n * variants[k]->n;
    }
    images.width  = W;
    images.height = H * nframes;
    images.renders.assign(variants.size(), {});

    Bins bins;
    for (int f = 0; f < nframes; ++f) {
        std::unique_ptr<View> view = make_view(setup, scene, f, W, H, nframes);
        progress(scene + (zoom ? " frame " + std::to_string(f) : "")
                 + ": reference " + std::to_string(o.ref) + "x"
                 + std::to_string(o.ref));
        Supersampled ref
            = render_supersampled(*view, *setup.none, o.ref, s, 1, o.threads);
        if (f == 0) {
            if (zoom) {
                // One bin per frame, centred on its footprint.
                double nu0 = zoom_footprint(o.scene, 0, nframes);
                double nu1 = zoom_footprint(o.scene, nframes - 1, nframes);
                double half
                    = std::sqrt(std::pow(nu1 / nu0, 1.0 / (nframes - 1)));
                bins = {"nu", nu0 / half, nu1 * half, nframes};
            } else {
                double lo = HUGE_VAL, hi = 0;
                for (size_t k = 0; k < ref.image.size(); ++k)
                    if (ref.image.uniform[k] && ref.image.distance[k] > 0) {
                        lo = std::min(lo, double(ref.image.distance[k]));
                        hi = std::max(hi, double(ref.image.distance[k]));
                    }
                if (!(hi > lo))
                    fatal("scene '" + scene
                          + "': no pixel sees one surface "
                            "in all its reference samples; widen the view");
                bins = {"distance", lo, hi * (1 + 1e-9), 24};
            }
            all_bins.push_back({scene, bins});
        }
        append(images.reference, ref.image, true);
        for (size_t k = 0; k < variants.size(); ++k) {
            const Variant& v = *variants[k];
            Frame img = v.n == 1 ? render_centres(*view, *v.shader, o.threads)
                                 : render_supersampled(*view, *v.shader, v.n, 1,
                                                       2, o.threads)
                                       .image;
            add_errors(vrows[k].stats, img, ref.image, bins);
            if (v.n == 1)
                add_alias(vrows[k].stats,
                          render_fine(*view, *v.shader, s, o.threads), ref,
                          o.threads);
            append(images.renders[k], img, false);
        }
    }

    // Time per pixel, on one thread, over every frame.
    progress(scene + ": timing");
    auto timing = [&](const Shader& sh, int n) {
        double sum = 0;
        for (int f = 0; f < nframes; ++f)
            sum += time_per_pixel(*make_view(setup, scene, f, W, H, nframes),
                                  sh, n, o.time / nframes);
        return sum / nframes;
    };
    ref_row.ns_per_pixel = timing(*setup.none, o.ref);
    for (size_t k = 0; k < variants.size(); ++k)
        vrows[k].ns_per_pixel = timing(*variants[k]->shader, variants[k]->n);

    // Flicker: the camera moving forward (the zoom's frames are a sweep
    // too coarse for an animation).
    if (!zoom && o.frames >= 2) {
        const int fw = o.frame_width, fh = o.frame_height;
        std::vector<FlickerMeter> meters(variants.size());
        for (int f = 0; f < o.frames; ++f) {
            progress(scene + " temporal frame " + std::to_string(f + 1) + " of "
                     + std::to_string(o.frames));
            std::unique_ptr<View> view = make_view(setup, scene, f, fw, fh, 1);
            Frame ref = render_supersampled(*view, *setup.none, o.frame_ref, 1,
                                            1, o.threads)
                            .image;
            for (size_t k = 0; k < variants.size(); ++k) {
                const Variant& v = *variants[k];
                Frame img        = v.n == 1
                                       ? render_centres(*view, *v.shader, o.threads)
                                       : render_supersampled(*view, *v.shader, v.n, 1,
                                                             2, o.threads)
                                      .image;
                meters[k].add(vrows[k].stats, img, ref);
            }
        }
    }
    rows.push_back(std::move(ref_row));
    for (Row& r : vrows)
        rows.push_back(std::move(r));
}

} // namespace

int
main(int argc, char** argv)
{
    Options o = parse_args(argc, argv);
    Progress progress(o.quiet);

    std::string err;
    // The four modes of model.md §5.3, the same parameters otherwise.
    const AAMode modes[4]
        = {AAMode::None, AAMode::Truncate, AAMode::Fade, AAMode::Box};
    std::vector<GardnerTexture> textures;
    for (AAMode m : modes) {
        TextureParams tp                = o.model.texture;
        tp.aa                           = m;
        std::optional<GardnerTexture> t = GardnerTexture::Create(tp, &err);
        if (!t)
            usage_error(err);
        textures.push_back(*t);
    }
    Translucency tr;
    tr.T1 = resolve_t1(o.model.texture, o.model.translucency);
    tr.T2 = o.model.translucency.t2;
    tr.D  = o.model.translucency.d;

    Setup setup;
    setup.o             = &o;
    setup.light.shading = o.model.shading;
    setup.light.fx      = o.model.texture.fx;
    setup.light.fy      = o.model.texture.fy;
    std::vector<std::unique_ptr<Shader>> shaders;
    std::vector<std::unique_ptr<GardnerTexture>> revision1; // r1 rows
    // The model's rows take the model's keys, aa_widen (model.md §5.5)
    // included, as the plug-in and the compositor do.
    const double k = o.model.translucency.aa_widen;
    for (int m = 0; m < 4; ++m) {
        shaders.push_back(std::make_unique<GardnerShader>(
            textures[m], tr, Widen {k > 0, k}));
        setup.variants.push_back(
            {aa_mode_name(modes[m]), shaders.back().get()});
    }
    setup.none = shaders[0].get();
    if (o.revision1) {
        // model.md §5.6: revision 1 is aa_phase=carson with aa_widen=0, and
        // its fade is today's with the cutoff halved.
        for (AAMode m : {AAMode::Truncate, AAMode::Fade, AAMode::Box}) {
            TextureParams tp = o.model.texture;
            tp.aa            = m;
            tp.aa_phase      = AAPhase::Carson;
            if (m == AAMode::Fade)
                tp.aa_cutoff /= 2;
            std::optional<GardnerTexture> t = GardnerTexture::Create(tp, &err);
            if (!t)
                usage_error(err);
            revision1.push_back(std::make_unique<GardnerTexture>(*t));
            shaders.push_back(std::make_unique<GardnerShader>(
                *revision1.back(), tr, Widen {false, 0}));
            setup.variants.push_back(
                {std::string(aa_mode_name(m)) + " r1", shaders.back().get()});
        }
    }
    if (o.expect_row) {
        // The experiment of docs/aa.md: box with TR the expectation of
        // eq. 9/11's ramp over a normal T of the removed variance
        // (ramp_expectation()) in place of the widened D.
        shaders.push_back(std::make_unique<GardnerShader>(
            textures[3], tr, Widen {true, 1.0, true}));
        setup.variants.push_back({"box+erf", shaders.back().get()});
    }
    if (o.sideband_row) {
        shaders.push_back(std::make_unique<SidebandShader>(textures[3], tr, k));
        setup.variants.push_back({"box+sb", shaders.back().get()});
    }
    setup.variants.push_back({"none 4x4", setup.none, 4});

    // Every scene's camera, before anything is written.
    for (const std::string& scene : o.scenes) {
        bool zoom = scene == "zoom";
        make_view(setup, scene, 0, zoom ? o.zoom_width : o.width,
                  zoom ? o.zoom_height : o.height, o.zoom_frames);
    }
    std::unique_ptr<OutputDir> out;
    if (!o.out.empty() && !(out = OutputDir::open(o.out, &err)))
        usage_error(err);

    // What a user would do instead: bake one period, maketx, TextureSystem.
    ScratchDir scratch;
    OIIO::TextureSystem* ts = nullptr;
    bool planar_scene       = false;
    for (auto& s : o.scenes)
        planar_scene |= s != "ellipsoids";
    if (o.texture_system && planar_scene) {
        std::optional<double> P = texture_period(o.model.texture);
        if (!P) {
            setup.log += "TextureSystem rows skipped: the texture does not "
                         "repeat (it needs fx*P and fy*P even integers for "
                         "some P and an integer lacunarity), so one period "
                         "cannot be baked.\n";
        } else {
            if (scratch.path.empty())
                fatal("cannot create a scratch folder for the baked texture");
            int N            = bake_resolution(textures[2], *P, o.bake_max);
            std::string path = scratch.path + "/bake.tx";
            progress("baking " + std::to_string(N) + "x" + std::to_string(N)
                     + " texels over one period and running maketx");
            auto t0 = std::chrono::steady_clock::now();
            err     = bake_texture(textures[2], tr, *P, N, path);
            if (!err.empty())
                fatal(err);
            double secs = std::chrono::duration<double>(
                              std::chrono::steady_clock::now() - t0)
                              .count();
            char buf[320];
            std::snprintf(buf, sizeof(buf),
                          "TextureSystem rows: T and TR baked (plane view, "
                          "aa=fade) over one period P = %g units at %dx%d "
                          "texels, maketx box MIP filter, 64x64 float tiles, "
                          "periodic wrap; bake + maketx %.2f s.  OpenImageIO "
                          "2.4 has no EWA: 'ts aniso' is MipModeAniso.\n",
                          *P, N, N, secs);
            setup.log += buf;
            ts = OIIO::TextureSystem::create(false);
            shaders.push_back(std::make_unique<TextureSystemShader>(
                ts, path, *P, OIIO::TextureOpt::MipModeTrilinear));
            setup.variants.push_back(
                {"ts trilinear", shaders.back().get(), 1, true});
            shaders.push_back(std::make_unique<TextureSystemShader>(
                ts, path, *P, OIIO::TextureOpt::MipModeAniso));
            setup.variants.push_back(
                {"ts aniso", shaders.back().get(), 1, true});
        }
    }

    std::vector<Row> rows;
    std::vector<std::pair<std::string, Bins>> bins;
    std::vector<std::pair<std::string, SceneImages>> images;
    for (const std::string& scene : o.scenes) {
        images.push_back({scene, SceneImages()});
        measure_scene(setup, scene, progress, rows, bins, images.back().second);
    }
    if (ts) {
        std::string e = ts->geterror();
        OIIO::TextureSystem::destroy(ts);
        if (!e.empty())
            fatal("TextureSystem: " + e);
    }

    std::string header = o.command + "\nmodel: " + to_string(o.model) + "\n";
    char buf[768];
    std::snprintf(
        buf, sizeof(buf),
        "T1 = %.6g.  sky: %dx%d, altitude %g, camera height %g, "
        "heading %g, pitch %g, roll %g, fov %g (sky_rotated: heading and "
        "roll %+g, %+g).  zoom: %d frames of %dx%d, "
        "footprint %g to %g base periods.  ellipsoids: %dx%d, pitch %g, "
        "fov %g.  reference %dx%d stratified aa=none; temporal: "
        "%d frames of %dx%d, step %g heights, reference %dx%d.\n",
        tr.T1, o.width, o.height, o.scene.altitude, o.scene.camera_height,
        o.scene.heading, o.scene.pitch, o.scene.roll, o.scene.fov,
        kRotatedHeading, kRotatedRoll, o.zoom_frames,
        o.zoom_width, o.zoom_height, o.scene.zoom_from, o.scene.zoom_to,
        o.width, o.height, o.scene.field_pitch, o.scene.field_fov, o.ref, o.ref,
        o.frames, o.frame_width, o.frame_height, o.scene.step, o.frame_ref,
        o.frame_ref);
    header += buf + setup.log + "\n";
    std::string table = format_table(rows, header);
    std::fputs(table.c_str(), stdout);

    if (out) {
        bool ok = out->write_text("table.txt", table, &err)
                  && out->write_text("table.csv", format_csv(rows), &err)
                  && out->write_text("profile.csv", format_profile(rows, bins),
                                     &err);
        for (auto& [scene, im] : images) {
            if (!ok)
                break;
            ok = out->write_image(
                scene + "_reference.exr",
                {"T", "TR", "S", "nu", "distance", "measured"}, im.width,
                im.height, im.reference, &err);
            std::vector<const Variant*> vs;
            for (const Variant& v : setup.variants)
                if (!(v.planar_only && scene == "ellipsoids"))
                    vs.push_back(&v);
            for (size_t k = 0; ok && k < vs.size(); ++k) {
                const std::vector<float>& r = im.renders[k];
                std::vector<float> diff(r.size());
                for (size_t p = 0; p < r.size(); ++p)
                    diff[p] = r[p] - im.reference[p / 3 * 6 + p % 3];
                std::string base = scene + "_" + file_name(vs[k]->name);
                ok = out->write_image(base + ".exr", {"T", "TR", "S"}, im.width,
                                      im.height, r, &err)
                     && out->write_image(base + "_diff.exr", {"T", "TR", "S"},
                                         im.width, im.height, diff, &err);
            }
        }
        if (!ok || !out->commit(&err))
            fatal(err);
        progress("wrote " + o.out
                 + "/table.txt, table.csv, profile.csv and "
                   "images");
    }
    return 0;
}
