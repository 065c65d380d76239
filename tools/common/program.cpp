// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "common/program.h"

#include <cstdio>
#include <cstdlib>

namespace gardner::tools {

namespace {

    std::string g_name      = "gardner";
    void (*g_before_exit)() = nullptr;

    [[noreturn]] void exit_with(int status, const std::string& message)
    {
        if (g_before_exit)
            g_before_exit();
        std::fputs(message.c_str(), stderr);
        std::exit(status);
    }

}  // namespace

void
set_program_name(const std::string& name, void (*before_exit)())
{
    g_name        = name;
    g_before_exit = before_exit;
}

const std::string&
program_name()
{
    return g_name;
}

void
fatal(const std::string& why, int status)
{
    exit_with(status, g_name + ": " + why + "\n");
}

void
usage_error(const std::string& why)
{
    exit_with(2, g_name + ": " + why + "\n(see " + g_name + " --help)\n");
}

std::string
argparse_error(const std::string& e)
{
    const std::string invalid = "Invalid option \"", missing = "from option \"";
    if (e.compare(0, invalid.size(), invalid) == 0) {
        size_t end = e.find('"', invalid.size());
        if (end != std::string::npos)
            return "unknown option '"
                   + e.substr(invalid.size(), end - invalid.size()) + "'"
                   + e.substr(end + 1);
    }
    size_t m = e.find(missing);
    if (e.compare(0, 7, "Missing") == 0 && m != std::string::npos
        && e.back() == '"')
        return e.substr(m + missing.size(), e.size() - m - missing.size() - 1)
               + " needs a value";
    return e;
}

}  // namespace gardner::tools
