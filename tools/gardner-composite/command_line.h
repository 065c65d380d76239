// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// gardner-composite's command line, read with OpenImageIO's ArgParse (as
/// oiiotool and maketx read theirs): every option checked, with the
/// option's name and what it expects in the message.

#include "color.h"
#include "exr.h"

#include "common/program.h"
#include "common/progress.h"

#include <OpenImageIO/typedesc.h>

#include <cstdint>
#include <string>
#include <vector>

namespace gardner::composite {

using tools::ParseStatus;
using tools::ProgressMode;

struct Options {
    std::string scene_file;
    bool default_scene       = false;
    bool print_default_scene = false;  ///< print it and exit
    std::vector<std::string> outputs;
    OIIO::TypeDesc type     = OIIO::TypeDesc::HALF;
    std::string compression = "zip";
    int samples = 1, threads = 0;
    int res_w = 0, res_h = 0;
    uint64_t max_memory = 0;  ///< 0: half of physical memory
    bool quiet = false, verbose = false;
    ProgressMode progress = ProgressMode::Auto;
    std::vector<int> frames;  ///< empty: one frame at `time`
    double fps = 24, time = 0;
    bool time_given   = false;
    int frame_padding = 0;                 ///< 0: oiiotool's (4 per #)
    float far_depth   = kDefaultFarDepth;  ///< Z where nothing is hit
    std::string region_text;               ///< --region, as given
    int tile = 0, tiles = 0;               ///< --tile I/N
    ColorSettings color;
    std::vector<std::string> warnings;  ///< one stderr line each
};

/// Read `argv`: Run, Done after --help or --version (printed on stdout),
/// or the usage failure, its message without the program's name
/// ("--samples: '0' is not an integer in 1..64").
Expected<ParseStatus>
parse_command_line(int argc, const char* const* argv, Options& options);

}  // namespace gardner::composite
