// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "suite.h"

#include "sampling.h"
#include "setups.h"

#include "gardner/params.h"
#include "gardner/shading.h"
#include "gardner/texture.h"

#include <chrono>
#include <cmath>

namespace gardner::aa {

namespace {

    void append(std::vector<float>& dst, const Frame& f, bool geometry)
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

    std::string file_name(const std::string& mode)
    {
        std::string s;
        for (char c : mode)
            s += (c == ' ' || c == '+') ? '_' : c;
        return s;
    }

    /// A render at one sample per pixel, or `v.n` × `v.n` stratified.
    Frame render(const View& view, const Variant& v, int threads)
    {
        if (v.n == 1)
            return render_centres(view, *v.shader, threads);
        return render_supersampled(view, *v.shader, v.n, 1, 2, threads).image;
    }

    /// Nanoseconds per pixel on one thread, averaged over `views` (a setup's
    /// frames), `seconds` of timing runs in all.
    double time_views(const std::vector<std::unique_ptr<View>>& views,
                      const Shader& shader, int n, double seconds)
    {
        double sum = 0;
        for (const std::unique_ptr<View>& view : views)
            sum += time_per_pixel(*view, shader, n, seconds / views.size());
        return sum / views.size();
    }

    /// Flicker and pop into `rows` (one per variant): the camera of `name`
    /// moving forward over o.frames frames, each render against its own
    /// reference.
    Status measure_flicker(const Setup& setup, const std::string& name,
                           const std::vector<const Variant*>& variants,
                           const ProgressFn& progress, std::vector<Row>& rows)
    {
        const Options& o = *setup.o;
        std::vector<FlickerMeter> meters(variants.size());
        for (int f = 0; f < o.frames; ++f) {
            progress(name + " temporal frame " + std::to_string(f + 1) + " of "
                     + std::to_string(o.frames));
            Expected<std::unique_ptr<View>> view
                = make_view(setup, name, f, o.frame_width, o.frame_height, 1);
            if (!view)
                return view.status();
            Frame ref = render_supersampled(**view, *setup.none, o.frame_ref, 1,
                                            1, o.threads)
                            .image;
            for (size_t k = 0; k < variants.size(); ++k)
                meters[k].add(rows[k].stats,
                              render(**view, *variants[k], o.threads), ref);
        }
        return {};
    }

