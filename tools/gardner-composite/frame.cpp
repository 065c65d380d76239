// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "frame.h"

#include "background.h"
#include "color.h"
#include "exr.h"
#include "gardner/scene/parts.h"

#include "common/program.h"
#include "common/progress.h"
#include "gardner/params.h"
#include "gardner/util/text.h"
#include "gardner/version.h"

#include <OpenImageIO/sysutil.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <unistd.h>

namespace gardner::composite {

using tools::Progress;
using tools::resolve_progress_mode;

namespace {

    /// `bytes` as the memory messages give a size: "34.3 MiB", "2.0 GiB".
    std::string size_text(uint64_t bytes)
    {
        char buf[64];
        if (bytes >= (uint64_t(1) << 30))
            std::snprintf(buf, sizeof(buf), "%.1f GiB", bytes / 1073741824.0);
        else
            std::snprintf(buf, sizeof(buf), "%.1f MiB", bytes / 1048576.0);
        return buf;
    }

    /// What the outputs' headers say about the render.  The prefix is not
    /// `gardner:`: OpenImageIO's writers drop attributes named after another
    /// format, and `gardner` is the plug-in's.
    OIIO::ParamValueList metadata(const Scene& scene,
                                  const ColorPipeline& color, const Options& o)
    {
        OIIO::ParamValueList m;
        m.attribute("Software",
                    std::string("gardner-composite ") + gardner::version());
        m.attribute("composite:scene", scene.source);
        m.attribute("composite:colorconfig", color.config_description());
        m.attribute("composite:working_space", color.working_space());
        const CameraDesc& c = scene.camera;
        std::string cam     = (c.orthographic ? "orthographic" : "pinhole")
                          + std::string(" position=")
                          + gardner::format_vec3(c.position);
        if (c.look_at)
            cam += " look_at=" + gardner::format_vec3(*c.look_at)
                   + " up=" + gardner::format_vec3(c.up);
        else
            cam += " heading/pitch/roll="
                   + gardner::format_vec3({ c.heading, c.pitch, c.roll });
        cam += c.orthographic
                   ? " view_height=" + gardner::format_number(c.view_height)
                   : " vfov=" + gardner::format_number(c.vfov);
        cam += " resolution=" + std::to_string(c.width) + "x"
               + std::to_string(c.height);
        m.attribute("composite:camera", cam);
        m.attribute("composite:sun",
                    "direction=" + gardner::format_vec3(scene.sun.direction)
                        + " color=" + gardner::format_vec3(scene.sun.color)
                        + " intensity="
                        + gardner::format_number(scene.sun.intensity));
        m.attribute("composite:samples", o.samples);
        std::string names;
        for (const LayerDesc& l : scene.layers) {
            names += (names.empty() ? "" : ",") + l.name;
            std::string text;
            if (l.kind == LayerDesc::Kind::Plane) {
                text = "type=plane altitude="
                       + gardner::format_number(l.altitude) + " ";
            } else {
                size_t overrides = 0;
                for (const EllipsoidDesc& e : l.ellipsoids)
                    overrides += e.has_overrides;
                text = "type=" + l.type
                       + " count=" + std::to_string(l.ellipsoids.size())
                       + " with_overrides=" + std::to_string(overrides) + " ";
            }
            if (!l.preset.empty())
                text = "preset=" + l.preset + " " + text;
            m.attribute("composite:layer:" + l.name,
                        text + gardner::to_string(l.params));
        }
        m.attribute("composite:layers", names);
        return m;
    }

    /// The colour settings: the command line's, else the scene's.
    Status make_color(const Options& o, const FramePlan& plan,
                      std::unique_ptr<ColorPipeline>& color)
    {
        ColorSettings cs = o.color;
        auto pick        = [](std::string& value, std::string& from,
                       const std::string& scene_value, const char* path) {
            if (value.empty() && !scene_value.empty()) {
                value = scene_value;
                from  = path;
            }
        };
        const ColorDesc& sc = plan.scene.color;
        pick(cs.working_space, cs.working_space_from, sc.working_space,
             "color.working_space");
        pick(cs.display, cs.display_from, sc.display, "color.display");
        pick(cs.view, cs.view_from, sc.view, "color.view");
        pick(cs.look, cs.look_from, sc.look, "color.look");
        cs.display_outputs = plan.want_display;
        auto made          = ColorPipeline::Create(cs);
        if (!made)
            return made.status().prefixed(scene_name(o) + ": ");
        color = std::move(*made);
        return {};
    }

