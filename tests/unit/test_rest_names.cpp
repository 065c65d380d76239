// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// The REST form's pairs (gardner_name.h): where the plug-in's splitting
/// differs from OpenImageIO 2.4's Strutil::get_rest_arguments(), which it
/// therefore does not use.  That function fills a std::map (a key given
/// twice keeps its last value, silently, and the pairs come back sorted,
/// not as written), refuses an empty pair (`a=1&&b=2`, a trailing `&`)
/// with a bare `false`, and keeps spaces in keys.  Neither decodes
/// %-escapes.  (A key given twice is refused: test_errors.cpp.)  The part
/// before `?` always names a preset file, so each case names one.

#include "gardner_name.h"

#include <OpenImageIO/filesystem.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

using namespace gardner;
using Catch::Matchers::Contains;

namespace {

std::string
name_error(const std::string& name)
{
    ImageRequest r;
    return parse_gardner_name(name, r).message();
}

/// A preset file in the working directory for the life of the object.
/// `name` in the working folder, made this process's own: CTest runs each
/// case in a process of its own, in parallel, and cases that share a file
/// name must not remove each other's file.
std::string
own_name(const std::string& name)
{
    return std::to_string(getpid()) + "_" + name;
}

/// A preset file own_name(p), removed at the end of the case.
struct PresetFile {
    std::string path;
    explicit PresetFile(const std::string& p, const std::string& text = "")
        : path(own_name(p))
    {
        std::ofstream(path) << text;
    }
    ~PresetFile() { std::remove(path.c_str()); }
};

}  // namespace



TEST_CASE("REST names: the part before '?' is the preset file it extends",
          "[gardnername][rest]")
{
    PresetFile file("gardner_rest_cumulus.gardner", "res = 8x4\nseed = 7\n");
    ImageRequest r;
    CHECK(parse_gardner_name(file.path + "?seed=4", r).message() == "");
    CHECK(r.width == 8);  // the file's
    CHECK(r.height == 4);
    CHECK(r.model.texture.seed == 4);  // the REST pair's, over the file's
    CHECK(r.preset_file == file.path);
}

TEST_CASE("REST names: a missing preset file is an error naming the path",
          "[gardnername][rest]")
{
    // Not the default texture: in a folder without the file the name would
    // otherwise mean something other than in a folder with it.
    const std::string name = own_name("gardner_rest_missing.gardner");
    REQUIRE_FALSE(OIIO::Filesystem::exists(name));
    const std::string tried = OIIO::Filesystem::current_path() + "/" + name;
    for (const std::string& rest : { name + "?seed=4", name + "?", name }) {
        INFO(rest);
        CHECK_THAT(name_error(rest),
                   Contains("cannot read preset file '" + name + "' (" + tried
                            + "): no such file"));
        CHECK_THAT(name_error(rest), Contains("gardner:key=value"));
    }
    // The same name where the file exists reads it.
    PresetFile file("gardner_rest_missing.gardner", "seed = 7\n");
    REQUIRE(file.path == name);
    ImageRequest r;
    CHECK(parse_gardner_name(name + "?res=8x4", r).message() == "");
    CHECK(r.model.texture.seed == 7);
}



TEST_CASE("REST names: the first bad pair as written is the one reported",
          "[gardnername][rest]")
{
    PresetFile x("gardner_rest_x.gardner");
    // Sorted, 'aa' would come first.
    CHECK_THAT(name_error(x.path + "?res=8x4&seed=oops&aa=bogus"),
               Contains("key 'seed': 'oops'"));
    CHECK_THAT(name_error(x.path + "?res=8x4&aa=bogus&seed=oops"),
               Contains("key 'aa': 'bogus'"));
}

TEST_CASE("REST names: empty pairs are skipped, as in the colon form",
          "[gardnername][rest]")
{
    PresetFile x("gardner_rest_x.gardner");
    ImageRequest rest, colon;
    CHECK(parse_gardner_name(x.path + "?&seed=3&&res=8x4&", rest)
              .message()
              .empty());
    CHECK(parse_gardner_name("gardner::seed=3::res=8x4:", colon)
              .message()
              .empty());
    CHECK(rest.model.texture.seed == 3);
    CHECK(rest.width == 8);
    CHECK(rest.height == 4);
    CHECK(rest.resolved().size() == colon.resolved().size());
    for (size_t i = 0; i < rest.resolved().size(); ++i)
        CHECK(rest.resolved()[i].value == colon.resolved()[i].value);
}

TEST_CASE("REST names: spaces around keys and values are trimmed",
          "[gardnername][rest]")
{
    PresetFile x("gardner_rest_x.gardner");
    ImageRequest r;
    CHECK(parse_gardner_name(x.path + "?seed = 3 & res= 8x4", r)
              .message()
              .empty());
    CHECK(r.model.texture.seed == 3);
    CHECK(r.width == 8);
}

TEST_CASE("REST names: a pair without '=' is named in the message",
          "[gardnername][rest]")
{
    PresetFile x("gardner_rest_x.gardner");
    CHECK(name_error(x.path + "?res=8x4&seed3")
          == "'seed3' is not of the form key=value");
    CHECK(name_error(x.path + "?=3") == "'=3' is not of the form key=value");
}

TEST_CASE("REST names: %-escapes are not decoded", "[gardnername][rest]")
{
    PresetFile x("gardner_rest_x.gardner");
    // As in OpenImageIO's REST arguments: the text is the value.
    CHECK_THAT(name_error(x.path + "?channels=T%2CTR"),
               Contains("key 'channels': 'T%2CTR'"));
    ImageRequest r;
    CHECK(parse_gardner_name(x.path + "?channels=T,TR,A", r).message().empty());
    CHECK(r.channels.size() == 3);
}