    /// The bins of the error profile, from the first frame's reference: one
    /// per zoom frame, centred on its footprint, or 24 over the distances of
    /// the measured pixels.
    Expected<Bins> make_bins(const Options& o, const std::string& name,
                             int nframes, const Frame& ref)
    {
        if (name == "zoom") {
            double nu0  = zoom_footprint(o.setup, 0, nframes);
            double nu1  = zoom_footprint(o.setup, nframes - 1, nframes);
            double half = std::sqrt(std::pow(nu1 / nu0, 1.0 / (nframes - 1)));
            return Bins { "nu", nu0 / half, nu1 * half, nframes };
        }
        double lo = HUGE_VAL, hi = 0;
        for (size_t k = 0; k < ref.size(); ++k)
            if (ref.uniform[k] && ref.distance[k] > 0) {
                lo = std::min(lo, double(ref.distance[k]));
                hi = std::max(hi, double(ref.distance[k]));
            }
        if (!(hi > lo))
            return Status::error("setup '" + name
                                 + "': no pixel sees one surface in all its "
                                   "reference samples; widen the view");
        return Bins { "distance", lo, hi * (1 + 1e-9), 24 };
    }

}  // namespace

std::vector<const Variant*>
Setup::variants_of(const std::string& name) const
{
    std::vector<const Variant*> vs;
    for (const Variant& v : variants)
        if (!(v.planar_only && name == "ellipsoids"))
            vs.push_back(&v);
    return vs;
}

Status
make_setup(const Options& o, Setup& setup)
{
    setup.o             = &o;
    setup.light.shading = o.model.shading;
    setup.light.model   = o.model;
    setup.light.fx      = o.model.texture.fx;
    setup.light.fy      = o.model.texture.fy;
    setup.tr.T1         = resolve_t1(o.model.texture, o.model.translucency);
    setup.tr.T2         = o.model.translucency.t2;
    setup.tr.D          = o.model.translucency.d;

    // The four modes of model.md §5.3, the same parameters otherwise.
    const AAMode modes[4] = { AAMode::None, AAMode::Truncate, AAMode::Fade,
                              AAMode::Box };
    for (AAMode m : modes) {
        TextureParams tp = o.model.texture;
        tp.aa            = m;
        auto t           = GardnerTexture::Create(tp);
        if (!t)
            return Status::usage(t.status().message());
        setup.textures.push_back(*t);
    }
    auto add = [&](std::string name, std::unique_ptr<Shader> shader) {
        setup.shaders.push_back(std::move(shader));
        setup.variants.push_back(
            { std::move(name), setup.shaders.back().get() });
    };
    // The model's rows take the model's keys, aa_phase, aa_ramp and
    // aa_widen (model.md §5.6) included, as the plug-in and the
    // compositor do: revision 3 unless given.
    for (int m = 0; m < 4; ++m)
        add(aa_mode_name(modes[m]),
            std::make_unique<GardnerShader>(setup.textures[m], setup.tr,
                                            ramp_keys(o.model.translucency)));
    setup.none = setup.shaders[0].get();
    // model.md §5.6: revision 1 is aa_phase=carson with aa_ramp=widen and
    // aa_widen=0 (eq. 9/11), and its fade is today's with the cutoff
    // halved; revision 2 is aa_phase=filter with aa_ramp=widen.
    auto texture = [&](AAMode m, AAPhase phase,
                       double cutoff_scale) -> Expected<const GardnerTexture*> {
        TextureParams tp = o.model.texture;
        tp.aa            = m;
        tp.aa_phase      = phase;
        tp.aa_cutoff *= cutoff_scale;
        auto t = GardnerTexture::Create(tp);
        if (!t)
            return Status::usage(t.status().message());
        setup.revisions.push_back(std::make_unique<GardnerTexture>(*t));
        return setup.revisions.back().get();
    };
    if (o.revision1)
        for (AAMode m : { AAMode::Truncate, AAMode::Fade, AAMode::Box }) {
            auto t = texture(m, AAPhase::Carson, m == AAMode::Fade ? 0.5 : 1);
            if (!t)
                return t.status();
            add(std::string(aa_mode_name(m)) + " r1",
                std::make_unique<GardnerShader>(**t, setup.tr,
                                                RampKeys { AARamp::Widen, 0 }));
        }
    // Revision 2's box: the box r2 row, and what the experiments box+erf
    // and box+sb were measured against (docs/aa.md), so they keep it.
    const RampKeys r2_ramp { AARamp::Widen, o.model.translucency.aa_widen };
    auto r2 = texture(AAMode::Box, AAPhase::Filter, 1);
    if (!r2)
        return r2.status();
    if (o.revision2)
        add("box r2", std::make_unique<GardnerShader>(**r2, setup.tr, r2_ramp));
    if (o.expect_row) {
        // The experiment that became aa_ramp=expect: revision 2's box with
        // TR the ramp's expectation over σ² alone (no limb term).
        add("box+erf",
            std::make_unique<GardnerShader>(**r2, setup.tr,
                                            RampKeys { AARamp::Expect, 0,
                                                       false }));
    }
    if (o.sideband_row)
        add("box+sb",
            std::make_unique<SidebandShader>(**r2, setup.tr, r2_ramp.aa_widen));
    setup.variants.push_back({ "none 4x4", setup.none, 4 });
    return {};
}

Options
sweep_options(const Options& o, int k)
{
    const SweepSky sky   = sweep_sky(k);
    Options s            = o;
    s.model.texture.seed = sky.seed;
    s.setup.heading      = sky.heading;
    s.setup.roll         = sky.roll;
    s.setup.pitch        = sky.pitch;
    s.width              = o.sweep_width;
    s.height             = o.sweep_height;
    return s;
}

std::string
setup_scene_text(const Options& o, const std::string& name)
{
    if (int k = sweep_index(name))
        return setup_scene_text(sweep_options(o, k), "sky");
    Lighting light;
    light.shading = o.model.shading;
    light.model   = o.model;
    SetupParams p = o.setup;
    if (name == "sky_rotated") {
        p.heading += kRotatedHeading;
        p.roll += kRotatedRoll;
    }
    if (name == "ellipsoids")
        return ellipsoid_scene_json(p, light, o.width, o.height, 0);
    return sky_scene_json(p, light, o.width, o.height, 0);
}

Expected<std::unique_ptr<View>>
make_view(const Setup& setup, const std::string& name, int frame, int W, int H,
          int nframes)
{
    if (name == "zoom")
        return make_zoom_view(setup.o->setup, setup.light, W, H, frame,
                              nframes);
    SetupParams p = setup.o->setup;
    if (name == "sky_rotated") {
        p.heading += kRotatedHeading;
        p.roll += kRotatedRoll;
    }
    Expected<std::unique_ptr<View>> v
        = name == "ellipsoids"
              ? make_ellipsoid_view(p, setup.light, W, H, frame)
              : make_sky_view(p, setup.light, W, H, frame);
    if (!v)
        return v.status().prefixed("setup '" + name + "': ");
    return v;
}

Status
add_texture_system(Setup& setup, const std::string& path,
                   const ProgressFn& progress)
{
    const Options& o        = *setup.o;
    std::optional<double> P = texture_period(o.model.texture);
    if (!P) {
        setup.log += "TextureSystem rows skipped: the texture does not "
                     "repeat (it needs fx*P and fy*P even integers for "
                     "some P and an integer lacunarity), so one period "
                     "cannot be baked.\n";
        return {};
    }
    if (path.empty())
        return Status::error(
            "cannot create a scratch folder for the baked texture");
    int N = bake_resolution(setup.textures[2], *P, o.bake_max);
    progress("baking " + std::to_string(N) + "x" + std::to_string(N)
             + " texels over one period and running maketx");
    auto t0 = std::chrono::steady_clock::now();
    if (Status s = bake_texture(setup.textures[2], setup.tr, *P, N, path);
        !s.ok())
        return s;
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now()
                                                - t0)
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
    setup.ts.reset(OIIO::TextureSystem::create(false));
    for (auto [name, mode] :
         { std::make_pair("ts trilinear", OIIO::TextureOpt::MipModeTrilinear),
           std::make_pair("ts aniso", OIIO::TextureOpt::MipModeAniso) }) {
        setup.shaders.push_back(
            std::make_unique<TextureSystemShader>(setup.ts.get(), path, *P,
                                                  mode));
        setup.variants.push_back({ name, setup.shaders.back().get(), 1, true });
    }
    return {};
}

