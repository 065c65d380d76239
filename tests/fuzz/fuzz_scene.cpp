// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// libFuzzer target for the compositor's scene parser: the input is scene
/// JSON text for parse_scene(), and a scene that parses also builds its
/// camera (make_camera), as main() does before rendering.  A finding is a
/// crash, a sanitizer report, an exception other than the parser's own
/// escaping it, a leak or a timeout; a scene error is not one.

#include "gardner/scene/scene.h"

#include <cstdint>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    std::string text(reinterpret_cast<const char*>(data), size);
    gardner::scene::Scene scene;
    // An empty base folder: relative plate names resolve to the current
    // folder, and parse_scene() only records them (plates are read later).
    if (gardner::scene::parse_scene(text, "", scene).ok())
        (void)gardner::scene::make_camera(scene.camera);
    return 0;
}
