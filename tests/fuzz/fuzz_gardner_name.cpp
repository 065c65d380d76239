// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// libFuzzer target for what a Gardner name asks for: the input is tried as
/// a name of every form (parse_gardner_name) and, written to a temporary
/// file, as a preset file (read_preset_file).  A finding is a crash, a
/// sanitizer report, an exception escaping the parser (the plug-in must
/// never throw into its host), a leak or a timeout; a parse error is not
/// one.

#include "gardner_name.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {

/// One file per process, rewritten for each input: libFuzzer runs inputs
/// one after another in a process.
const std::string&
preset_path()
{
    static const std::string path = "/tmp/gardner-fuzz-"
                                    + std::to_string(getpid()) + ".gardner";
    return path;
}

void
exercise(const gardner::Status& status, const gardner::ImageRequest& request)
{
    // A request that parsed must also describe itself: that is what the
    // plug-in's metadata and fingerprint do right after open().
    if (status.ok()) {
        (void)request.resolved();
        (void)request.resolved_window();
    }
}

}  // namespace

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    std::string text(reinterpret_cast<const char*>(data), size);
    {
        gardner::ImageRequest request;
        exercise(gardner::parse_gardner_name(text, request), request);
    }
    {
        gardner::ImageRequest request;
        exercise(gardner::parse_gardner_name("gardner:" + text, request),
                 request);
    }
    {
        std::ofstream(preset_path(), std::ios::binary | std::ios::trunc)
            << text;
        gardner::ImageRequest request;
        gardner::Status status = gardner::read_preset_file(preset_path(),
                                                           request);
        if (status.ok())
            status = gardner::finish_request(request);
        exercise(status, request);
        // The preset file extended by REST pairs, as `cumulus.gardner?seed=4`.
        gardner::ImageRequest extended;
        exercise(gardner::parse_gardner_name(preset_path() + "?seed=4",
                                             extended),
                 extended);
        // The input as REST pairs, over that file.
        gardner::ImageRequest rest;
        exercise(gardner::parse_gardner_name(preset_path() + "?" + text, rest),
                 rest);
    }
    return 0;
}
