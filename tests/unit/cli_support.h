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

/// What a parse found, its refusal one more outcome, for CHECKs.
enum class Parsed { Run, Done, Error };

/// `parsed` as a Parsed; on Error `error` is the refusal's message (with
/// a note in front when its exit status is not 2, a bad command line's),
/// else empty.
inline Parsed
outcome(const gardner::Expected<gardner::tools::ParseStatus>& parsed,
        std::string& error)
{
    error.clear();
    if (parsed)
        return *parsed == gardner::tools::ParseStatus::Run ? Parsed::Run
                                                           : Parsed::Done;
    error = parsed.status().message();
    if (parsed.status().exit_status() != 2)
        error = "(exit status not 2) " + error;
    return Parsed::Error;
}

/// parse_command_line() on `args`, `program`'s name added first, into
/// fresh Options.
template<class Options>
Parsed
parse_command(const char* program, std::vector<const char*> args, Options& o,
              std::string& error)
{
    args.insert(args.begin(), program);
    o = Options();
    return outcome(parse_command_line(int(args.size()), args.data(), o), error);
}

/// The message `args` are refused with, or "(none)".
template<class Options>
std::string
command_error(const char* program, std::vector<const char*> args)
{
    Options o;
    std::string error;
    return parse_command(program, std::move(args), o, error) == Parsed::Error
               ? error
               : "(none)";
}

}  // namespace gardner_test
