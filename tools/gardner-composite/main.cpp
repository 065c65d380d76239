// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner-composite: render a cloud scene (sky-plane layers and ellipsoid
/// layers over a background, model.md §5-9) into a multi-layer scene-linear
/// OpenEXR and display-referred images, colour through OpenColorIO.
///
///   gardner-composite [options] scene.json -o out.exr [-o out.png ...]
///   gardner-composite --default-scene -o out/clouds.exr -o out/clouds.png

#include "command_line.h"
#include "gardner/scene/scene.h"
#include "run.h"

#include "common/program.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/sysutil.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

using namespace gardner::composite;

namespace {

/// Let OpenImageIO find the gardner plug-in (for `gardner:` backgrounds)
/// next to this program, in the build tree or where it is installed, when
/// the search path ($OIIO_LIBRARY_PATH, as the README sets it) does not
/// already hold it: OpenImageIO compares plug-ins by path, and the same
/// file under two spellings is reported as "gardner had multiple plugins".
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

}  // namespace

int
main(int argc, char** argv)
{
    Options o;
    std::string why;
    gardner::tools::set_program_name("gardner-composite");
    switch (parse_command_line(argc, (const char**)argv, o, why)) {
    case ParseStatus::Done: return 0;
    case ParseStatus::Error: gardner::tools::usage_error(why);
    case ParseStatus::Run: break;
    }
    if (o.print_default_scene) {
        std::fputs(default_scene_text().c_str(), stdout);
        return 0;
    }
    for (const std::string& w : o.warnings)
        std::fprintf(stderr, "gardner-composite: warning: %s\n", w.c_str());
    add_plugin_paths();
    if (o.threads > 0)
        OIIO::attribute("threads", o.threads);
    // Status 2: what the command line asked for is wrong (a --region
    // outside the frame, a display output of a part), a usage error like
    // those of parse_command_line().
    if (RunError e = run(o)) {
        if (e.status == 2)
            gardner::tools::usage_error(e.message);
        gardner::tools::fatal(e.message, e.status);
    }
    return 0;
}
