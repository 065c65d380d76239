// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// What every tool's main() shares: its name in messages, the two ways a
/// run ends in error.  Tool code returns its errors as gardner::Status
/// (gardner/status.h: the message and the exit status, 2 for a bad
/// command line, 1 for anything else), as the libraries do; only main()
/// calls fatal(), usage_error() or exit_with_error(), and a main() is
/// run_program():
///
///     int main(int argc, char** argv)
///     {
///         return gardner::tools::run_program<Options>(
///             "gardner-povray", argc, argv, parse_command_line,
///             [](const Options& o) { return run(o); });
///     }

#include "gardner/keys.h"
#include "gardner/status.h"

#include <OpenImageIO/argparse.h>

#include <string>
#include <string_view>

namespace gardner::tools {

/// What a program's command-line parser found, when the command line is
/// good; a bad one is its failure instead, a Status::usage() (exit 2), in
/// an Expected<ParseStatus>.
enum class ParseStatus {
    Run,   ///< run with the options
    Done,  ///< --help or --version answered on stdout: exit 0
};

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

/// Exit as the failed `status` asks: usage_error() for exit status 2, else
/// fatal() with its exit status.  The message is without the program's
/// name.
[[noreturn]] void
exit_with_error(const Status& status);

/// ArgParse's own refusals in the tools' words: `Invalid option "X"`
/// becomes "unknown option 'X'" (with ArgParse's "(did you mean ...?)"
/// when it has one), `Missing parameter N from option "X"` becomes
/// "X needs a value"; anything else is kept.  For usage_error().
std::string
argparse_error(const std::string& e);

/// `-h`, the same as --help: print the help and stop the parse (aborted(),
/// so ParseStatus::Done).
void
add_help_alias(OIIO::ArgParse& ap);

/// The refusals of an ArgParse's actions: each action checks its value at
/// once, and the first refusal stops the parse, as ArgParse's own do.
///
///     tools::ArgChecks checks(ap);
///     ap.arg("--ref %s:N").action([&](OIIO::cspan<const char*> a) {
///         checks.refuse(parse_ref(a[1], o.ref));
///     });
///     Expected<ParseStatus> parsed = checks.parse(argc, argv);
class ArgChecks {
public:
    explicit ArgChecks(OIIO::ArgParse& ap)
        : m_ap(ap)
    {
    }
    /// Keep `why` if it is the first failure, as a usage failure, and stop
    /// the parse; OK does nothing.
    void refuse(const Status& why);
    /// ap.parse_args(): ArgParse's own refusal in the tools' words
    /// (argparse_error()) or the first refusal, both usage failures; Done
    /// after --help or --version; else Run.
    Expected<ParseStatus> parse(int argc, const char* const* argv);
    /// parse(), then, when it is Run, `check()`: what no single option
    /// shows (a Status; a failure is a usage failure).
    template<class Check>
    Expected<ParseStatus> parse(int argc, const char* const* argv, Check check)
    {
        Expected<ParseStatus> parsed = parse(argc, argv);
        if (!parsed || *parsed == ParseStatus::Done)
            return parsed;
        if (Status s = check(); !s.ok())
            return Status::usage(s.message());
        return ParseStatus::Run;
    }

private:
    OIIO::ArgParse& m_ap;
    Status m_first;
};

/// The sides an image may have: the range of a scene camera's
/// `resolution` (keys.h), which --res overrides.
const Range&
resolution_range();

/// `text` as WxH, both sides integers in `sides`, into `width` and
/// `height` (unchanged on refusal); or why not, for after the option's
/// name: "'0x5' is out of range; expected WxH with W and H integers from 1
/// to 65536".
Status
parse_resolution(std::string_view text, int& width, int& height,
                 const Range& sides = resolution_range());

/// Let OpenImageIO find the gardner plug-in next to the running program,
/// in the build tree or where it is installed, when the search path
/// ($OIIO_LIBRARY_PATH, as the README sets it) does not already hold it:
/// OpenImageIO compares plug-ins by path, and the same file under two
/// spellings is reported as "gardner had multiple plugins".
void
add_plugin_paths();

/// A program's main(): set_program_name(`name`, `before_exit`), then
/// `parse(argc, argv, options)` into fresh Options, then `run(options)`
/// (a Status).  0 after --help or --version or a run that succeeds; a
/// failed parse is a bad command line (usage_error()), a failed run exits
/// as it asks (exit_with_error()).
template<class Options, class Parse, class Run>
int
run_program(const char* name, int argc, char** argv, Parse parse, Run run,
            void (*before_exit)() = nullptr)
{
    set_program_name(name, before_exit);
    Options options;
    Expected<ParseStatus> parsed = parse(argc, const_cast<const char**>(argv),
                                         options);
    if (!parsed)
        usage_error(parsed.status().message());
    if (*parsed == ParseStatus::Done)
        return 0;
    if (Status s = run(options); !s.ok())
        exit_with_error(s);
    return 0;
}

/// The installed share/gardner/`relative` beside the running program
/// (PREFIX/bin/../share/gardner), if it is there, else `fallback` (the
/// source tree's, for a program run from the build).
std::string
installed_data_file(const std::string& relative, const std::string& fallback);

}  // namespace gardner::tools