    /// The background plate and the renderer.
    Status make_renderer(const Options& o, const FramePlan& plan,
                         const ColorPipeline& color,
                         std::unique_ptr<Renderer>& renderer)
    {
        // The estimate counted a plate's source as one frame of float RGBA;
        // its real size is known only from its header: what the limit leaves.
        const Scene& scene = plan.scene;
        Background bg;
        const uint64_t plate_source = scene.background.image.empty()
                                          ? 0
                                          : uint64_t(scene.camera.width)
                                                * scene.camera.height * 4 * 4;
        if (Status s
            = prepare_background(scene.background, color, scene.camera.width,
                                 scene.camera.height,
                                 plan.limit - plan.need + plate_source, bg);
            !s.ok())
            return s.prefixed(scene_name(o) + ": ");
        auto made = Renderer::Create(scene, std::move(bg));
        if (!made)
            return made.status().prefixed(scene_name(o) + ": ");
        renderer = std::move(*made);
        return {};
    }

    /// OpenEXR's worldToCamera and worldToNDC of `camera` (Imath's row-vector
    /// convention, p' = p·M).  Camera space is OpenEXR's: left-handed, origin
    /// at the camera, +x right, +y up, +z the viewing direction.  NDC is the
    /// display window's: (0, 0) its top left corner, (1, 1) its bottom right;
    /// the third coordinate is 1/z for a pinhole and z for an orthographic
    /// camera, so that the matrix is invertible.
    void camera_matrices(const gardner::Camera& camera,
                         float world_to_camera[16], float world_to_ndc[16])
    {
        const glm::dvec3 p = camera.position(), r = camera.right(),
                         u = camera.up(), f = camera.forward();
        double m[4][4]
            = { { r.x, u.x, f.x, 0 },
                { r.y, u.y, f.y, 0 },
                { r.z, u.z, f.z, 0 },
                { -glm::dot(p, r), -glm::dot(p, u), -glm::dot(p, f), 1 } };
        // The half width and height of the image at distance 1 (pinhole) or
        // in world units (orthographic), from the ray through the top right
        // corner of the image.
        const gardner::Ray corner = camera.generate_ray(camera.width(), 0);
        const glm::dvec3 off      = camera.is_orthographic() ? corner.o - p
                                                             : corner.d - f;
        const double hw = glm::dot(off, r), hh = glm::dot(off, u);
        double proj[4][4];
        if (camera.is_orthographic()) {
            // ndc = (x/(2hw) + 1/2, -y/(2hh) + 1/2, z), w = 1
            double q[4][4] = { { 0.5 / hw, 0, 0, 0 },
                               { 0, -0.5 / hh, 0, 0 },
                               { 0, 0, 1, 0 },
                               { 0.5, 0.5, 0, 1 } };
            std::memcpy(proj, q, sizeof(q));
        } else {
            // ndc·w = (x/(2hw) + z/2, -y/(2hh) + z/2, 1), w = z
            double q[4][4] = { { 0.5 / hw, 0, 0, 0 },
                               { 0, -0.5 / hh, 0, 0 },
                               { 0.5, 0.5, 0, 1 },
                               { 0, 0, 1, 0 } };
            std::memcpy(proj, q, sizeof(q));
        }
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) {
                double ndc = 0;
                for (int k = 0; k < 4; ++k)
                    ndc += m[i][k] * proj[k][j];
                world_to_camera[4 * i + j] = float(m[i][j]);
                world_to_ndc[4 * i + j]    = float(ndc);
            }
    }

}  // namespace

/// Counted in 64 bits: width and height are at most 65536 (2³² pixels), so
/// a product could overflow only with about 2²⁸ layers, far more than a
/// scene file can list.
uint64_t
estimate_memory(const Scene& scene, const PixelRect& region,
                const std::vector<OutputFile>& files, bool half)
{
    const uint64_t pixels = uint64_t(region.x1 - region.x0)
                            * uint64_t(region.y1 - region.y0);
    bool want_exr = false, want_display = false;
    for (const OutputFile& f : files)
        (f.exr ? want_exr : want_display) = true;
    uint64_t bytes = 0;
    if (want_exr)  // colour channels half or float, Z float
        bytes += pixels
                 * ((4 + 4 * uint64_t(scene.layers.size())) * (half ? 2 : 4)
                    + 4);
    // Display outputs: float RGBA, then a JPEG's float RGB or the writer's
    // 8- or 16-bit copy.
    if (want_display)
        bytes += pixels * 4 * (4 + 4);
    // A background plate: float RGBA of the whole frame, and its source
    // while it is resized.
    if (!scene.background.image.empty())
        bytes += uint64_t(scene.camera.width) * scene.camera.height * 4 * 4 * 2;
    return bytes;
}

/// Half of the physical memory, so that a mistyped resolution is refused
/// instead of driving the machine into swap or the OOM killer.
uint64_t
default_memory_limit()
{
    const uint64_t bytes = OIIO::Sysutil::physical_memory();
    return bytes ? bytes / 2 : UINT64_MAX;
}

