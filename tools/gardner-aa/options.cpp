// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "options.h"

#include "common/program.h"
#include "gardner/version.h"

#include "gardner/util/suggest.h"

#include <OpenImageIO/argparse.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>

namespace gardner::aa {

namespace {

    const char* kIntro
        = "gardner-aa -- measure the Gardner texture's antialiasing (the series "
          "filtered against the footprint, model.md §5) in the setups sky, "
          "sky_rotated, zoom, ellipsoids and the six sweep skies: each aa "
          "mode at one sample per pixel (with the model's keys: revision 3's "
          "aa_phase=sidebands and aa_ramp=expect unless given), revision 1's "
          "modes and revision 2's box, against a reference of N x N "
          "stratified aa=none samples per pixel (box filter), next to a 4x4 "
          "stratified aa=none render and to OpenImageIO's TextureSystem "
          "(trilinear, anisotropic) on a maketx texture.";

    const char* kKeys
        = "key=value: a model key (model names, as in the plug-in: seed=3, "
          "terms=8, t1=0.3, aa_ramp=widen, ...; not aa, which every row sets) "
          "or a setup key: altitude, camera_height, heading, pitch, roll, fov, "
          "step, zoom=NU0,NU1, zoom_center=X,Y, field_pitch, field_fov.  The "
          "sweep skies take every key but seed, heading, roll and pitch, "
          "which they draw.\n"
          "\n"
          "Examples:\n"
          "  A quick look (seconds; no timings): the zoom sweep, small:\n"
          "    $ gardner-aa --setups zoom --zoom-res 64x64 --zoom-frames 2 --ref 4 "
          "--frames 0 --no-texture-system --time 0 -q --out aa-quick\n"
          "  The sky at seed 3 with 8 terms, its table and images in aa-sky/:\n"
          "    $ gardner-aa --setups sky --res 96x48 --ref 4 --frames 0 "
          "--no-texture-system --time 0 -q --out aa-sky seed=3 terms=8\n"
          "  The full measurement of docs/aa.md is gardner-aa --out aa\n"
          "  (docs/aa.md states its time).\n";

    const char* kSetupNames[]
        = { "sky",    "sky_rotated", "zoom",   "ellipsoids", "sweep1",
            "sweep2", "sweep3",      "sweep4", "sweep5",     "sweep6" };
    const char* kSetupList = "sky, sky_rotated, zoom, ellipsoids, sweep1, "
                             "sweep2, sweep3, sweep4, sweep5, sweep6";

    Status option_refusal(const std::string& opt, const std::string& value,
                          const std::string& expected)
    {
        return Status::usage("option '" + opt + "': '" + value
                             + "' is not valid; expected " + expected);
    }

    /// The checks of the option values: each returns OK or the refusal.
    Status parse_int(const std::string& opt, const std::string& v, int lo,
                     int hi, int& x)
    {
        int64_t n;
        if (!parse_integer(v, n).ok() || n < lo || n > hi)
            return option_refusal(opt, v,
                                  "an integer in " + std::to_string(lo) + ".."
                                      + std::to_string(hi));
        x = int(n);
        return {};
    }

    Status parse_real(const std::string& opt, const std::string& v, double lo,
                      double hi, double& x)
    {
        double d;
        if (!parse_number(v, d).ok() || d < lo || d > hi) {
            char buf[96];
            std::snprintf(buf, sizeof(buf), "a number in [%g, %g]", lo, hi);
            return option_refusal(opt, v, buf);
        }
        x = d;
        return {};
    }

    /// The sides of a measured image (--res, --zoom-res, --frame-res).
    const Range kSides { 2, 8192, true, true };

    Status parse_res(const std::string& opt, const std::string& v, int& w,
                     int& h)
    {
        Status s = tools::parse_resolution(v, w, h, kSides);
        if (s.ok())
            return s;
        return Status::usage("option '" + opt + "': " + s.message());
    }

    Status parse_setups(const std::string& v, std::vector<std::string>& setups)
    {
        std::vector<std::string> list;
        for (size_t start = 0;;) {
            size_t comma  = v.find(',', start);
            std::string s = v.substr(start, comma - start);
            if (std::find(std::begin(kSetupNames), std::end(kSetupNames), s)
                == std::end(kSetupNames))
                return option_refusal("--setups", v,
                                      std::string("a comma-separated list "
                                                  "of ")
                                          + kSetupList);
            if (std::find(list.begin(), list.end(), s) != list.end())
                return option_refusal("--setups", v, "each setup once");
            list.push_back(s);
            if (comma == std::string::npos)
                break;
            start = comma + 1;
        }
        setups = std::move(list);
        return {};
    }

