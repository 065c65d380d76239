// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "command_line.h"

#include "gardner/version.h"

#include <OpenImageIO/argparse.h>
#include <OpenImageIO/strutil.h>

#include <cmath>

namespace gardner::povray {

namespace {

    const char* kIntro
        = "gardner-povray -- write the ellipsoids of a scene's ellipsoid "
          "layers (or of the named layers) as POV-Ray 3.7 media: "
          "homogeneous, isotropic, single scattering, the reference of "
          "docs/look.md";

    const char* kExamples
        = "\nExamples:\n"
          "  The default scene's ellipsoids as POV-Ray media, and "
          "POV-Ray's\n"
          "  render of them (docs/look.md compares the two):\n"
          "    $ gardner-povray --default-scene --res 160x90 -o clouds.pov\n"
          "    $ povray +Iclouds.pov +Oclouds-povray.png +W160 +H90 -D\n"
          "  One layer of a scene file (here the default scene's), "
          "denser, with\n"
          "  more samples:\n"
          "    $ gardner-composite --print-default-scene > scene.json\n"
          "    $ gardner-povray scene.json --layer cumulus --sigma 0.01 "
          "--samples 20 -o cumulus.pov\n";

    Status parse_sigma(const std::string& v, double& sigma)
    {
        double d = OIIO::Strutil::stod(v);
        if (!OIIO::Strutil::string_is_float(v) || !(d > 0) || !std::isfinite(d))
            return Status::usage("--sigma: '" + v
                                 + "'; expected a density > 0 per world unit");
        sigma = d;
        return {};
    }

    Status parse_samples(const std::string& v, int& samples)
    {
        int n = OIIO::Strutil::stoi(v);
        if (!OIIO::Strutil::string_is_int(v) || n < 1 || n > 10000)
            return Status::usage("--samples: '" + v
                                 + "'; expected an integer in 1..10000");
        samples = n;
        return {};
    }

    /// What no single option shows: OK, or what is wrong.
    Status check_options(const Options& o)
    {
        if (o.scene_file.empty() == !o.default_scene)
            return Status::usage("expected one scene file or --default-scene");
        if (o.out.empty())
            return Status::usage("expected -o OUT.pov");
        return {};
    }

}  // namespace

Expected<ParseStatus>
parse_command_line(int argc, const char* const* argv, Options& o)
{
    OIIO::ArgParse ap;
    tools::ArgChecks checks(ap);
    ap.intro(kIntro)
        .usage("gardner-povray SCENE.json|--default-scene -o OUT.pov "
               "[options]")
        .epilog(kExamples)
        .prog("gardner-povray")
        .add_version(gardner::version())
        .exit_on_error(false);
    ap.arg("filename").hidden().action([&](OIIO::cspan<const char*> a) {
        if (!o.scene_file.empty())
            checks.refuse(Status::usage("more than one scene given"));
        o.scene_file = a[0];
    });
    ap.arg("-o %s:OUT.pov")
        .help("the POV-Ray scene to write")
        .action([&](OIIO::cspan<const char*> a) { o.out = a[1]; });
    ap.arg("--default-scene")
        .help("the compositor's built-in default scene")
        .action([&](OIIO::cspan<const char*>) { o.default_scene = true; });
    ap.arg("--layer %s:NAME")
        .help("only this ellipsoid layer (repeatable; default: all)")
        .action([&](OIIO::cspan<const char*> a) { o.only.insert(a[1]); });
    ap.arg("--sigma %s:S")
        .help("the media's density per world unit (default 0.006)")
        .action([&](OIIO::cspan<const char*> a) {
            checks.refuse(parse_sigma(a[1], o.sigma));
        });
    ap.arg("--samples %s:N")
        .help("media samples per interval, 1..10000 (default 640)")
        .action([&](OIIO::cspan<const char*> a) {
            checks.refuse(parse_samples(a[1], o.samples));
        });
    ap.arg("--res %s:WxH")
        .help("the image size (default: the scene camera's)")
        .action([&](OIIO::cspan<const char*> a) {
            checks.refuse(tools::parse_resolution(a[1], o.width, o.height)
                              .prefixed("--res: "));
        });
    tools::add_help_alias(ap);
    return checks.parse(argc, argv, [&] { return check_options(o); });
}

}  // namespace gardner::povray
