// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "common/program.h"

#include "gardner/scene/scene.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/sysutil.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>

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

void
exit_with_error(const Status& status)
{
    if (status.exit_status() == 2)
        usage_error(status.message());
    fatal(status.message(), status.exit_status());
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

void
add_help_alias(OIIO::ArgParse& ap)
{
    ap.arg("-h")
        .help("the same as --help")
        .action([&ap](OIIO::cspan<const char*>) {
            ap.print_help();
            ap.abort();
        });
}

void
ArgChecks::refuse(const Status& why)
{
    if (!why.ok() && m_first.ok()) {
        m_first = Status::usage(why.message());
        m_ap.abort();
    }
}

Expected<ParseStatus>
ArgChecks::parse(int argc, const char* const* argv)
{
    if (m_ap.parse_args(argc, const_cast<const char**>(argv)) < 0)
        return Status::usage(argparse_error(m_ap.geterror()));
    if (!m_first.ok())
        return m_first;
    if (m_ap.aborted())  // --help or --version, already answered
        return ParseStatus::Done;
    return ParseStatus::Run;
}

const Range&
resolution_range()
{
    return find_key(scene::scene_key_table(), "camera", "resolution")->range;
}

Status
parse_resolution(std::string_view text, int& width, int& height,
                 const Range& sides)
{
    const KeyDesc size { "", "", KeyType::Size, sides, "" };
    const size_t x = text.find('x');
    int64_t w = 0, h = 0;
    std::string why;
    if (x == std::string_view::npos)
        why = "is not of the form WxH";
    else if (!parse_integer(text.substr(0, x), w).ok()
             || !parse_integer(text.substr(x + 1), h).ok())
        why = "has a side that is not an integer";
    else if (!sides.contains(double(w)) || !sides.contains(double(h)))
        why = "is out of range";
    if (!why.empty())
        return Status::error(refusal_text("'" + std::string(text) + "'",
                                          refusal(why, size.expected_text())));
    width  = int(w);
    height = int(h);
    return {};
}

void
add_plugin_paths()
{
    auto has_plugin = [](const std::string& dir) {
        return !dir.empty()
               && access((dir + "/gardner.imageio.so").c_str(), R_OK) == 0;
    };
    std::string path;
    OIIO::getattribute("plugin_searchpath", path);
    const char* env = std::getenv("OIIO_LIBRARY_PATH");
    for (const std::string& list : { path, std::string(env ? env : "") }) {
        size_t start = 0;
        while (start <= list.size()) {
            size_t end = list.find_first_of(":;", start);
            if (end == std::string::npos)
                end = list.size();
            if (has_plugin(list.substr(start, end - start)))
                return;
            start = end + 1;
        }
    }
    std::string dir = OIIO::Filesystem::parent_path(
        OIIO::Sysutil::this_program_path());
    if (dir.empty())
        return;
    for (const char* rel :
         { "/../../plugins", "/../lib/OpenImageIO-plugins" }) {
        char real[4096];
        if (realpath((dir + rel).c_str(), real) && has_plugin(real)) {
            OIIO::attribute("plugin_searchpath",
                            path + (path.empty() ? "" : ":") + real);
            return;
        }
    }
}

std::string
installed_data_file(const std::string& relative, const std::string& fallback)
{
    std::string dir = OIIO::Filesystem::parent_path(
        OIIO::Sysutil::this_program_path());
    std::string installed = dir + "/../share/gardner/" + relative;
    if (!dir.empty() && OIIO::Filesystem::is_regular(installed)) {
        char real[4096];
        if (realpath(installed.c_str(), real))
            return real;
    }
    return fallback;
}

}  // namespace gardner::tools
