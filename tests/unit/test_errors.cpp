// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// The error catalogue (docs/errors.md): each message that no other test
/// checks, against the input that causes it.  Messages checked elsewhere
/// are named in the catalogue's last column.

#include "gardnername.h"
#include "scene.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>

using namespace gardner;
using Catch::Matchers::Contains;

namespace {

std::string
name_error(const std::string& name)
{
    ImageRequest r;
    return parse_gardner_name(name, r);
}

/// A scene that parses, with `camera` and `layer` spliced in.
std::string
scene_error(const std::string& camera, const std::string& layer = "")
{
    std::string text
        = R"({"camera": {"position": [0, 0, 0], "look_at": [0, 10, 0])" + camera
          + R"(}, "layers": [{"name": "s", "type": "plane",
                       "altitude": 100)"
          + layer + "}]}";
    composite::Scene scene;
    return composite::parse_scene(text, "", scene);
}

} // namespace

TEST_CASE("Errors: the plug-in's cross-key messages", "[errors][gardnername]")
{
    CHECK(name_error("gardner:view=sky:camera_height=10:altitude=10")
          == "key 'camera_height': the camera lies in the sky plane "
             "(camera_height = altitude); expected a height other than 10");
    CHECK(name_error("gardner:view=sky:tileable=1")
          == "key 'tileable': a tileable texture needs view=plane");
    CHECK_THAT(name_error("gardner:channels=R,G,B"),
               Contains("key 'channels': 'R,G,B' has colour without 'A'; "
                        "expected 'A' in the list too"));
}

TEST_CASE("Errors: a preset line without '=' names the file and line",
          "[errors][gardnername]")
{
    std::string path = "gardner_errors_test.gardner";
    std::ofstream(path) << "# a preset\nres = 64x32\nseed 4\n";
    std::string error = name_error(path);
    std::remove(path.c_str());
    CHECK_THAT(error, Contains(path + ":3: "));
    CHECK_THAT(error, Contains("'seed 4' is not of the form key = value"));
}

TEST_CASE("Errors: the scene's numbers beyond a double and its resolution",
          "[errors][composite]")
{
    // nlohmann-json refuses 1e999 with an exception of its own, which used
    // to escape parse_scene() and terminate the compositor.
    CHECK(scene_error(", \"vfov\": 1e999")
          == "camera.vfov: number overflow parsing '1e999'; expected a "
             "finite number (within 1.8e308)");
    CHECK_THAT(scene_error("", ", \"d\": -1e999"),
               Contains("layers[0].d: number overflow parsing '-1e999'"));
    CHECK_THAT(scene_error(", \"up\": [0, 1e400, 1]"),
               Contains("camera.up[1]: number overflow"));
    CHECK(scene_error(", \"resolution\": [0, 10]")
          == "camera.resolution: expected two integers [width, height] in "
             "1..65536, got [0,10]");
    CHECK_THAT(scene_error(", \"resolution\": [65537, 10]"),
               Contains("in 1..65536"));
    CHECK_THAT(scene_error(", \"resolution\": [18446744073709551615, 10]"),
               Contains("in 1..65536"));
    CHECK_THAT(scene_error(", \"resolution\": [1.5, 10]"),
               Contains("in 1..65536"));
}
