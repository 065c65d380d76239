// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "options.h"

#include "cleanup.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace gardner::aa {

namespace {

const char* kUsage = R"(usage: gardner-aa [options] [key=value ...]

Measure the Gardner texture's antialiasing (the series filtered against the
footprint, model.md §5) in the scenes sky, sky_rotated, zoom and ellipsoids:
each aa mode at one sample per pixel (with the model's keys: revision 2's
aa_phase=filter and aa_widen=12 unless given), and revision 1's modes, against
a reference of N x N stratified aa=none samples per pixel (box filter), next
to a 4x4 stratified aa=none render and to OpenImageIO's TextureSystem
(trilinear, anisotropic) on a maketx texture.

Options:
  --scenes LIST       comma-separated: sky, sky_rotated, zoom, ellipsoids
                      (default all)
  --res WxH           sky and ellipsoid images (default 512x256)
  --zoom-res WxH      each zoom frame (default 128x128)
  --zoom-frames N     frames of the zoom sweep, 2..64 (default 12)
  --ref N             the reference's N x N samples per pixel, a multiple of
                      4 in 4..64 (default 16)
  --frames N          frames of the sky and ellipsoid cameras moving forward,
                      for flicker, 0..256 (default 8; 0 or 1: none)
  --frame-res WxH     their size (default half of --res)
  --frame-ref N       their reference's N x N, 1..64 (default 8)
  --no-revision-1     no rows truncate r1, fade r1, box r1 (model.md §5's
                      first revision: aa_phase=carson, aa_widen=0, fade
                      over q*pi/2..q*pi)
  --no-erf            no row box+erf (box with TR the expectation of eq.
                      9/11's ramp over a normal T of the removed variance,
                      instead of aa_widen's wider D)
  --sidebands         add the row box+sb: every term's Jacobi-Anger sidebands
                      each weighted by the box filter of its own wave vector
                      (an experiment of docs/aa.md; some 50x slower)
  --no-texture-system no bake, maketx or TextureSystem rows
  --bake-max N        largest side of the baked texture, 16..16384
                      (default 4096)
  --time SECONDS      minimum duration of each timing run, 0..60 (default
                      0.1; each figure is the best of three runs)
  --threads N         render threads, 0..1024 (default 0: every core)
  --out DIR           write table.txt, table.csv, profile.csv and images
                      there (created if missing; nothing is written if the
                      run fails)
  -q, --quiet         no progress on stderr
  -h, --help          this text

key=value           a model key (model names, as in the plug-in: seed=3,
                    terms=8, t1=0.3, ...; not aa, which every row sets) or a
                    scene key: altitude, camera_height, heading, pitch,
                    roll, fov, step, zoom=NU0,NU1, zoom_center=X,Y,
                    field_pitch, field_fov
)";

} // namespace

[[noreturn]] void
usage_error(const std::string& why)
{
    cleanup_now();
    std::fprintf(stderr,
                 "gardner-aa: %s\n(gardner-aa --help lists the "
                 "options)\n",
                 why.c_str());
    std::exit(2);
}

namespace {

std::string
option_message(const std::string& opt, const std::string& value,
               const std::string& expected)
{
    return "option '" + opt + "': '" + value + "' is not valid; expected "
           + expected;
}

int
parse_int(const std::string& opt, const std::string& v, int lo, int hi)
{
    int64_t x;
    if (!parse_integer(v, x).empty() || x < lo || x > hi)
        usage_error(option_message(opt, v,
                                   "an integer in " + std::to_string(lo) + ".."
                                       + std::to_string(hi)));
    return int(x);
}

double
parse_real(const std::string& opt, const std::string& v, double lo, double hi)
{
    double x;
    if (!parse_number(v, x).empty() || x < lo || x > hi) {
        char buf[96];
        std::snprintf(buf, sizeof(buf), "a number in [%g, %g]", lo, hi);
        usage_error(option_message(opt, v, buf));
    }
    return x;
}

void
parse_res(const std::string& opt, const std::string& v, int& w, int& h)
{
    size_t x = v.find('x');
    int64_t a, b;
    if (x == std::string::npos || !parse_integer(v.substr(0, x), a).empty()
        || !parse_integer(v.substr(x + 1), b).empty() || a < 2 || b < 2
        || a > 8192 || b > 8192)
        usage_error(option_message(opt, v, "WxH with W, H in 2..8192"));
    w = int(a);
    h = int(b);
}

} // namespace

