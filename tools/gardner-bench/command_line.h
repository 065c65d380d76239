// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// gardner-bench's command line, read with OpenImageIO's ArgParse: every
/// option checked, with the option's name and what it expects in the
/// message.

#include "common/program.h"
#include "gardner/key_values.h"
#include "gardner/params.h"
#include "gardner/texture.h"

#include <string>
#include <vector>

namespace gardner::bench {

using tools::ParseStatus;

/// What the command line asks for, with the defaults of --help.
struct Options {
    int width = 2048, height = 1024;  ///< --res: the pixel grid
    std::string terms;  ///< --terms as given; empty: the model's default
    std::string keys;   ///< --keys as given
    std::vector<KeyValue> key_values;  ///< --keys, split
    ModelParams params;                ///< the model, with --terms and --keys
    int repeat    = 3;  ///< runs of each case; the fastest is reported
    PacketIsa isa = PacketIsa::Best;  ///< --isa
    std::string scene;                ///< --scene, or the default below
    bool scene_given = false;         ///< false: `scene` is the source tree's
        ///< bench500.json, whose rows are left out
        ///< where it is not there
};

/// Read `argv`: Run, Done after --help or --version (printed on stdout),
/// or the usage failure, its message without the program's name
/// ("--repeat: '0'; expected an integer >= 1").
Expected<ParseStatus>
parse_command_line(int argc, const char* const* argv, Options& options);

}  // namespace gardner::bench