    Status parse_ref(const std::string& v, int& ref)
    {
        Status s = parse_int("--ref", v, 4, 64, ref);
        if (s.ok() && ref % 4)
            return option_refusal("--ref", v,
                                  "a multiple of 4 in 4..64 (the spectrum's "
                                  "fine grid has 4 points per pixel)");
        return s;
    }

    /// The refusal of a key of argument `a` that is neither a setup key nor
    /// a model key, with the closest of them.
    Status unknown_aa_key(const std::string& key, const std::string& a)
    {
        std::vector<std::string> names = key_names(aa_key_table(), "aa");
        names.push_back("zoom");
        names.push_back("zoom_center");
        std::string setup_keys;
        for (const std::string& k : names)
            setup_keys += (setup_keys.empty() ? "" : ", ") + k;
        for (const std::string& k : model_keys())
            names.push_back(k);
        return Status::usage(unknown_key_text(key, " (in '" + a + "')", names,
                                              "the model keys (model names) "
                                              "or the setup keys "
                                                  + setup_keys));
    }

    /// A `key=value` argument: a setup key, else a model key.
    Status parse_key(const std::string& a, Options& o)
    {
        if (!a.empty() && a[0] == '-')
            return Status::usage("unknown option '" + a + "'");
        size_t eq = a.find('=');
        if (eq == std::string::npos || eq == 0)
            return Status::usage("'" + a
                                 + "' is neither an option nor "
                                   "key=value");
        std::string key = a.substr(0, eq), v = a.substr(eq + 1);
        if (key == "aa")
            return Status::usage("key 'aa': every row sets its own mode; use "
                                 "aa_cutoff for the cutoff");
        bool known;
        Status s = set_setup_param(o.setup, key, v, known);
        if (known)
            return s;
        if (!is_model_key(key))
            return unknown_aa_key(key, a);
        return set_param(o.model, key, v);
    }

}  // namespace

Expected<ParseStatus>
parse_args(int argc, const char* const* argv, Options& o)
{
    o.command = "gardner-aa";
    for (int k = 1; k < argc; ++k)
        o.command += std::string(" ") + argv[k];

    OIIO::ArgParse ap;
    tools::ArgChecks checks(ap);
    ap.intro(kIntro)
        .usage("gardner-aa [options] [key=value ...]")
        .epilog(kKeys)
        .prog("gardner-aa")
        .add_version(gardner::version())
        .exit_on_error(false);
    ap.arg("key=value").hidden().action([&](OIIO::cspan<const char*> a) {
        checks.refuse(parse_key(a[0], o));
    });
    // An option with a value: `check` reads it into `o`, or says why not.
    using Check = Status (*)(const std::string&, Options&);
    auto value  = [&](const char* spec, const char* help, Check check) {
        ap.arg(spec).help(help).action([&, check](OIIO::cspan<const char*> a) {
            checks.refuse(check(a[1], o));
        });
    };
    auto flag = [&](const char* spec, const char* help, bool& dest, bool set) {
        ap.arg(spec).help(help).action(
            [&dest, set](OIIO::cspan<const char*>) { dest = set; });
    };

    ap.separator("Setups and sizes:");
    value("--setups %s:LIST",
          "comma-separated: sky, sky_rotated, zoom, ellipsoids, and the sweep "
          "skies sweep1 .. sweep6 (the sky at six fixed draws of seed, "
          "heading, roll and pitch; docs/aa.md) (default all)",
          [](const std::string& v, Options& o) {
              return parse_setups(v, o.setups);
          });
    value("--res %s:WxH",
          "sky, sky_rotated and ellipsoid images (default 512x256)",
          [](const std::string& v, Options& o) {
              return parse_res("--res", v, o.width, o.height);
          });
    value("--sweep-res %s:WxH",
          "each sweep sky (default 256x128: a quarter of the sky's pixels, "
          "so that a default run stays within minutes)",
          [](const std::string& v, Options& o) {
              return parse_res("--sweep-res", v, o.sweep_width, o.sweep_height);
          });
    value("--zoom-res %s:WxH", "each zoom frame (default 128x128)",
          [](const std::string& v, Options& o) {
              return parse_res("--zoom-res", v, o.zoom_width, o.zoom_height);
          });
    value("--zoom-frames %s:N", "frames of the zoom sweep, 2..64 (default 12)",
          [](const std::string& v, Options& o) {
              return parse_int("--zoom-frames", v, 2, 64, o.zoom_frames);
          });
    value("--ref %s:N",
          "the reference's N x N samples per pixel, a multiple of 4 in 4..64 "
          "(default 16)",
          [](const std::string& v, Options& o) { return parse_ref(v, o.ref); });
    value("--frames %s:N",
          "frames of the sky, sweep and ellipsoid cameras moving forward, "
          "for flicker, 0..256 (default 8; 0 or 1: none)",
          [](const std::string& v, Options& o) {
              return parse_int("--frames", v, 0, 256, o.frames);
          });
    value("--frame-res %s:WxH", "their size (default half of --res)",
          [](const std::string& v, Options& o) {
              return parse_res("--frame-res", v, o.frame_width, o.frame_height);
          });
    value("--frame-ref %s:N", "their reference's N x N, 1..64 (default 8)",
          [](const std::string& v, Options& o) {
              return parse_int("--frame-ref", v, 1, 64, o.frame_ref);
          });
    ap.separator("Rows:");
    flag("--no-revision-1",
         "no rows truncate r1, fade r1, box r1 (model.md §5's first "
         "revision: aa_phase=carson, aa_ramp=widen with aa_widen=0, fade "
         "over q*pi/2..q*pi)",
         o.revision1, false);
    flag("--no-revision-2",
         "no row box r2 (model.md §5's second revision: aa_phase=filter, "
         "aa_ramp=widen with the model's aa_widen)",
         o.revision2, false);
    flag("--no-erf",
         "no row box+erf (an experiment of docs/aa.md, on revision 2's box: "
         "TR the expectation of eq. 9/11's ramp over a normal T of the "
         "removed variance, instead of aa_widen's wider D)",
         o.expect_row, false);
    flag("--sidebands",
         "add the row box+sb (an experiment of docs/aa.md, on revision 2's "
         "box: every term's Jacobi-Anger sidebands each weighted by the box "
         "filter of its own wave vector, TR by aa_widen; some 50x slower)",
         o.sideband_row, true);
    flag("--no-texture-system", "no bake, maketx or TextureSystem rows",
         o.texture_system, false);
    value("--bake-max %s:N",
          "largest side of the baked texture, 16..16384 (default 4096)",
          [](const std::string& v, Options& o) {
              return parse_int("--bake-max", v, 16, 16384, o.bake_max);
          });
    ap.separator("Running:");
    value("--time %s:SECONDS",
          "minimum duration of each timing run, 0..60 (default 0.1; each "
          "figure is the best of three runs)",
          [](const std::string& v, Options& o) {
              return parse_real("--time", v, 0, 60, o.time);
          });
    value("--threads %s:N",
          "render threads, 0..1024 (default 0: OpenImageIO's default, every "
          "core); sets OpenImageIO's `threads` attribute. Results do not "
          "depend on it",
          [](const std::string& v, Options& o) {
              return parse_int("--threads", v, 0, 1024, o.threads);
          });
    value("--out %s:DIR",
          "write table.txt, table.csv, profile.csv and images there (created "
          "if missing; nothing is written if the run fails)",
          [](const std::string& v, Options& o) -> Status {
              if (v.empty())
                  return Status::usage("option '--out': expected a folder "
                                       "name");
              o.out = v;
              return {};
          });
    value("--print-scene %s:SETUP",
          "print the scene of setup sky, sky_rotated, ellipsoids or a sweep "
          "sky (its first frame at --res, a sweep sky's at --sweep-res, with "
          "the model keys), as "
          "gardner-composite reads it, and exit: the same scene renders the "
          "same pixels there",
          [](const std::string& v, Options& o) -> Status {
              if (v != "sky" && v != "sky_rotated" && v != "ellipsoids"
                  && !sweep_index(v))
                  return option_refusal("--print-scene", v,
                                        "sky, sky_rotated, ellipsoids or "
                                        "sweep1 .. sweep6");
              o.print_scene = v;
              return {};
          });
    flag("--quiet", "no progress on stderr", o.quiet, true);
    flag("-q", "the same as --quiet", o.quiet, true);
    tools::add_help_alias(ap);

    return checks.parse(argc, argv, [&] {
        if (o.frame_width == 0) {  // --frame-res's default: half of --res
            o.frame_width  = std::max(2, o.width / 2);
            o.frame_height = std::max(2, o.height / 2);
        }
        return Status();
    });
}

}  // namespace gardner::aa
