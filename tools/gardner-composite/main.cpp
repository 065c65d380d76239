// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner-composite: render a cloud scene (sky-plane layers and ellipsoid
/// layers over a background, model.md §5-9) into a multi-layer scene-linear
/// OpenEXR and display-referred images, colour through OpenColorIO.
///
///   gardner-composite [options] scene.json -o out.exr [-o out.png ...]
///   gardner-composite --default-scene -o out/clouds.exr -o out/clouds.png

#include "command_line.h"
#include "gardner/scene/scene.h"
#include "run.h"

#include "common/program.h"

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <string>

using namespace gardner::composite;

int
main(int argc, char** argv)
{
    return gardner::tools::run_program<Options>(
        "gardner-composite", argc, argv, parse_command_line,
        [](const Options& o) -> gardner::Status {
            if (o.print_default_scene) {
                std::fputs(default_scene_text().c_str(), stdout);
                return {};
            }
            for (const std::string& w : o.warnings)
                std::fprintf(stderr, "gardner-composite: warning: %s\n",
                             w.c_str());
            gardner::tools::add_plugin_paths();
            if (o.threads > 0)
                OIIO::attribute("threads", o.threads);
            // Status 2: what the command line asked for is wrong (a
            // --region outside the frame, a display output of a part), a
            // usage error like those of parse_command_line().
            return run(o);
        });
}