std::string
scene_name(const Options& o)
{
    return o.default_scene ? "default scene" : o.scene_file;
}

Status
load_frame_scene(const Options& o, const SceneDocument& document,
                 const std::string& base_dir, double time, int frame,
                 Scene& scene)
{
    scene.source = o.default_scene ? "built-in default scene" : o.scene_file;
    Status s     = parse_scene(document, base_dir, scene, time);
    if (!s.ok())
        return s.prefixed(scene_name(o)
                          + (frame >= 0 ? " at frame " + std::to_string(frame)
                                        : std::string())
                          + ": ");
    if (o.res_w > 0) {
        scene.camera.width  = o.res_w;
        scene.camera.height = o.res_h;
    }
    return {};
}

Status
frame_region(const Options& o, int W, int H, PixelRect& part)
{
    part = { 0, W, 0, H };
    if (o.tiles) {
        Status why = tile_rect(o.tile, o.tiles, W, H, part);
        if (!why.ok())
            return Status::usage("--tile " + std::to_string(o.tile) + "/"
                                 + std::to_string(o.tiles) + ": "
                                 + why.message());
    } else if (!o.region_text.empty()) {
        Status why = parse_region(o.region_text, W, H, part);
        if (!why.ok())
            return Status::usage("--region: '" + o.region_text + "'; "
                                 + why.message());
    }
    return {};
}

Status
plan_frame(const Options& o, const SceneDocument& document,
           const std::string& base_dir, const FrameJob& job, FramePlan& plan)
{
    plan = FramePlan();
    if (Status e = load_frame_scene(o, document, base_dir, job.time, job.frame,
                                    plan.scene);
        !e.ok())
        return e;
    const CameraDesc& cam = plan.scene.camera;
    if (Status e = frame_region(o, cam.width, cam.height, plan.region); !e.ok())
        return e;
    const PixelRect& r = plan.region;
    const bool partial = r.x0 != 0 || r.y0 != 0 || r.x1 != cam.width
                         || r.y1 != cam.height;
    std::set<std::string> seen;
    for (const std::string& path : job.paths) {
        OutputFile f;
        if (Status why = plan_output(path, f); !why.ok())
            return why.prefixed("-o " + path + ": ");
        if (!seen.insert(path).second)
            return Status::usage("-o " + path + ": given twice");
        if (partial && !f.exr)
            return Status::usage(
                "-o " + path
                + ": a part of a frame (--region, --tile) is "
                  "written only as OpenEXR, whose data window "
                  "keeps its place in the frame; make the display "
                  "image from the assembled frame");
        (f.exr ? plan.want_exr : plan.want_display) = true;
        plan.files.push_back(f);
    }
    plan.need  = estimate_memory(plan.scene, r, plan.files,
                                 o.type == OIIO::TypeDesc::HALF);
    plan.limit = o.max_memory ? o.max_memory : default_memory_limit();
    if (plan.need > plan.limit)
        return Status::error(
            scene_name(o) + ": the render needs about " + size_text(plan.need)
            + " (" + std::to_string(r.x1 - r.x0) + "x"
            + std::to_string(r.y1 - r.y0) + ", "
            + std::to_string(plan.scene.layers.size())
            + " layer(s)), more than the limit of " + size_text(plan.limit)
            + (o.max_memory ? "" : " (half of the physical memory)")
            + "; lower the resolution or raise the limit with --max-memory");
    return {};
}

namespace {

    /// "frame 12: " in a sequence, else nothing.
    std::string frame_label(int frame)
    {
        return frame >= 0 ? "frame " + std::to_string(frame) + ": "
                          : std::string();
    }

    /// A frame's pixels as its outputs want them: the EXR's own layout and,
    /// for display outputs, the composite's premultiplied RGBA in the working
    /// space.  Each finished row goes straight into both: no full float image.
    struct FramePixels {
        std::unique_ptr<ExrImage> exr;
        PixelBuffer display;
    };

    void render_pixels(const Options& o, const FramePlan& plan,
                       const Renderer& renderer, int frame, FramePixels& px)
    {
        const PixelRect& region = plan.region;
        Progress progress(stderr,
                          resolve_progress_mode(o.progress, o.quiet, o.verbose,
                                                isatty(fileno(stderr))),
                          "gardner-composite: " + frame_label(frame));
        RenderOptions ro;
        ro.threads = o.threads;
        ro.samples = o.samples;
        ro.region  = region;
        if (progress.active())
            ro.progress = [&progress](int done, int total) {
                progress.update(done, total);
            };
        const int W = region.x1 - region.x0, H = region.y1 - region.y0;
        const int nch = renderer.nchannels();
        if (plan.want_exr)
            px.exr = std::make_unique<ExrImage>(region, renderer.width(),
                                                renderer.height(),
                                                renderer.channel_names(),
                                                o.type == OIIO::TypeDesc::HALF,
                                                o.far_depth);
        if (plan.want_display)
            px.display.allocate(size_t(W) * H * 4);
        renderer.render(ro, [&](int j, const float* row) {
            if (px.exr)
                px.exr->store_row(j, row);
            if (plan.want_display)
                for (int i = 0; i < W; ++i)
                    std::copy(row + size_t(i) * nch, row + size_t(i) * nch + 4,
                              px.display.data()
                                  + (size_t(j - region.y0) * W + i) * 4);
        });
        progress.finish();
    }

