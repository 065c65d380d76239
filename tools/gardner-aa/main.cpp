// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner-aa: is the series filtered against the footprint (model.md §5) an
/// antialiasing filter?  Renders its setups (four, and six sweep skies) in
/// every `aa` mode at one sample per pixel, with the model's keys
/// (revision 3 by default), as revision 1 had them and in revision 2's box,
/// and measures them against a brute-force supersampled aa=none reference,
/// next to a 4×4-supersampled aa=none render and to what a user would do
/// instead (bake, maketx, TextureSystem).  The run is suite.h's; this reads the command line and
/// turns failures into exit codes.
///
///   gardner-aa [options] [key=value ...]
///   gardner-aa --out out/aa      # table.txt, table.csv, profile.csv, EXRs
///   /usr/bin/python3 tools/gardner-aa/plot.py out/aa   # the PNGs

#include "cleanup.h"
#include "options.h"
#include "suite.h"

#include "common/program.h"
#include "common/progress.h"

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <string>

using namespace gardner;
using namespace gardner::aa;

namespace {

/// --print-scene's text, or the measurement with progress on stderr.
Status
run_command(const Options& o)
{
    if (!o.print_scene.empty()) {
        std::fputs(setup_scene_text(o, o.print_scene).c_str(), stdout);
        return {};
    }

    // The size of OpenImageIO's thread pool, which parallel_for and
    // ImageBufAlgo use (0: every core, or $OPENIMAGEIO_THREADS).
    OIIO::attribute("threads", o.threads);

    // Time-stamped lines on stderr, a terminal's or a log's alike.
    tools::Progress progress(stderr,
                             o.quiet ? tools::ProgressMode::None
                                     : tools::ProgressMode::Lines,
                             "gardner-aa: ");
    Results results;
    return run(
        o, [&](const std::string& what) { progress.note(what); }, stdout,
        results);
}

}  // namespace

int
main(int argc, char** argv)
{
    // fatal() and usage_error() remove anything staged first (cleanup.h).
    return tools::run_program<Options>("gardner-aa", argc, argv, parse_args,
                                       run_command, cleanup_now);
}
