// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "command_line.h"


#include "gardner/version.h"

#include <OpenImageIO/argparse.h>
#include <OpenImageIO/strutil.h>

namespace gardner::bench {

namespace {

    /// The compositor cases' scene: the installed one beside the program,
    /// else the source tree's.
    const std::string& default_scene()
    {
        static const std::string path
            = tools::installed_data_file("scenes/bench500.json",
                                         GARDNER_BENCH_SCENE);
        return path;
    }


    /// --isa's NAME into `isa`: OK, or what is wrong.
    Status parse_isa(const std::string& name, PacketIsa& isa)
    {
        for (PacketIsa candidate :
             { PacketIsa::SSE2, PacketIsa::AVX2, PacketIsa::AVX512 })
            if (name == packet_isa_name(candidate)) {
                if (!packet_isa_supported(candidate))
                    return Status::usage("--isa: this CPU does not run "
                                         + name);
                isa = candidate;
                return {};
            }
        return Status::usage("--isa: '" + name
                             + "'; expected sse2, avx2 or avx512f");
    }

    /// `s`'s message after `option`'s name, a usage failure; OK stays OK.
    Status refused(const char* option, const Status& s)
    {
        if (s.ok())
            return s;
        return Status::usage(std::string(option) + ": " + s.message());
    }

    /// The values ArgParse stored, checked into `o`: OK, or what is wrong.
    Status check_options(OIIO::ArgParse& ap, Options& o)
    {
        if (Status s = refused("--res",
                               tools::parse_resolution(ap["res"].get(), o.width,
                                                       o.height));
            !s.ok())
            return s;
        const std::string repeat = ap["repeat"].get();
        o.repeat                 = OIIO::Strutil::stoi(repeat);
        if (!OIIO::Strutil::string_is_int(repeat) || o.repeat < 1)
            return Status::usage("--repeat: '" + repeat
                                 + "'; expected an integer >= 1");
        const std::string isa = ap["isa"].get();
        if (!isa.empty())
            if (Status s = parse_isa(isa, o.isa); !s.ok())
                return s;
        o.terms = ap["terms"].get();
        if (!o.terms.empty())
            if (Status t = set_param(o.params, "terms", o.terms); !t.ok())
                return refused("--terms", t);
        o.keys = ap["keys"].get();
        if (Status k = split_key_values(o.keys, o.key_values); !k.ok())
            return refused("--keys", k);
        for (const KeyValue& kv : o.key_values)
            if (Status k = set_param(o.params, kv.key, kv.value); !k.ok())
                return refused("--keys", k);
        o.scene       = ap["scene"].get();
        o.scene_given = o.scene != default_scene();
        return {};
    }

}  // namespace

Expected<ParseStatus>
parse_command_line(int argc, const char* const* argv, Options& o)
{
    OIIO::ArgParse ap;
    tools::ArgChecks checks(ap);
    ap.intro("gardner-bench -- the plane view's speed against the paths a "
             "user would otherwise take, measured in the same run")
        .usage("gardner-bench [--res WxH] [--terms N] [--repeat N] "
               "[--isa NAME] [--keys K=V:...] [--scene FILE]")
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
    ap.arg("--keys %s:K=V:...")
        .help("model keys (as in a gardner: name) for every case, the "
              "scene's layers too: aa_phase=filter:aa_ramp=widen times "
              "revision 2 of model.md §5");
    ap.arg("--scene %s:FILE")
        .help("the compositor cases' scene, rendered at "
              "--res (default bench500.json, installed in "
              "share/gardner/scenes, or the source tree's tools/scenes)");
    tools::add_help_alias(ap);
    ap["res"]    = "2048x1024";
    ap["scene"]  = default_scene();
    ap["repeat"] = "3";
    return checks.parse(argc, argv, [&] { return check_options(ap, o); });
}

}  // namespace gardner::bench