Options
parse_args(int argc, char** argv)
{
    Options o;
    o.command = "gardner-aa";
    for (int k = 1; k < argc; ++k)
        o.command += std::string(" ") + argv[k];
    auto value = [&](int& k) -> std::string {
        if (k + 1 >= argc)
            usage_error("option '" + std::string(argv[k]) + "' needs a value");
        return argv[++k];
    };
    for (int k = 1; k < argc; ++k) {
        std::string a = argv[k];
        if (a == "-h" || a == "--help") {
            std::fputs(kUsage, stdout);
            std::exit(0);
        } else if (a == "-q" || a == "--quiet") {
            o.quiet = true;
        } else if (a == "--scenes") {
            std::string v = value(k);
            o.scenes.clear();
            size_t start = 0;
            while (true) {
                size_t comma  = v.find(',', start);
                std::string s = v.substr(start, comma - start);
                if (s != "sky" && s != "sky_rotated" && s != "zoom"
                    && s != "ellipsoids")
                    usage_error(option_message(
                        "--scenes", v,
                        "a comma-separated list of sky, sky_rotated, zoom, "
                        "ellipsoids"));
                for (auto& seen : o.scenes)
                    if (seen == s)
                        usage_error(
                            option_message("--scenes", v, "each scene once"));
                o.scenes.push_back(s);
                if (comma == std::string::npos)
                    break;
                start = comma + 1;
            }
        } else if (a == "--res") {
            parse_res(a, value(k), o.width, o.height);
        } else if (a == "--zoom-res") {
            parse_res(a, value(k), o.zoom_width, o.zoom_height);
        } else if (a == "--frame-res") {
            parse_res(a, value(k), o.frame_width, o.frame_height);
        } else if (a == "--zoom-frames") {
            o.zoom_frames = parse_int(a, value(k), 2, 64);
        } else if (a == "--ref") {
            std::string v = value(k);
            o.ref         = parse_int(a, v, 4, 64);
            if (o.ref % 4)
                usage_error(option_message(a, v,
                                           "a multiple of 4 in 4..64 "
                                           "(the spectrum's fine grid "
                                           "has 4 points per pixel)"));
        } else if (a == "--frames") {
            o.frames = parse_int(a, value(k), 0, 256);
        } else if (a == "--frame-ref") {
            o.frame_ref = parse_int(a, value(k), 1, 64);
        } else if (a == "--no-revision-1") {
            o.revision1 = false;
        } else if (a == "--no-erf") {
            o.expect_row = false;
        } else if (a == "--sidebands") {
            o.sideband_row = true;
        } else if (a == "--no-texture-system") {
            o.texture_system = false;
        } else if (a == "--bake-max") {
            o.bake_max = parse_int(a, value(k), 16, 16384);
        } else if (a == "--time") {
            o.time = parse_real(a, value(k), 0, 60);
        } else if (a == "--threads") {
            o.threads = parse_int(a, value(k), 0, 1024);
        } else if (a == "--out") {
            o.out = value(k);
            if (o.out.empty())
                usage_error("option '--out': expected a folder name");
        } else if (!a.empty() && a[0] == '-') {
            usage_error("unknown option '" + a + "'");
        } else {
            size_t eq = a.find('=');
            if (eq == std::string::npos || eq == 0)
                usage_error("'" + a + "' is neither an option nor key=value");
            std::string key = a.substr(0, eq), v = a.substr(eq + 1);
            if (key == "aa")
                usage_error("key 'aa': every row sets its own mode; use "
                            "aa_cutoff for the cutoff");
            bool known;
            std::string err = set_scene_param(o.scene, key, v, known);
            if (!known) {
                if (!is_model_key(key))
                    usage_error("unknown key '" + key + "' (in '" + a
                                + "'); expected a model key (model names) or "
                                  "a scene key: altitude, camera_height, "
                                  "heading, pitch, roll, fov, step, zoom, "
                                  "zoom_center, field_pitch, field_fov");
                err = set_param(o.model, key, v);
            }
            if (!err.empty())
                usage_error(err);
        }
    }
    if (o.frame_width == 0) {
        o.frame_width  = std::max(2, o.width / 2);
        o.frame_height = std::max(2, o.height / 2);
    }
    return o;
}

} // namespace gardner::aa
