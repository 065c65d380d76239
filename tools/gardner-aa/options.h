// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// gardner-aa's command line, read with OpenImageIO's ArgParse (as
/// oiiotool and maketx read theirs): every option and key checked in one
/// place, each refusal naming the option (or key) and what is expected.

#include "setups.h"

#include "common/program.h"
#include "gardner/params.h"

#include <string>
#include <vector>

namespace gardner::aa {

/// What the command line asks for, with the defaults of --help.
struct Options {
    std::vector<std::string> setups { "sky",        "sky_rotated", "zoom",
                                      "ellipsoids", "sweep1",      "sweep2",
                                      "sweep3",     "sweep4",      "sweep5",
                                      "sweep6" };
    int width = 512, height = 256;  ///< --res: sky, sky_rotated, ellipsoids
    int zoom_width = 128, zoom_height = 128, zoom_frames = 12;
    /// --sweep-res: each sweep sky (a quarter of the sky's pixels, so that
    /// the six keep a default run within minutes).
    int sweep_width = 256, sweep_height = 128;
    int ref = 16;  ///< the reference's n × n; a multiple of 4
    /// Temporal frames; their size (0: half of --res) and reference.
    int frames = 8, frame_width = 0, frame_height = 0, frame_ref = 8;
    bool texture_system = true;   ///< the ts rows
    bool revision1      = true;   ///< the r1 rows (model.md §5, revision 1)
    bool expect_row     = true;   ///< the box+erf row (docs/aa.md)
    bool revision2      = true;   ///< the box r2 row (model.md §5, revision 2)
    bool sideband_row   = false;  ///< the box+sb row (docs/aa.md), slow
    int bake_max        = 4096;   ///< largest side of the baked texture
    double time         = 0.1;    ///< seconds per timing run
    int threads         = 0;      ///< 0: OpenImageIO's `threads` (every core)
    std::string out;              ///< empty: the table on stdout only
    bool quiet = false;
    std::string print_scene;  ///< --print-scene: the setup whose scene to print
    ModelParams model;        ///< key=value model keys (set_param())
    SetupParams setup;        ///< key=value setup keys (set_setup_param())
    std::string command;      ///< the command line, for the table's header
};

using tools::ParseStatus;

/// Read `argv` into `options`: Run, Done after --help or --version, or the
/// usage failure, its message without the program's name ("option
/// '--ref': '6' is not valid; expected a multiple of 4 in 4..64 ...").
/// Nothing is written but --help's and --version's text on stdout.
Expected<ParseStatus>
parse_args(int argc, const char* const* argv, Options& options);

}  // namespace gardner::aa