Status
measure_setup(const Setup& setup, const std::string& name,
              const ProgressFn& progress, Results& results)
{
    const Options& o  = *setup.o;
    const bool zoom   = name == "zoom";
    const int W       = zoom ? o.zoom_width : o.width;
    const int H       = zoom ? o.zoom_height : o.height;
    const int nframes = zoom ? o.zoom_frames : 1;
    constexpr int s   = 4;  // fine-grid points per pixel for the spectrum

    const std::vector<const Variant*> variants = setup.variants_of(name);
    Row ref_row;
    ref_row.setup     = name;
    ref_row.mode      = "reference";
    ref_row.spp       = o.ref * o.ref;
    ref_row.reference = true;
    std::vector<Row> vrows(variants.size());
    for (size_t k = 0; k < variants.size(); ++k) {
        vrows[k].setup = name;
        vrows[k].mode  = variants[k]->name;
        vrows[k].spp   = variants[k]->n * variants[k]->n;
    }
    results.images.push_back({ name, SetupImages() });
    SetupImages& images = results.images.back().second;
    images.width        = W;
    images.height       = H * nframes;
    images.renders.assign(variants.size(), {});
    for (const Variant* v : variants)
        images.names.push_back(v->name);

    Bins bins;
    std::vector<std::unique_ptr<View>> views;  // every frame's, for the timing
    for (int f = 0; f < nframes; ++f) {
        Expected<std::unique_ptr<View>> made = make_view(setup, name, f, W, H,
                                                         nframes);
        if (!made)
            return made.status();
        views.push_back(std::move(*made));
        const View* view = views.back().get();
        progress(name + (zoom ? " frame " + std::to_string(f) : "")
                 + ": reference " + std::to_string(o.ref) + "x"
                 + std::to_string(o.ref));
        Supersampled ref = render_supersampled(*view, *setup.none, o.ref, s, 1,
                                               o.threads);
        if (f == 0) {
            Expected<Bins> b = make_bins(o, name, nframes, ref.image);
            if (!b)
                return b.status();
            bins = *b;
            results.bins.push_back({ name, bins });
        }
        append(images.reference, ref.image, true);
        for (size_t k = 0; k < variants.size(); ++k) {
            const Variant& v = *variants[k];
            Frame img        = render(*view, v, o.threads);
            add_errors(vrows[k].stats, img, ref.image, bins);
            if (v.n == 1) {
                Status a = add_alias(vrows[k].stats,
                                     render_fine(*view, *v.shader, s, o.threads),
                                     ref, o.threads);
                if (!a.ok())
                    return a;
            }
            append(images.renders[k], img, false);
        }
    }

    progress(name + ": timing");
    ref_row.ns_per_pixel = time_views(views, *setup.none, o.ref, o.time);
    for (size_t k = 0; k < variants.size(); ++k)
        vrows[k].ns_per_pixel = time_views(views, *variants[k]->shader,
                                           variants[k]->n, o.time);
    // The zoom's frames are a sweep too coarse for an animation.
    if (!zoom && o.frames >= 2)
        if (Status f = measure_flicker(setup, name, variants, progress, vrows);
            !f.ok())
            return f;
    results.rows.push_back(std::move(ref_row));
    for (Row& r : vrows)
        results.rows.push_back(std::move(r));
    return {};
}

