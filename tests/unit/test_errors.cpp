// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// The error catalogue (docs/errors.md): each message that no other test
/// checks, against the input that causes it.  Messages checked elsewhere
/// are named in the catalogue's last column.

#include "gardner/scene/scene.h"
#include "gardner_name.h"

#include <OpenImageIO/filesystem.h>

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
    return parse_gardner_name(name, r).message();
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
    scene::Scene scene;
    return scene::parse_scene(text, "", scene).message();
}

}  // namespace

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
    // to escape parse_scene().message() and terminate the compositor.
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

TEST_CASE("Errors: a key given twice in a name or a preset file",
          "[errors][gardnername]")
{
    // One rule with scene files: the second value is refused, not kept.
    CHECK(name_error("gardner:seed=3:res=8x8:seed=4")
          == "key 'seed' is given twice ('3' and '4'); each key may appear "
             "once in a name");
    std::string path = "gardner_errors_dup.gardner";
    std::ofstream(path) << "";
    std::string rest_twice = name_error(path + "?fx=2&fx=2");
    std::ofstream(path) << "res = 8x8\nseed = 3\n# again\nseed = 3\n";
    std::string twice = name_error(path);
    // A REST key over the file's overrides it: not a duplicate.
    ImageRequest over;
    std::string over_error
        = parse_gardner_name(path + "?res=16x4", over).message();
    std::ofstream(path) << "res = 8x8\nseed = 3\n";
    ImageRequest rest;
    std::string rest_error
        = parse_gardner_name(path + "?seed=9", rest).message();
    std::remove(path.c_str());
    CHECK(rest_twice
          == "key 'fx' is given twice ('2' and '2'); each key may appear "
             "once in a name");
    CHECK(twice
          == path
                 + ":4: key 'seed' is given twice ('3' and '3'); each key "
                   "may appear once in a preset file");
    CHECK_THAT(over_error, Contains(path + ":4: key 'seed' is given twice"));
    CHECK(rest_error.empty());
    CHECK(rest.model.texture.seed == 9);
    CHECK(rest.width == 8);
}

TEST_CASE("Errors: a .gardner name names a preset file, with '?' or without",
          "[errors][gardnername]")
{
    // One meaning in every folder: a missing file is an error naming the
    // path looked for, never the default texture.
    const std::string cwd = OIIO::Filesystem::current_path();
    const std::string why
        = ": no such file (a name ending in .gardner, with or without "
          "?key=value pairs, names a preset file; a texture without a file "
          "is gardner:key=value:...)";
    CHECK(name_error("no_such_preset.gardner")
          == "cannot read preset file 'no_such_preset.gardner' (" + cwd
                 + "/no_such_preset.gardner)" + why);
    CHECK(name_error("no_such_preset.gardner?seed=2")
          == "cannot read preset file 'no_such_preset.gardner' (" + cwd
                 + "/no_such_preset.gardner)" + why);
    CHECK(name_error("/no/such/dir/p.gardner?")
          == "cannot read preset file '/no/such/dir/p.gardner'" + why);
    CHECK_THAT(name_error(".gardner?seed=1"),
               Contains("'.gardner' (" + cwd + "/.gardner): no such file"));
}

TEST_CASE("Names: the bare format name is the default texture",
          "[errors][gardnername]")
{
    // OpenImageIO hands the reader over for `gardner` without asking it;
    // the name must then open, to the texture `gardner:` names.
    CHECK(is_gardner_name("gardner"));
    ImageRequest bare, prefix;
    CHECK(parse_gardner_name("gardner", bare).message().empty());
    CHECK(parse_gardner_name("gardner:", prefix).message().empty());
    auto text = [](const ImageRequest& r) {
        std::string s;
        for (const KeyValue& kv : r.resolved())
            s += kv.key + "=" + kv.value + " ";
        return s;
    };
    CHECK(text(bare) == text(prefix));
    CHECK(bare.width == 1024);
    // Only that exact name: other spellings are no Gardner name.
    for (const char* n : { "Gardner", "GARDNER", "gardner?", "gardners" }) {
        INFO(n);
        CHECK_FALSE(is_gardner_name(n));
        CHECK_THAT(name_error(n), Contains("is not a Gardner name"));
    }
}

TEST_CASE("Names: a preset file may start with a UTF-8 byte-order mark",
          "[errors][gardnername]")
{
    std::string path = "gardner_errors_bom.gardner";
    std::ofstream(path, std::ios::binary) << "\xEF\xBB\xBFres = 48x16\n";
    ImageRequest r;
    std::string error = parse_gardner_name(path, r).message();
    // Only at the very start: a BOM inside a later line is part of a key.
    std::ofstream(path, std::ios::binary)
        << "seed = 1\n\xEF\xBB\xBFres = 48x16\n";
    std::string later = name_error(path);
    std::remove(path.c_str());
    CHECK(error.empty());
    CHECK(r.width == 48);
    CHECK(r.height == 16);
    CHECK_THAT(later, Contains(path + ":2: unknown key '\xEF\xBB\xBFres'"));
}