    /// Every output to its temporary, then all renamed into place; on failure
    /// none is (OutputSet removes the temporaries).
    Status write_outputs(const Options& o, FramePlan& plan,
                         const ColorPipeline& color, const Renderer& renderer,
                         const FrameJob& job, FramePixels& px)
    {
        OIIO::ParamValueList meta = metadata(plan.scene, color, o);
        if (job.frame >= 0)
            meta.attribute("composite:frame", job.frame);
        meta.attribute("composite:time", gardner::format_number(job.time));
        ExrHeaderExtras extras;
        extras.camera = true;
        camera_matrices(renderer.camera(), extras.world_to_camera,
                        extras.world_to_ndc);
        if (job.frame >= 0)
            extras.fps = o.fps;
        extras.has_chromaticities = color.chromaticities(extras.chromaticities);

        const int W = plan.region.x1 - plan.region.x0;
        const int H = plan.region.y1 - plan.region.y0;
        OutputSet outputs(std::move(plan.files));
        if (plan.want_display)
            color.to_display(px.display.data(), size_t(W) * H);
        for (OutputFile& f : outputs.files()) {
            Status why;
            if (f.exr) {
                why = outputs.write_exr(f, *px.exr, o.compression, meta,
                                        extras);
            } else {
                OIIO::ParamValueList m = meta;
                m.attribute("composite:display", color.display());
                m.attribute("composite:view", color.view());
                if (!color.look().empty())
                    m.attribute("composite:look", color.look());
                why = outputs.write_display(f, px.display.data(), W, H, m);
            }
            if (!why.ok())
                return why.prefixed("-o " + f.path + ": ");
        }
        return outputs.commit();
    }

    /// -v: each cluster and field layer's ellipsoids, estimated from its
    /// keys (what the limit is held against, cloud_layers.h) and generated.
    void print_generated_layers(int frame, const Scene& scene)
    {
        for (const LayerDesc& layer : scene.layers)
            if (layer.type == "cluster" || layer.type == "field")
                std::fprintf(stderr,
                             "gardner-composite: %s%s (%s \"%s\"): about "
                             "%.0f ellipsoids estimated, %zu generated\n",
                             frame_label(frame).c_str(), layer.path.c_str(),
                             layer.type.c_str(), layer.name.c_str(),
                             layer.estimated_ellipsoids,
                             layer.ellipsoids.size());
    }

}  // namespace

Status
render_frame(const Options& o, const SceneDocument& document,
             const std::string& base_dir, const FrameJob& job)
{
    using clock = std::chrono::steady_clock;
    auto t0     = clock::now();
    FramePlan plan;
    std::unique_ptr<ColorPipeline> color;
    std::unique_ptr<Renderer> renderer;
    if (Status e = plan_frame(o, document, base_dir, job, plan); !e.ok())
        return e;
    if (o.verbose)
        print_generated_layers(job.frame, plan.scene);
    if (Status e = make_color(o, plan, color); !e.ok())
        return e;
    if (Status e = make_renderer(o, plan, *color, renderer); !e.ok())
        return e;

    auto t_setup = clock::now();
    FramePixels pixels;
    render_pixels(o, plan, *renderer, job.frame, pixels);
    auto t_render = clock::now();

    const size_t layers = plan.scene.layers.size();
    const int W         = plan.region.x1 - plan.region.x0;
    const int H         = plan.region.y1 - plan.region.y0;
    if (Status e = write_outputs(o, plan, *color, *renderer, job, pixels);
        !e.ok())
        return e;
    auto t_write = clock::now();
    auto seconds = [](clock::duration d) {
        return std::chrono::duration<double>(d).count();
    };
    if (o.verbose || (!o.quiet && isatty(fileno(stderr))))
        std::fprintf(stderr,
                     "gardner-composite: %s%dx%d, %zu layer(s), %zu visible "
                     "ellipsoid(s): setup %.2f s, render %.2f s, write "
                     "%.2f s\n",
                     frame_label(job.frame).c_str(), W, H, layers,
                     renderer->visible_ellipsoids(),
                     seconds(t_setup - t0) + job.setup_seconds,
                     seconds(t_render - t_setup), seconds(t_write - t_render));
    return {};
}

}  // namespace gardner::composite
