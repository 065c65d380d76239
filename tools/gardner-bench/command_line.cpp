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


    /// --isa's NAME into `isa`; empty, or what is wrong.
    std::string parse_isa(const std::string& name, PacketIsa& isa)
    {
        for (PacketIsa candidate :
             { PacketIsa::SSE2, PacketIsa::AVX2, PacketIsa::AVX512 })
            if (name == packet_isa_name(candidate)) {
                if (!packet_isa_supported(candidate))
                    return "--isa: this CPU does not run " + name;
                isa = candidate;
                return {};
            }
        return "--isa: '" + name + "'; expected sse2, avx2 or avx512f";
    }

    /// The values ArgParse stored, checked into `o`; empty, or what is
    /// wrong.
    std::string check_options(OIIO::ArgParse& ap, Options& o)
    {
        Status s = tools::parse_resolution(ap["res"].get(), o.width, o.height);
        if (!s.ok())
            return "--res: " + s.message();
        const std::string repeat = ap["repeat"].get();
        o.repeat                 = OIIO::Strutil::stoi(repeat);
        if (!OIIO::Strutil::string_is_int(repeat) || o.repeat < 1)
            return "--repeat: '" + repeat + "'; expected an integer >= 1";
        const std::string isa = ap["isa"].get();
        std::string why;
        if (!isa.empty() && !(why = parse_isa(isa, o.isa)).empty())
            return why;
        o.terms = ap["terms"].get();
        if (!o.terms.empty())
            if (Status t = set_param(o.params, "terms", o.terms); !t.ok())
                return "--terms: " + t.message();
        o.keys = ap["keys"].get();
        if (Status k = split_key_values(o.keys, o.key_values); !k.ok())
            return "--keys: " + k.message();
        for (const KeyValue& kv : o.key_values)
            if (Status k = set_param(o.params, kv.key, kv.value); !k.ok())
                return "--keys: " + k.message();
        o.scene       = ap["scene"].get();
        o.scene_given = o.scene != default_scene();
        return {};
    }

}  // namespace

ParseStatus
parse_command_line(int argc, const char** argv, Options& o, std::string& error)
{
    OIIO::ArgParse ap;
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
    if (ap.parse_args(argc, argv) < 0) {
        error = tools::argparse_error(ap.geterror());
        return ParseStatus::Error;
    }
    if (ap.aborted())
        return ParseStatus::Done;
    error = check_options(ap, o);
    return error.empty() ? ParseStatus::Run : ParseStatus::Error;
}

}  // namespace gardner::bench
