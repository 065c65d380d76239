// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// What every tool's main() shares: its name in messages, the two ways a
/// run ends in error.  Library code returns
/// its errors; only main() (or code it runs, never library functions)
/// calls fatal() or usage_error().
///
///     int main(int argc, char** argv)
///     {
///         gardner::tools::set_program_name("gardner-aa", cleanup_now);
///         ...
///         if (!ok)
///             gardner::tools::usage_error("--res: expected WxH");
///     }

#include <string>

namespace gardner::tools {

/// Set the name messages start with ("gardner-aa") and, optionally, a
/// function fatal() and usage_error() call before they print (to remove
/// partial outputs).  Until it is called the name is "gardner".
void
set_program_name(const std::string& name, void (*before_exit)() = nullptr);

/// The name set_program_name() gave.
const std::string&
program_name();

/// Print "<program>: <why>" on stderr and exit with `status` (1: a failed
/// run).
[[noreturn]] void
fatal(const std::string& why, int status = 1);

/// Print "<program>: <why>" and "(see <program> --help)" on stderr and
/// exit with status 2: a bad command line.
[[noreturn]] void
usage_error(const std::string& why);

/// ArgParse's own refusals in the tools' words: `Invalid option "X"`
/// becomes "unknown option 'X'" (with ArgParse's "(did you mean ...?)"
/// when it has one), `Missing parameter N from option "X"` becomes
/// "X needs a value"; anything else is kept.  For usage_error().
std::string
argparse_error(const std::string& e);

}  // namespace gardner::tools