std::string
format_header(const Setup& setup)
{
    const Options& o   = *setup.o;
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
        setup.tr.T1, o.width, o.height, o.setup.altitude, o.setup.camera_height,
        o.setup.heading, o.setup.pitch, o.setup.roll, o.setup.fov,
        kRotatedHeading, kRotatedRoll, o.zoom_frames, o.zoom_width,
        o.zoom_height, o.setup.zoom_from, o.setup.zoom_to, o.width, o.height,
        o.setup.field_pitch, o.setup.field_fov, o.ref, o.ref, o.frames,
        o.frame_width, o.frame_height, o.setup.step, o.frame_ref, o.frame_ref);
    header += buf;
    for (const std::string& name : o.setups)
        if (int k = sweep_index(name)) {
            const SweepSky sky = sweep_sky(k);
            std::snprintf(buf, sizeof(buf),
                          "%s: %dx%d, the sky at seed %llu, heading %.2f, "
                          "roll %.2f, pitch %.2f (sweep_sky(%d)).\n",
                          name.c_str(), o.sweep_width, o.sweep_height,
                          (unsigned long long)sky.seed, sky.heading, sky.roll,
                          sky.pitch, k);
            header += buf;
        }
    return header + setup.log + "\n";
}

Status
write_outputs(const Results& results, OutputDir& out)
{
    const std::pair<const char*, std::string> texts[] = {
        { "table.txt", results.table },
        { "table.csv", format_csv(results.rows) },
        { "profile.csv", format_profile(results.rows, results.bins) },
    };
    for (const auto& [file, text] : texts)
        if (Status s = out.write_text(file, text); !s.ok())
            return s;
    const std::vector<std::string> rgb = { "T", "TR", "S" };
    for (const auto& [name, im] : results.images) {
        if (Status s
            = out.write_image(name + "_reference.exr",
                              { "T", "TR", "S", "nu", "distance", "measured" },
                              im.width, im.height, im.reference);
            !s.ok())
            return s;
        for (size_t k = 0; k < im.renders.size(); ++k) {
            const std::vector<float>& r = im.renders[k];
            std::vector<float> diff(r.size());
            for (size_t p = 0; p < r.size(); ++p)
                diff[p] = r[p] - im.reference[p / 3 * 6 + p % 3];
            std::string base = name + "_" + file_name(im.names[k]);
            Status s = out.write_image(base + ".exr", rgb, im.width, im.height,
                                       r);
            if (s.ok())
                s = out.write_image(base + "_diff.exr", rgb, im.width,
                                    im.height, diff);
            if (!s.ok())
                return s;
        }
    }
    return {};
}

}  // namespace gardner::aa
