// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "command_line.h"

#include "output.h"

#include "gardner/scene/sequence.h"

#include "common/program.h"
#include "gardner/params.h"
#include "gardner/version.h"

#include <OpenImageIO/argparse.h>

#include <cctype>
#include <cmath>
#include <cstring>

namespace gardner::composite {

namespace {

    /// `text` as an integer in [lo, hi] into `out`: OK, or why not.
    Status parse_int(const std::string& opt, const std::string& text, int lo,
                     int hi, int& out)
    {
        int64_t v;
        if (!gardner::parse_integer(text, v).ok() || v < lo || v > hi)
            return Status::usage(opt + ": '" + text + "' is not an integer in "
                                 + std::to_string(lo) + ".."
                                 + std::to_string(hi));
        out = int(v);
        return {};
    }

    /// `SIZE` of --max-memory: a whole number of bytes, or with a K, M, G or T
    /// suffix (powers of 1024).
    Status parse_size(const std::string& opt, const std::string& text,
                      uint64_t& out)
    {
        std::string digits = text;
        uint64_t unit      = 1;
        if (!digits.empty()) {
            const char* units = "KMGT";
            const char* u
                = std::strchr(units,
                              std::toupper((unsigned char)digits.back()));
            if (u && *u) {
                unit = uint64_t(1) << (10 * (u - units + 1));
                digits.pop_back();
            }
        }
        int64_t v;
        if (!gardner::parse_integer(digits, v).ok() || v < 1
            || uint64_t(v) > UINT64_MAX / unit)
            return Status::usage(
                opt + ": '" + text
                + "' is not a size; expected a whole number of bytes >= 1, "
                  "optionally with K, M, G or T");
        out = uint64_t(v) * unit;
        return {};
    }

    /// Option `a` with value `v` into `o`: OK, or what is wrong.
    Status apply_option(const std::string& a, const std::string& v, Options& o)
    {
        if (a == "--type") {
            if (v == "half")
                o.type = OIIO::TypeDesc::HALF;
            else if (v == "float")
                o.type = OIIO::TypeDesc::FLOAT;
            else
                return Status::usage("--type: '" + v
                                     + "'; expected half or float");
        } else if (a == "--compression") {
            if (!is_exr_compression(v))
                return Status::usage(
                    "--compression: '" + v
                    + "'; expected none, rle, zips, zip, piz, pxr24, "
                      "b44, b44a, dwaa or dwab (zip and zips may add "
                      ":LEVEL, 1..9)");
            o.compression = v;
        } else if (a == "--samples") {
            return parse_int(a, v, 1, 64, o.samples);
        } else if (a == "--threads") {
            return parse_int(a, v, 1, 1024, o.threads);
        } else if (a == "--res") {
            Status s = tools::parse_resolution(v, o.res_w, o.res_h);
            if (!s.ok())
                return Status::usage("--res: " + s.message());
        } else if (a == "--far-depth") {
            double d;
            if (!gardner::parse_number(v, d).ok() || !(d > 0) || !(d <= 3.4e38))
                return Status::usage("--far-depth: '" + v
                                     + "' is not a number in (0, 3.4e38]");
            o.far_depth = float(d);
        } else if (a == "--progress") {
            if (v == "bar")
                o.progress = ProgressMode::Bar;
            else if (v == "lines")
                o.progress = ProgressMode::Lines;
            else if (v == "none")
                o.progress = ProgressMode::None;
            else
                return Status::usage("--progress: '" + v
                                     + "'; expected bar, lines or none");
        } else if (a == "--frames") {
            if (Status s = parse_frames(v, o.frames); !s.ok())
                return Status::usage("--frames: " + s.message());
        } else if (a == "--fps") {
            if (!gardner::parse_number(v, o.fps).ok() || !(o.fps > 0))
                return Status::usage("--fps: '" + v + "' is not a number > 0");
        } else if (a == "--framepadding") {
            return parse_int(a, v, 1, 20, o.frame_padding);
        } else if (a == "--time") {
            if (!gardner::parse_number(v, o.time).ok())
                return Status::usage("--time: '" + v
                                     + "' is not a number of seconds");
            o.time_given = true;
        } else if (a == "--region") {
            o.region_text = v;
        } else if (a == "--tile") {
            // A prime N is a row of N tiles: at most one per column of the
            // widest frame.
            const int64_t most = int64_t(tools::resolution_range().hi);
            size_t slash       = v.find('/');
            int64_t i, n;
            if (slash == std::string::npos
                || !gardner::parse_integer(v.substr(0, slash), i).ok()
                || !gardner::parse_integer(v.substr(slash + 1), n).ok() || n < 1
                || n > most || i < 1 || i > n)
                return Status::usage(
                    "--tile: '" + v + "'; expected I/N with N in 1.."
                    + std::to_string(most) + " and I in 1..N (tile I of N)");
            o.tile = int(i), o.tiles = int(n);
        } else if (a == "--max-memory") {
            return parse_size(a, v, o.max_memory);
        } else if (a == "--colorconfig") {
            o.color.config_file = v;
        } else if (a == "--working-space") {
            o.color.working_space = v, o.color.working_space_from = a;
        } else if (a == "--display") {
            o.color.display = v, o.color.display_from = a;
        } else if (a == "--view") {
            o.color.view = v, o.color.view_from = a;
        } else if (a == "--look") {
            o.color.look = v, o.color.look_from = a;
        }
        return {};
    }

