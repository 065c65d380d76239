// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner-composite: render a cloud scene (sky-plane layers and ellipsoid
/// layers over a background, model.md §5-9) into a multi-layer scene-linear
/// OpenEXR and display-referred images, colour through OpenColorIO.
///
///   gardner-composite [options] scene.json -o out.exr [-o out.png ...]
///   gardner-composite --default-scene -o out/clouds.exr -o out/clouds.png

#include "animation.h"
#include "background.h"
#include "color.h"
#include "command_line.h"
#include "exr.h"
#include "output.h"
#include "parts.h"
#include "progress.h"
#include "render.h"
#include "scene.h"

#include "gardner/params.h"
#include "gardner/util/text.h"

#include <OpenImageIO/imageio.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <unistd.h>
#include <vector>

using namespace gardner::composite;

namespace {

/// The time the scene text took to parse (once for all frames), counted
/// in the first frame's setup time, then 0.
double g_parse_seconds = 0;

/// What went wrong and the exit status it calls for: 2 for a bad command
/// line, 1 for anything else; 0 when nothing did.  Only main() exits.
struct Error {
    std::string why;
    int status = 0;
    explicit operator bool() const { return status != 0; }
};

Error
usage_error(const std::string& why)
{
    return {why, 2};
}

Error
failure(const std::string& why)
{
    return {why, 1};
}

/// The memory a render of `scene` needs, in bytes: the large buffers only
/// (the EXR's pixels, the display image, a background plate and, while it
/// is read, its source), each width × height × channels × bytes.  Counted
/// in 64 bits: width and height are at most 65536 (2³² pixels), so a
/// product could overflow only with about 2²⁸ layers, far more than a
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
    if (want_exr) // colour channels half or float, Z float
        bytes
            += pixels
               * ((4 + 4 * uint64_t(scene.layers.size())) * (half ? 2 : 4) + 4);
    // Display outputs: float RGBA, then a JPEG's float RGB or the writer's
    // 8- or 16-bit copy.
    if (want_display)
        bytes += pixels * 4 * (4 + 4);
    // A background plate: float RGBA of the whole frame, and its source
    // while it is resized.
    if (!scene.background.image.empty())
        bytes += uint64_t(scene.camera.width) * scene.camera.height * 4 * 4
                 * 2;
    return bytes;
}

/// Half of the physical memory: the default limit of --max-memory, so a
/// mistyped resolution is refused instead of driving the machine into swap
/// or the OOM killer.
uint64_t
default_memory_limit()
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || size <= 0)
        return UINT64_MAX;
    return uint64_t(pages) * uint64_t(size) / 2;
}

std::string
size_text(uint64_t bytes)
{
    char buf[64];
    if (bytes >= (uint64_t(1) << 30))
        std::snprintf(buf, sizeof(buf), "%.1f GiB", bytes / 1073741824.0);
    else
        std::snprintf(buf, sizeof(buf), "%.1f MiB", bytes / 1048576.0);
    return buf;
}

/// Let OpenImageIO find the gardner plug-in (for `gardner:` backgrounds)
/// next to this program, in the build tree or where it is installed, when
/// the search path ($OIIO_LIBRARY_PATH, as the README sets it) does not
/// already hold it: OpenImageIO compares plug-ins by path, and the same
/// file under two spellings is reported as "gardner had multiple plugins".
void
add_plugin_paths()
{
    auto has_plugin = [](const std::string& dir) {
        return !dir.empty()
               && access((dir + "/gardner.imageio.so").c_str(), R_OK) == 0;
    };
    std::string path;
    OIIO::getattribute("plugin_searchpath", path);
    const char* env = std::getenv("OIIO_LIBRARY_PATH");
    for (const std::string& list : {path, std::string(env ? env : "")}) {
        size_t start = 0;
        while (start <= list.size()) {
            size_t end = list.find_first_of(":;", start);
            if (end == std::string::npos)
                end = list.size();
            if (has_plugin(list.substr(start, end - start)))
                return;
            start = end + 1;
        }
    }
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
    if (n <= 0)
        return;
    exe[n]          = 0;
    std::string dir = exe;
    dir             = dir.substr(0, dir.find_last_of('/'));
    for (const char* rel : {"/../../plugins", "/../lib/OpenImageIO-plugins"}) {
        char real[4096];
        if (realpath((dir + rel).c_str(), real) && has_plugin(real)) {
            OIIO::attribute("plugin_searchpath",
                            path + (path.empty() ? "" : ":") + real);
            return;
        }
    }
}

