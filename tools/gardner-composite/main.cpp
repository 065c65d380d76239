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

const char* kUsage
    = R"(usage: gardner-composite [options] SCENE.json -o FILE [-o FILE ...]
       gardner-composite [options] --default-scene -o FILE [-o FILE ...]

Render a Gardner cloud scene (a JSON file of at most 256 MiB, or - for
standard input).  Outputs by extension:
  .exr               scene-linear, working space: R,G,B,A, <layer>.R,G,B,A, Z
  .png .jpg .tif     display-referred through the OCIO display and view

Options:
  -o FILE              an output (several allowed)
  --default-scene      render the built-in default scene
  --print-default-scene
                       print the built-in default scene (JSON) and exit
  --type half|float    EXR channel type (default half; Z is always float)
  --compression NAME   EXR compression: none, rle, zips, zip, piz, pxr24,
                       b44, b44a, dwaa, dwab; zip and zips may add
                       :LEVEL (1..9) (default zip)
  --samples N          N x N samples per pixel (default 1: antialiasing is
                       the texture's own series truncation)
  --res WxH            override camera.resolution
  --threads N          render threads (default: every core)

Sequences and render farms:
  --frames LIST        render these frames (oiiotool's syntax: 1-240,
                       1-240x2, 1,5,9); every -o then needs a frame-number
                       wildcard: # (4 digits each, as in oiiotool), @ (one
                       digit each) or %04d
  --fps N              frames per second: frame F is at time F/N seconds
                       (default 24)
  --framepadding N     digits of a # or @ wildcard, as oiiotool's option
                       (default: 4 per #, 1 per @)
  --time SECONDS       the time of a single frame (default 0)
  --region X0,Y0,X1,Y1 render only pixels X0 <= x < X1, Y0 <= y < Y1 (an
                       OpenEXR whose data window is the region)
  --tile I/N           render only tile I (1..N) of an N-tile grid
                       (rows x columns, as square as N allows)
  --max-memory SIZE    refuse to render when the estimated memory exceeds
                       SIZE (bytes, or with K, M, G, T; default half of
                       the physical memory)
  --colorconfig FILE   OpenColorIO config (default: $OCIO, else the one
                       shipped with gardner)
  --working-space NAME, --display NAME, --view NAME, --look NAME
                       override the scene's color settings
  -q, --quiet          no progress bar, no summary (both are drawn only on
                       a terminal anyway)
  -v, --verbose        the summary line (sizes and times) even when stderr
                       is not a terminal
  -h, --help           this text
  --version            the version
)";

/// The time the scene text took to parse (once for all frames), counted
/// in the first frame's setup time, then 0.
double g_parse_seconds = 0;

[[noreturn]] void
usage_error(const std::string& why)
{
    std::fprintf(stderr, "gardner-composite: %s\n%s", why.c_str(), kUsage);
    std::exit(2);
}

[[noreturn]] void
fatal(const std::string& why)
{
    std::fprintf(stderr, "gardner-composite: %s\n", why.c_str());
    std::exit(1);
}

struct Options {
    std::string scene_file;
    bool default_scene = false;
    std::vector<std::string> outputs;
    OIIO::TypeDesc type     = OIIO::TypeDesc::HALF;
    std::string compression = "zip";
    int samples = 1, threads = 0;
    int res_w = 0, res_h = 0;
    uint64_t max_memory = 0; ///< 0: half of physical memory
    bool quiet = false, verbose = false;
    std::vector<int> frames;  ///< empty: one frame at `time`
    double fps = 24, time = 0;
    bool time_given = false;
    int frame_padding = 0;  ///< 0: oiiotool's (4 per #)
    std::string region_text;  ///< --region, as given
    int tile = 0, tiles = 0;  ///< --tile I/N
    ColorSettings color;
};

int
parse_int(const std::string& opt, const std::string& text, int lo, int hi)
{
    int64_t v;
    if (!gardner::parse_integer(text, v).empty() || v < lo || v > hi)
        usage_error(opt + ": '" + text + "' is not an integer in "
                    + std::to_string(lo) + ".." + std::to_string(hi));
    return int(v);
}

/// `SIZE` of --max-memory: a whole number of bytes, or with a K, M, G or T
/// suffix (powers of 1024).
uint64_t
parse_size(const std::string& opt, const std::string& text)
{
    std::string digits = text;
    uint64_t unit      = 1;
    if (!digits.empty()) {
        const char* units = "KMGT";
        const char* u
            = std::strchr(units, std::toupper((unsigned char)digits.back()));
        if (u && *u) {
            unit = uint64_t(1) << (10 * (u - units + 1));
            digits.pop_back();
        }
    }
    int64_t v;
    if (!gardner::parse_integer(digits, v).empty() || v < 1
        || uint64_t(v) > UINT64_MAX / unit)
        usage_error(opt + ": '" + text
                    + "' is not a size; expected a whole "
                      "number of bytes >= 1, optionally with K, M, G or T");
    return uint64_t(v) * unit;
}

