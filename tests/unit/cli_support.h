// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

// What the tests of the programs' command lines share: a program's
// parse_command_line() (found by its Options' namespace) on a list of
// arguments.

#include "common/program.h"

#include <string>
#include <utility>
#include <vector>

namespace gardner_test {

/// parse_command_line() on `args`, `program`'s name added first, into
/// fresh Options.
template<class Options>
gardner::tools::ParseStatus
parse_command(const char* program, std::vector<const char*> args, Options& o,
              std::string& error)
{
    args.insert(args.begin(), program);
    o = Options();
    return parse_command_line(int(args.size()), args.data(), o, error);
}

/// The message `args` are refused with, or "(none)".
template<class Options>
std::string
command_error(const char* program, std::vector<const char*> args)
{
    Options o;
    std::string error;
    return parse_command(program, std::move(args), o, error)
                   == gardner::tools::ParseStatus::Error
               ? error
               : "(none)";
}

}  // namespace gardner_test