/// What the outputs' headers say about the render.  The prefix is not
/// `gardner:`: OpenImageIO's writers drop attributes named after another
/// format, and `gardner` is the plug-in's.
OIIO::ParamValueList
metadata(const Scene& scene, const ColorPipeline& color, const Options& o)
{
    OIIO::ParamValueList m;
    m.attribute("Software",
                std::string("gardner-composite ") + GARDNER_VERSION);
    m.attribute("composite:scene", scene.source);
    m.attribute("composite:colorconfig", color.config_description());
    m.attribute("composite:working_space", color.working_space());
    const CameraDesc& c = scene.camera;
    std::string cam     = (c.orthographic ? "orthographic" : "pinhole")
                      + std::string(" position=") + gardner::format_vec3(c.position);
    if (c.look_at)
        cam += " look_at=" + gardner::format_vec3(*c.look_at) + " up=" + gardner::format_vec3(c.up);
    else
        cam += " heading/pitch/roll=" + gardner::format_vec3({c.heading, c.pitch, c.roll});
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
            text = "type=plane altitude=" + gardner::format_number(l.altitude)
                   + " ";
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

/// The pixels to render: --region, tile I of --tile's grid (parts.h), or
/// the whole frame.
Error
frame_region(const Options& o, int W, int H, PixelRect& part)
{
    part = {0, W, 0, H};
    std::string why;
    if (o.tiles) {
        why = tile_rect(o.tile, o.tiles, W, H, part);
        if (!why.empty())
            return usage_error("--tile " + std::to_string(o.tile) + "/"
                               + std::to_string(o.tiles) + ": " + why);
    } else if (!o.region_text.empty()) {
        why = parse_region(o.region_text, W, H, part);
        if (!why.empty())
            return usage_error("--region: '" + o.region_text + "'; " + why);
    }
    return {};
}

/// The scene as messages name it.
std::string
scene_name(const Options& o)
{
    return o.default_scene ? "default scene" : o.scene_file;
}

/// Parse the scene at `time`, with --res applied; the error names the
/// scene (and the frame, `frame` >= 0).
Error
load_frame_scene(const Options& o, const Json& document,
                 const std::string& base_dir, double time, int frame,
                 Scene& scene)
{
    scene.source    = o.default_scene ? "built-in default scene" : o.scene_file;
    std::string err = parse_scene(document, base_dir, scene, time);
    if (!err.empty())
        return failure(scene_name(o)
                       + (frame >= 0 ? " at frame " + std::to_string(frame)
                                     : std::string())
                       + ": " + err);
    if (o.res_w > 0) {
        scene.camera.width  = o.res_w;
        scene.camera.height = o.res_h;
    }
    return {};
}

/// One frame, planned: everything that can still be wrong is checked
/// before any pixel is rendered or any file touched.
struct FramePlan {
    Scene scene;
    PixelRect region;
    std::vector<OutputFile> files;
    bool want_exr = false, want_display = false;
    uint64_t need = 0, limit = 0; ///< bytes: estimated, allowed
};

Error
plan_frame(const Options& o, const Json& document, const std::string& base_dir,
           double time, int frame, const std::vector<std::string>& paths,
           FramePlan& plan)
{
    if (Error e = load_frame_scene(o, document, base_dir, time, frame,
                                   plan.scene))
        return e;
    const CameraDesc& cam = plan.scene.camera;
    if (Error e = frame_region(o, cam.width, cam.height, plan.region))
        return e;
    const PixelRect& r = plan.region;
    const bool partial = r.x0 != 0 || r.y0 != 0 || r.x1 != cam.width
                         || r.y1 != cam.height;
    std::set<std::string> seen;
    for (const std::string& path : paths) {
        OutputFile f;
        std::string why = plan_output(path, f);
        if (!why.empty())
            return failure("-o " + path + ": " + why);
        if (!seen.insert(path).second)
            return failure("-o " + path + ": given twice");
        if (partial && !f.exr)
            return failure("-o " + path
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
        return failure(
            scene_name(o) + ": the render needs about " + size_text(plan.need)
            + " (" + std::to_string(r.x1 - r.x0) + "x"
            + std::to_string(r.y1 - r.y0) + ", "
            + std::to_string(plan.scene.layers.size())
            + " layer(s)), more than the limit of " + size_text(plan.limit)
            + (o.max_memory ? "" : " (half of the physical memory)")
            + "; lower the resolution or raise the limit with --max-memory");
    return {};
}

/// The colour settings: the command line's, else the scene's.
Error
make_color(const Options& o, const FramePlan& plan,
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
    std::string err;
    color = ColorPipeline::Create(cs, &err);
    if (!color)
        return failure(scene_name(o) + ": " + err);
    return {};
}

/// The background plate and the renderer.
Error
make_renderer(const Options& o, const FramePlan& plan,
              const ColorPipeline& color, std::unique_ptr<Renderer>& renderer)
{
    // The estimate counted a plate's source as one frame of float RGBA;
    // its real size is known only from its header: what the limit leaves.
    const Scene& scene = plan.scene;
    Background bg;
    const uint64_t plate_source
        = scene.background.image.empty()
              ? 0
              : uint64_t(scene.camera.width) * scene.camera.height * 4 * 4;
    std::string err = prepare_background(
        scene.background, color, scene.camera.width, scene.camera.height,
        plan.limit - plan.need + plate_source, bg);
    if (!err.empty())
        return failure(scene_name(o) + ": " + err);
    renderer = Renderer::Create(scene, std::move(bg), &err);
    if (!renderer)
        return failure(scene_name(o) + ": " + err);
    return {};
}

/// OpenEXR's worldToCamera and worldToNDC of `camera` (Imath's row-vector
/// convention, p' = p·M).  Camera space is OpenEXR's: left-handed, origin
/// at the camera, +x right, +y up, +z the viewing direction.  NDC is the
/// display window's: (0, 0) its top left corner, (1, 1) its bottom right;
/// the third coordinate is 1/z for a pinhole and z for an orthographic
/// camera, so that the matrix is invertible.
void
camera_matrices(const gardner::Camera& camera, float world_to_camera[16],
                float world_to_ndc[16])
{
    const glm::dvec3 p = camera.position(), r = camera.right(),
                     u = camera.up(), f = camera.forward();
    double m[4][4] = {{r.x, u.x, f.x, 0},
                      {r.y, u.y, f.y, 0},
                      {r.z, u.z, f.z, 0},
                      {-glm::dot(p, r), -glm::dot(p, u), -glm::dot(p, f), 1}};
    // The half width and height of the image at distance 1 (pinhole) or
    // in world units (orthographic), from the ray through the top right
    // corner of the image.
    const gardner::Ray corner = camera.generate_ray(camera.width(), 0);
    const glm::dvec3 off = camera.is_orthographic() ? corner.o - p
                                                    : corner.d - f;
    const double hw = glm::dot(off, r), hh = glm::dot(off, u);
    double proj[4][4];
    if (camera.is_orthographic()) {
        // ndc = (x/(2hw) + 1/2, -y/(2hh) + 1/2, z), w = 1
        double q[4][4] = {{0.5 / hw, 0, 0, 0},
                          {0, -0.5 / hh, 0, 0},
                          {0, 0, 1, 0},
                          {0.5, 0.5, 0, 1}};
        std::memcpy(proj, q, sizeof(q));
    } else {
        // ndc·w = (x/(2hw) + z/2, -y/(2hh) + z/2, 1), w = z
        double q[4][4] = {{0.5 / hw, 0, 0, 0},
                          {0, -0.5 / hh, 0, 0},
                          {0.5, 0.5, 0, 1},
                          {0, 0, 1, 0}};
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

/// Render one frame of the scene to `paths` (the -o names with the frame
/// number in).  `frame` is -1 outside a sequence.
Error
render_frame(const Options& o, const Json& document,
             const std::string& base_dir, double time, int frame,
             const std::vector<std::string>& paths)
{
    auto t0 = std::chrono::steady_clock::now();
    // 1. The scene, then everything that can still be wrong.
    FramePlan plan;
    std::unique_ptr<ColorPipeline> color;
    std::unique_ptr<Renderer> renderer;
    if (Error e = plan_frame(o, document, base_dir, time, frame, paths, plan))
        return e;
    if (Error e = make_color(o, plan, color))
        return e;
    if (Error e = make_renderer(o, plan, *color, renderer))
        return e;
    const Scene& scene     = plan.scene;
    const PixelRect region = plan.region;

    // 2. Render.
    auto t_setup = std::chrono::steady_clock::now();
    Progress progress(stderr,
                      resolve_progress_mode(o.progress, o.quiet, o.verbose,
                                            isatty(fileno(stderr))),
                      "gardner-composite: "
                          + (frame >= 0 ? "frame " + std::to_string(frame)
                                              + ": "
                                        : std::string()));
    RenderOptions ro;
    ro.threads = o.threads;
    ro.samples = o.samples;
    ro.region  = region;
    if (progress.active())
        ro.progress = [&progress](int done, int total) {
            progress.update(done, total);
        };
    // Each finished row goes straight into the EXR's own layout and into
    // the composite's RGBA for display outputs: no full float image.
    const int W = region.x1 - region.x0, H = region.y1 - region.y0;
    const int nch = renderer->nchannels();
    std::unique_ptr<ExrImage> exr;
    if (plan.want_exr)
        exr = std::make_unique<ExrImage>(region, renderer->width(),
                                         renderer->height(),
                                         renderer->channel_names(),
                                         o.type == OIIO::TypeDesc::HALF,
                                         o.far_depth);
    PixelBuffer display; // premultiplied RGBA, working space, then display
    if (plan.want_display)
        display.allocate(size_t(W) * H * 4);
    renderer->render(ro, [&](int j, const float* row) {
        if (exr)
            exr->store_row(j, row);
        if (plan.want_display)
            for (int i = 0; i < W; ++i)
                std::copy(row + size_t(i) * nch, row + size_t(i) * nch + 4,
                          display.data() + (size_t(j - region.y0) * W + i) * 4);
    });
    progress.finish();
    auto t1 = std::chrono::steady_clock::now();

    // 3. Write every output to its temporary, then rename them all.
    OIIO::ParamValueList meta = metadata(scene, *color, o);
    if (frame >= 0)
        meta.attribute("composite:frame", frame);
    meta.attribute("composite:time", gardner::format_number(time));
    ExrHeaderExtras extras;
    extras.camera = true;
    camera_matrices(renderer->camera(), extras.world_to_camera,
                    extras.world_to_ndc);
    if (frame >= 0)
        extras.fps = o.fps;
    extras.has_chromaticities = color->chromaticities(extras.chromaticities);
    std::string err;
    {
        OutputSet outputs(std::move(plan.files)); // removes temporaries
        if (plan.want_display)
            color->to_display(display.data(), size_t(W) * H);
        for (OutputFile& f : outputs.files()) {
            std::string why;
            if (f.exr) {
                why = outputs.write_exr(f, *exr, o.compression, meta, extras);
            } else {
                OIIO::ParamValueList m = meta;
                m.attribute("composite:display", color->display());
                m.attribute("composite:view", color->view());
                if (!color->look().empty())
                    m.attribute("composite:look", color->look());
                why = outputs.write_display(f, display.data(), W, H, m);
            }
            if (!why.empty()) {
                err = "-o " + f.path + ": " + why;
                break;
            }
        }
        if (err.empty())
            err = outputs.commit();
    }
    if (!err.empty())
        return failure(err);
    auto t2 = std::chrono::steady_clock::now();
    if (o.verbose || (!o.quiet && isatty(fileno(stderr))))
        std::fprintf(stderr,
                     "gardner-composite: %s%dx%d, %zu layer(s), %zu visible "
                     "ellipsoid(s): setup %.2f s, render %.2f s, write "
                     "%.2f s\n",
                     frame >= 0 ? ("frame " + std::to_string(frame) + ": ").c_str()
                                : "",
                     W, H, scene.layers.size(), renderer->visible_ellipsoids(),
                     std::chrono::duration<double>(t_setup - t0).count()
                         + g_parse_seconds,
                     std::chrono::duration<double>(t1 - t_setup).count(),
                     std::chrono::duration<double>(t2 - t1).count());
    g_parse_seconds = 0;
    return {};
}

/// The whole run: one frame or a sequence.
Error
run(const Options& o)
{
    std::string text, base_dir;
    if (o.default_scene) {
        text = default_scene_text();
    } else {
        std::string err = read_scene_file(o.scene_file, text, base_dir);
        if (!err.empty())
            return failure(o.scene_file + ": " + err);
    }
    // The text is parsed once; each frame reads its scene from the
    // document.
    Json document;
    auto t_parse = std::chrono::steady_clock::now();
    try {
        document        = parse_json(text);
        g_parse_seconds = std::chrono::duration<double>(
                              std::chrono::steady_clock::now() - t_parse)
                              .count();
    } catch (const SceneError& e) {
        return failure(scene_name(o) + ": " + e.what());
    }
    text = std::string();
    if (o.frames.empty())
        return render_frame(o, document, base_dir, o.time, -1, o.outputs);

    // A sequence: before the first frame is rendered, every output's folder
    // and name (at the first and the last frame, whose number is the
    // longest; at every frame where the folder holds the number) ...
    auto frame_paths = [&o](int f) {
        std::vector<std::string> paths;
        for (const std::string& p : o.outputs)
            paths.push_back(frame_file_name(p, f, o.frame_padding));
        return paths;
    };
    auto folder = [](const std::string& p) {
        return p.substr(0, p.find_last_of('/') + 1);
    };
    const int first = *std::min_element(o.frames.begin(), o.frames.end());
    const int last  = *std::max_element(o.frames.begin(), o.frames.end());
    for (size_t k = 0; k < o.outputs.size(); ++k) {
        bool per_frame
            = folder(frame_paths(first)[k]) != folder(frame_paths(last)[k]);
        std::set<std::string> folders;
        for (int f : per_frame ? o.frames : std::vector<int> {first, last}) {
            std::string path = frame_paths(f)[k];
            if (per_frame && !folders.insert(folder(path)).second)
                continue;
            OutputFile plan;
            std::string why = plan_output(path, plan);
            if (!why.empty())
                return failure("-o " + path + ": " + why);
        }
    }
    // ... and the scene at every frame where a keyframed value changes,
    // and at the first and last of the rest (animation.h), so that a value
    // that goes wrong late in the range stops the run before any file is
    // written.  A long check shows its progress.
    std::vector<int> check = frames_to_check(document, o.frames, o.fps);
    {
        ProgressMode mode = resolve_progress_mode(o.progress, o.quiet,
                                                  o.verbose,
                                                  isatty(fileno(stderr)));
        Progress progress(stderr,
                          check.size() >= 2000 ? mode : ProgressMode::None,
                          "gardner-composite: checking: ");
        if (progress.active())
            std::fprintf(stderr,
                         "gardner-composite: checking the scene at %zu "
                         "frame(s)\n",
                         check.size());
        for (size_t k = 0; k < check.size(); ++k) {
            Scene scene;
            if (Error e = load_frame_scene(o, document, base_dir,
                                           check[k] / o.fps, check[k], scene)) {
                progress.finish();
                return e;
            }
            if (k % 500 == 0)
                progress.update(int(k), int(check.size()));
        }
        progress.update(int(check.size()), int(check.size()));
        progress.finish();
    }
    for (int f : o.frames)
        if (Error e = render_frame(o, document, base_dir, f / o.fps, f,
                                   frame_paths(f)))
            return e;
    return {};
}

} // namespace

int
main(int argc, char** argv)
{
    Options o;
    std::string why;
    switch (parse_command_line(argc, (const char**)argv, o, why)) {
    case ParseStatus::Done: return 0;
    case ParseStatus::Error:
        std::fprintf(stderr,
                     "gardner-composite: %s\n(see gardner-composite --help)\n",
                     why.c_str());
        return 2;
    case ParseStatus::Run: break;
    }
    if (o.print_default_scene) {
        std::fputs(default_scene_text().c_str(), stdout);
        return 0;
    }
    for (const std::string& w : o.warnings)
        std::fprintf(stderr, "gardner-composite: warning: %s\n", w.c_str());
    add_plugin_paths();
    Error e = run(o);
    if (e)
        std::fprintf(stderr, "gardner-composite: %s\n", e.why.c_str());
    return e.status;
}