Options
parse_args(int argc, char** argv)
{
    Options o;
    auto value = [&](int& k) -> std::string {
        if (k + 1 >= argc)
            usage_error(std::string(argv[k]) + " needs a value");
        return argv[++k];
    };
    for (int k = 1; k < argc; ++k) {
        std::string a = argv[k];
        if (a == "-o")
            o.outputs.push_back(value(k));
        else if (a == "--default-scene")
            o.default_scene = true;
        else if (a == "--print-default-scene") {
            std::fputs(default_scene_text().c_str(), stdout);
            std::exit(0);
        } else if (a == "--type") {
            std::string t = value(k);
            if (t == "half")
                o.type = OIIO::TypeDesc::HALF;
            else if (t == "float")
                o.type = OIIO::TypeDesc::FLOAT;
            else
                usage_error("--type: '" + t + "'; expected half or float");
        } else if (a == "--compression") {
            o.compression = value(k);
            bool ok       = is_exr_compression(o.compression);
            if (!ok)
                usage_error("--compression: '" + o.compression
                            + "'; expected none, rle, zips, zip, piz, pxr24, "
                              "b44, b44a, dwaa or dwab (zip and zips may "
                              "add :LEVEL, 1..9)");
        } else if (a == "--samples")
            o.samples = parse_int(a, value(k), 1, 64);
        else if (a == "--threads")
            o.threads = parse_int(a, value(k), 1, 1024);
        else if (a == "--res") {
            std::string r = value(k);
            size_t x      = r.find('x');
            if (x == std::string::npos)
                usage_error("--res: '" + r + "'; expected WxH");
            o.res_w = parse_int(a, r.substr(0, x), 1, 65536);
            o.res_h = parse_int(a, r.substr(x + 1), 1, 65536);
        } else if (a == "--frames") {
            std::string f   = value(k);
            std::string why = parse_frames(f, o.frames);
            if (!why.empty())
                usage_error("--frames: " + why);
        } else if (a == "--fps") {
            std::string f = value(k);
            if (!gardner::parse_number(f, o.fps).empty() || !(o.fps > 0))
                usage_error("--fps: '" + f + "' is not a number > 0");
        } else if (a == "--framepadding")
            o.frame_padding = parse_int(a, value(k), 1, 20);
        else if (a == "--time") {
            std::string t = value(k);
            if (!gardner::parse_number(t, o.time).empty())
                usage_error("--time: '" + t + "' is not a number of seconds");
            o.time_given = true;
        } else if (a == "--region")
            o.region_text = value(k);
        else if (a == "--tile") {
            std::string t = value(k);
            size_t slash  = t.find('/');
            int64_t i, n;
            if (slash == std::string::npos
                || !gardner::parse_integer(t.substr(0, slash), i).empty()
                || !gardner::parse_integer(t.substr(slash + 1), n).empty()
                || n < 1 || n > 65536 || i < 1 || i > n)
                usage_error("--tile: '" + t
                            + "'; expected I/N with N in 1..65536 and I in "
                              "1..N (tile I of N)");
            o.tile = int(i), o.tiles = int(n);
        } else if (a == "--max-memory")
            o.max_memory = parse_size(a, value(k));
        else if (a == "--colorconfig")
            o.color.config_file = value(k);
        else if (a == "--working-space")
            o.color.working_space = value(k), o.color.working_space_from = a;
        else if (a == "--display")
            o.color.display = value(k), o.color.display_from = a;
        else if (a == "--view")
            o.color.view = value(k), o.color.view_from = a;
        else if (a == "--look")
            o.color.look = value(k), o.color.look_from = a;
        else if (a == "-q" || a == "--quiet")
            o.quiet = true;
        else if (a == "-v" || a == "--verbose")
            o.verbose = true;
        else if (a == "-h" || a == "--help") {
            std::fputs(kUsage, stdout);
            std::exit(0);
        } else if (a == "--version") {
            std::printf("gardner-composite %s\n", GARDNER_VERSION);
            std::exit(0);
        } else if (a.size() > 1 && a[0] == '-')
            usage_error("unknown option '" + a + "'");
        else if (o.scene_file.empty())
            o.scene_file = a;
        else
            usage_error("one scene file only (got '" + o.scene_file + "' and '"
                        + a + "')");
    }
    if (o.default_scene && !o.scene_file.empty())
        usage_error("give a scene file or --default-scene, not both");
    if (!o.default_scene && o.scene_file.empty())
        usage_error("no scene: give a scene file or --default-scene");
    if (o.outputs.empty())
        usage_error("no output: give -o FILE");
    if (!o.frames.empty() && o.time_given)
        usage_error("give --frames or --time, not both");
    if (!o.region_text.empty() && o.tiles)
        usage_error("give --region or --tile, not both");
    if (o.frames.size() > 1)
        for (const std::string& out : o.outputs)
            if (!has_frame_pattern(out))
                usage_error("-o " + out
                            + ": with several --frames every output needs a "
                              "frame-number wildcard (# for 4 digits, @ for "
                              "one, or %04d)");
    return o;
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
PixelRect
frame_region(const Options& o, int W, int H)
{
    PixelRect part {0, W, 0, H};
    std::string why;
    if (o.tiles) {
        why = tile_rect(o.tile, o.tiles, W, H, part);
        if (!why.empty())
            usage_error("--tile " + std::to_string(o.tile) + "/"
                        + std::to_string(o.tiles) + ": " + why);
    } else if (!o.region_text.empty()) {
        why = parse_region(o.region_text, W, H, part);
        if (!why.empty())
            usage_error("--region: '" + o.region_text + "'; " + why);
    }
    return part;
}

/// Parse the scene at `time`, with --res applied; exits naming the scene
/// on an error.
Scene
load_frame_scene(const Options& o, const Json& document,
                 const std::string& base_dir, double time, int frame,
                 ProgressBar* bar = nullptr)
{
    Scene scene;
    scene.source    = o.default_scene ? "built-in default scene" : o.scene_file;
    std::string err = parse_scene(document, base_dir, scene, time);
    std::string where = o.default_scene ? "default scene" : o.scene_file;
    if (frame >= 0)
        where += " at frame " + std::to_string(frame);
    if (!err.empty()) {
        if (bar)
            bar->finish();
        fatal(where + ": " + err);
    }
    if (o.res_w > 0) {
        scene.camera.width  = o.res_w;
        scene.camera.height = o.res_h;
    }
    return scene;
}

/// Render one frame of the scene to `paths` (the -o names with the frame
/// number in).  `frame` is -1 outside a sequence.
void
render_frame(const Options& o, const Json& document,
             const std::string& base_dir, double time, int frame,
             const std::vector<std::string>& paths)
{
    auto t0 = std::chrono::steady_clock::now();
    // 1. The scene, then everything that can still be wrong, before any
    //    pixel is rendered or any file touched.
    Scene scene = load_frame_scene(o, document, base_dir, time, frame);
    std::string where = o.default_scene ? "default scene" : o.scene_file;
    std::string err;
    const PixelRect region
        = frame_region(o, scene.camera.width, scene.camera.height);
    const bool partial = region.x0 != 0 || region.y0 != 0
                         || region.x1 != scene.camera.width
                         || region.y1 != scene.camera.height;

    std::vector<OutputFile> files;
    std::set<std::string> seen;
    for (const std::string& path : paths) {
        OutputFile f;
        std::string why = plan_output(path, f);
        if (!why.empty())
            fatal("-o " + path + ": " + why);
        if (!seen.insert(path).second)
            fatal("-o " + path + ": given twice");
        if (partial && !f.exr)
            fatal("-o " + path
                  + ": a part of a frame (--region, --tile) is written only "
                    "as OpenEXR, whose data window keeps its place in the "
                    "frame; make the display image from the assembled "
                    "frame");
        files.push_back(f);
    }

    uint64_t need = estimate_memory(scene, region, files,
                                    o.type == OIIO::TypeDesc::HALF);
    uint64_t limit = o.max_memory ? o.max_memory : default_memory_limit();
    if (need > limit)
        fatal(where + ": the render needs about " + size_text(need) + " ("
              + std::to_string(region.x1 - region.x0) + "x"
              + std::to_string(region.y1 - region.y0) + ", "
              + std::to_string(scene.layers.size()) + " layer(s)), more than "
              + "the limit of " + size_text(limit)
              + (o.max_memory ? "" : " (half of the physical memory)")
              + "; lower the resolution or raise the limit with --max-memory");

    ColorSettings cs = o.color;
    auto pick        = [](std::string& value, std::string& from,
                   const std::string& scene_value, const char* path) {
        if (value.empty() && !scene_value.empty()) {
            value = scene_value;
            from  = path;
        }
    };
    pick(cs.working_space, cs.working_space_from, scene.color.working_space,
         "color.working_space");
    pick(cs.display, cs.display_from, scene.color.display, "color.display");
    pick(cs.view, cs.view_from, scene.color.view, "color.view");
    pick(cs.look, cs.look_from, scene.color.look, "color.look");
    cs.display_outputs = false;
    for (const OutputFile& f : files)
        cs.display_outputs |= !f.exr;
    std::unique_ptr<ColorPipeline> color = ColorPipeline::Create(cs, &err);
    if (!color)
        fatal(where + ": " + err);

    // The estimate counted a plate's source as one frame of float RGBA;
    // its real size is known only from its header: what the limit leaves.
    Background bg;
    const uint64_t plate_source
        = scene.background.image.empty()
              ? 0
              : uint64_t(scene.camera.width) * scene.camera.height * 4 * 4;
    err = prepare_background(scene.background, *color, scene.camera.width,
                             scene.camera.height, limit - need + plate_source,
                             bg);
    if (!err.empty())
        fatal(where + ": " + err);
    std::unique_ptr<Renderer> renderer
        = Renderer::Create(scene, std::move(bg), &err);
    if (!renderer)
        fatal(where + ": " + err);

    // 2. Render.
    auto t_setup = std::chrono::steady_clock::now();
    ProgressBar bar(stderr, !o.quiet);
    RenderOptions ro;
    ro.threads = o.threads;
    ro.samples = o.samples;
    ro.region  = region;
    if (bar.active())
        ro.progress = [&bar](int done, int total) { bar.update(done, total); };
    // Each finished row goes straight into the EXR's own layout and into
    // the composite's RGBA for display outputs: no full float image.
    const int W = region.x1 - region.x0, H = region.y1 - region.y0;
    const int nch = renderer->nchannels();
    bool want_exr = false, want_display = false;
    for (const OutputFile& f : files)
        (f.exr ? want_exr : want_display) = true;
    std::unique_ptr<ExrImage> exr;
    if (want_exr)
        exr = std::make_unique<ExrImage>(
            region, renderer->width(), renderer->height(),
            renderer->channel_names(), o.type == OIIO::TypeDesc::HALF);
    PixelBuffer display; // premultiplied RGBA, working space, then display
    if (want_display)
        display.allocate(size_t(W) * H * 4);
    renderer->render(ro, [&](int j, const float* row) {
        if (exr)
            exr->store_row(j, row);
        if (want_display)
            for (int i = 0; i < W; ++i)
                std::copy(row + size_t(i) * nch, row + size_t(i) * nch + 4,
                          display.data() + (size_t(j - region.y0) * W + i) * 4);
    });
    bar.finish();
    auto t1 = std::chrono::steady_clock::now();

    // 3. Write every output to its temporary, then rename them all.
    OIIO::ParamValueList meta = metadata(scene, *color, o);
    if (frame >= 0)
        meta.attribute("composite:frame", frame);
    meta.attribute("composite:time", gardner::format_number(time));
    {
        OutputSet outputs(std::move(files)); // removes temporaries on error
        if (want_display)
            color->to_display(display.data(), size_t(W) * H);
        for (OutputFile& f : outputs.files()) {
            std::string why;
            if (f.exr) {
                why = outputs.write_exr(f, *exr, o.compression, meta,
                                        color->working_space());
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
        fatal(err);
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
}

} // namespace

int
main(int argc, char** argv)
{
    Options o = parse_args(argc, argv);
    add_plugin_paths();

    std::string text, base_dir;
    if (o.default_scene) {
        text = default_scene_text();
    } else {
        std::string err = read_scene_file(o.scene_file, text, base_dir);
        if (!err.empty())
            fatal(o.scene_file + ": " + err);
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
        fatal((o.default_scene ? "default scene" : o.scene_file) + ": "
              + e.what());
    }
    text = std::string();
    if (o.frames.empty()) {
        render_frame(o, document, base_dir, o.time, -1, o.outputs);
        return 0;
    }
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
                fatal("-o " + path + ": " + why);
        }
    }
    // ... and the scene at every frame where a keyframed value changes,
    // and at the first and last of the rest (animation.h), so that a value
    // that goes wrong late in the range stops the run before any file is
    // written.  A long check shows its progress.
    std::vector<int> check = frames_to_check(document, o.frames, o.fps);
    {
        ProgressBar bar(stderr, !o.quiet && check.size() >= 2000);
        if (bar.active())
            std::fprintf(stderr,
                         "gardner-composite: checking the scene at %zu "
                         "frame(s)\n",
                         check.size());
        for (size_t k = 0; k < check.size(); ++k) {
            load_frame_scene(o, document, base_dir, check[k] / o.fps, check[k],
                             &bar);
            if (k % 500 == 0)
                bar.update(int(k), int(check.size()));
        }
        bar.finish();
    }
    for (int f : o.frames)
        render_frame(o, document, base_dir, f / o.fps, f, frame_paths(f));
    return 0;
}