    /// What no single option shows: the scene, the outputs and options that
    /// exclude each other; warnings go to o.warnings.  OK, or what is
    /// wrong.
    Status check_options(const std::vector<std::string>& positional, Options& o)
    {
        if (positional.size() > 1)
            return Status::usage("one scene file only (got '" + positional[0]
                                 + "' and '" + positional[1] + "')");
        if (!positional.empty())
            o.scene_file = positional[0];
        if (o.default_scene && !o.scene_file.empty())
            return Status::usage(
                "give a scene file or --default-scene, not both");
        if (!o.default_scene && o.scene_file.empty())
            return Status::usage(
                "no scene: give a scene file or --default-scene");
        if (o.outputs.empty())
            return Status::usage("no output: give -o FILE");
        for (size_t k = 0; k < o.outputs.size(); ++k) {
            OutputFile f;
            if (Status why = output_type(o.outputs[k], f); !why.ok())
                return Status::usage("-o " + o.outputs[k] + ": "
                                     + why.message());
            for (size_t m = 0; m < k; ++m)
                if (o.outputs[m] == o.outputs[k])
                    return Status::usage("-o " + o.outputs[k]
                                         + ": given twice");
        }
        if (!o.frames.empty() && o.time_given)
            return Status::usage("give --frames or --time, not both");
        if (!o.region_text.empty() && o.tiles)
            return Status::usage("give --region or --tile, not both");
        if (o.frames.size() > 1)
            for (const std::string& out : o.outputs)
                if (!has_frame_pattern(out))
                    return Status::usage(
                        "-o " + out
                        + ": with several --frames every output needs a "
                          "frame-number wildcard (# for 4 digits, @ for "
                          "one, or %04d)");
        if (!o.frames.empty())
            for (const std::string& out : o.outputs) {
                std::string w = frame_pattern_warning(out, o.frame_padding);
                if (!w.empty())
                    o.warnings.push_back(w);
            }
        return {};
    }

}  // namespace

Expected<ParseStatus>
parse_command_line(int argc, const char* const* argv, Options& o)
{
    // Each option's text as given (the last one wins, as in oiiotool); the
    // values are checked after the whole line is read.
    std::vector<std::pair<std::string, std::string>> given;
    std::vector<std::string> positional;
    OIIO::ArgParse ap;
    tools::ArgChecks checks(ap);
    ap.intro("gardner-composite -- render a Gardner cloud scene (a JSON file "
             "of at most 256 MiB, or - for standard input) into a "
             "scene-linear multi-layer OpenEXR (R,G,B,A, <layer>.R,G,B,A, Z) "
             "and display-referred .png, .jpg or .tif images through the "
             "OpenColorIO display and view")
        .usage("gardner-composite [options] SCENE.json -o FILE [-o FILE ...]\n"
               "   or: gardner-composite [options] --default-scene -o FILE "
               "[-o FILE ...]")
        .epilog(
            "\nExamples:\n"
            "  The built-in default scene as a multi-layer OpenEXR and "
            "a PNG:\n"
            "    $ gardner-composite --default-scene --res 480x270 -o "
            "clouds.exr -o clouds.png\n"
            "  A scene file of your own, starting from the default "
            "(docs/compositor.md):\n"
            "    $ gardner-composite --print-default-scene > scene.json\n"
            "    $ gardner-composite scene.json --res 320x180 --samples 2 "
            "-o scene.png\n"
            "  Frames 1 to 3 of a sequence, one EXR each (# is the "
            "frame number):\n"
            "    $ gardner-composite scene.json --frames 1-3 --res 160x90 -o "
            "frame.#.exr\n"
            "  Tile 1 of 4 of a frame, for a render farm "
            "(docs/farm.md):\n"
            "    $ gardner-composite scene.json --tile 1/4 --res 320x180 -o "
            "tile1.exr\n")
        .add_version(gardner::version())
        .exit_on_error(false);
    ap.arg("filename").hidden().action([&](OIIO::cspan<const char*> a) {
        positional.emplace_back(a[0]);
    });
    auto value = [&](const char* spec, const char* help) {
        std::string name = spec;
        name             = name.substr(0, name.find(' '));
        ap.arg(spec).help(help).action(
            [&given, name](OIIO::cspan<const char*> a) {
                given.emplace_back(name, a[1]);
            });
    };
    auto flag = [&](const char* spec, const char* help, bool& dest) {
        ap.arg(spec).help(help).action(
            [&dest](OIIO::cspan<const char*>) { dest = true; });
    };
    ap.arg("-o %s:FILE")
        .help("an output (several allowed)")
        .action(
            [&](OIIO::cspan<const char*> a) { o.outputs.emplace_back(a[1]); });
    flag("--default-scene", "render the built-in default scene",
         o.default_scene);
    flag("--print-default-scene",
         "print the built-in default scene (JSON) and exit",
         o.print_default_scene);
    value("--type %s:half|float",
          "EXR channel type (default half; Z is always float)");
    value("--compression %s:NAME",
          "EXR compression: none, rle, zips, zip, piz, pxr24, b44, b44a, "
          "dwaa, dwab; zip and zips may add :LEVEL (1..9) (default zip)");
    value("--samples %s:N", "N x N samples per pixel (default 1: "
                            "antialiasing is the texture's own series "
                            "truncation)");
    value("--res %s:WxH", "override camera.resolution");
    value("--threads %s:N", "render threads (default: every core)");
    value("--far-depth %s:D",
          "the Z written where nothing is hit: a number > 0 (default 1e10, "
          "finite so that filters give no NaN)");
    value("--progress %s:MODE",
          "bar (redrawn on a terminal), lines (a line each 10%, for logs) or "
          "none (default: bar on a terminal, lines with -v elsewhere)");
    ap.separator("Sequences and render farms:");
    value("--frames %s:LIST",
          "render these frames (oiiotool's syntax: 1-240, 240-1, 1-240x2, "
          "1-240y2, -5-5, 1,5,9); every -o then needs a frame-number "
          "wildcard: # (4 digits each, as in oiiotool), @ (one digit each) "
          "or %04d");
    value("--fps %s:N", "frames per second: frame F is at time F/N seconds "
                        "(default 24)");
    value("--framepadding %s:N", "digits of a # or @ wildcard, as "
                                 "oiiotool's option (default: 4 per #, 1 "
                                 "per @)");
    value("--time %s:SECONDS", "the time of a single frame (default 0)");
    value("--region %s:X0,Y0,X1,Y1",
          "render only pixels X0 <= x < X1, Y0 <= y < Y1 (an OpenEXR whose "
          "data window is the region)");
    value("--tile %s:I/N", "render only tile I (1..N) of an N-tile grid "
                           "(rows x columns, as square as N allows)");
    value("--max-memory %s:SIZE",
          "refuse to render when the estimated memory exceeds SIZE (bytes, "
          "or with K, M, G, T; default half of the physical memory)");
    ap.separator("Colour:");
    value("--colorconfig %s:FILE", "OpenColorIO config (default: $OCIO, "
                                   "else the one shipped with gardner)");
    value("--working-space %s:NAME", "override color.working_space");
    value("--display %s:NAME", "override color.display");
    value("--view %s:NAME", "override color.view");
    value("--look %s:NAME", "override color.look");
    ap.separator("Reports:");
    flag("-q", "quiet: no progress, no summary", o.quiet);
    flag("--quiet", "the same as -q", o.quiet);
    flag("-v",
         "verbose: the summary line (sizes and times) even when "
         "stderr is not a terminal, and progress lines there",
         o.verbose);
    flag("--verbose", "the same as -v", o.verbose);
    tools::add_help_alias(ap);

    return checks.parse(argc, argv, [&]() -> Status {
        if (o.print_default_scene)
            return {};
        for (const auto& [a, v] : given)
            if (Status s = apply_option(a, v, o); !s.ok())
                return s;
        return check_options(positional, o);
    });
}

}  // namespace gardner::composite
