// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// The REST form's pairs (gardnername.h): where the plug-in's splitting
/// differs from OpenImageIO 2.4's Strutil::get_rest_arguments(), which it
/// therefore does not use.  That function fills a std::map (a key given
/// twice keeps its last value, silently, and the pairs come back sorted,
/// not as written), refuses an empty pair (`a=1&&b=2`, a trailing `&`)
/// with a bare `false`, and keeps spaces in keys.  Neither decodes
/// %-escapes.  (A key given twice is refused: test_errors.cpp.)

#include "gardnername.h"

#include <catch2/catch.hpp>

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

}  // namespace



TEST_CASE("REST names: the first bad pair as written is the one reported",
          "[gardnername][rest]")
{
    // Sorted, 'aa' would come first.
    CHECK_THAT(name_error("x.gardner?res=8x4&seed=oops&aa=bogus"),
               Contains("key 'seed': 'oops'"));
    CHECK_THAT(name_error("x.gardner?res=8x4&aa=bogus&seed=oops"),
               Contains("key 'aa': 'bogus'"));
}

TEST_CASE("REST names: empty pairs are skipped, as in the colon form",
          "[gardnername][rest]")
{
    ImageRequest rest, colon;
    CHECK(parse_gardner_name("x.gardner?&seed=3&&res=8x4&", rest).empty());
    CHECK(parse_gardner_name("gardner::seed=3::res=8x4:", colon).empty());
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
    ImageRequest r;
    CHECK(parse_gardner_name("x.gardner?seed = 3 & res= 8x4", r).empty());
    CHECK(r.model.texture.seed == 3);
    CHECK(r.width == 8);
}

TEST_CASE("REST names: a pair without '=' is named in the message",
          "[gardnername][rest]")
{
    CHECK(name_error("x.gardner?res=8x4&seed3")
          == "'seed3' is not of the form key=value");
    CHECK(name_error("x.gardner?=3") == "'=3' is not of the form key=value");
}

TEST_CASE("REST names: %-escapes are not decoded", "[gardnername][rest]")
{
    // As in OpenImageIO's REST arguments: the text is the value.
    CHECK_THAT(name_error("x.gardner?channels=T%2CTR"),
               Contains("key 'channels': 'T%2CTR'"));
    ImageRequest r;
    CHECK(parse_gardner_name("x.gardner?channels=T,TR,A", r).empty());
    CHECK(r.channels.size() == 3);
}
