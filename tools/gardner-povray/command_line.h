// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// gardner-povray's command line, read with OpenImageIO's ArgParse: every
/// option checked, with the option's name and what it expects in the
/// message.

#include "common/program.h"

#include <set>
#include <string>

namespace gardner::povray {

using tools::ParseStatus;

/// What the command line asks for, with the defaults of --help.
struct Options {
    std::string scene_file;      ///< SCENE.json; empty with --default-scene
    bool default_scene = false;  ///< the compositor's built-in default scene
    std::string out;             ///< -o OUT.pov
    std::set<std::string> only;  ///< --layer: these layers; empty: all
    double sigma = 0.006;        ///< the media's density per world unit
    int samples  = 640;          ///< media samples per interval
    int width = 0, height = 0;   ///< --res; 0: the scene camera's
};

/// Read `argv`: Run, Done after --help or --version (printed on stdout),
/// or the usage failure, its message without the program's name
/// ("--samples: '0'; expected an integer in 1..10000").
Expected<ParseStatus>
parse_command_line(int argc, const char* const* argv, Options& options);

}  // namespace gardner::povray
