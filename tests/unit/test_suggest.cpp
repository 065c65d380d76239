// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// "Did you mean" (util/suggest.h): the edit distance against hand-checked
// pairs, the closest name within the distance a word's length allows, and
// the one message form every reader uses.

#include "gardner/util/suggest.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace gardner;

TEST_CASE("Suggest: edit distances, hand-checked", "[suggest]")
{
    struct Case {
        const char *a, *b;
        size_t d;
    };
    for (const Case& c : {
             Case { "", "", 0 },
             Case { "", "seed", 4 },
             Case { "seed", "seed", 0 },
             Case { "Seed", "seed", 0 },       // case is ignored
             Case { "sede", "seed", 1 },       // one transposition
             Case { "centre", "center", 1 },   // "re" for "er"
             Case { "gian", "gain", 1 },       //
             Case { "seeds", "seed", 1 },      // one insertion
             Case { "sed", "seed", 1 },        // one deletion
             Case { "fz", "fx", 1 },           // one substitution
             Case { "colour", "color", 1 },    //
             Case { "kitten", "sitting", 3 },  // the textbook case
             Case { "ca", "abc", 3 },          // OSA: no edit of a swap
             Case { "altitute", "altitude", 1 },
             Case { "shadowdensity", "shadow_density", 1 },
             Case { "visiblity", "visibility", 1 },
             Case { "abc", "xyz", 3 },
         }) {
        CAPTURE(c.a, c.b);
        CHECK(edit_distance(c.a, c.b) == c.d);
        CHECK(edit_distance(c.b, c.a) == c.d);
    }
}

TEST_CASE("Suggest: the closest name within a distance for the length",
          "[suggest]")
{
    CHECK(suggestion_distance(1) == 0);
    CHECK(suggestion_distance(2) == 1);
    CHECK(suggestion_distance(4) == 1);
    CHECK(suggestion_distance(5) == 2);
    CHECK(suggestion_distance(8) == 2);
    CHECK(suggestion_distance(9) == 3);
    CHECK(suggestion_distance(40) == 3);
    const std::vector<std::string> names
        = { "seed",   "center", "fx",   "fy",     "radii",
            "region", "res",    "gain", "layers", "zoom_center" };
    struct Case {
        const char *word, *near;
    };
    for (const Case& c : {
             Case { "sede", "seed" }, Case { "centre", "center" },
             Case { "Center", "center" },
             Case { "fz", "fx" },         // the first of fx and fy
             Case { "radius", "radii" },  // 2 of 6 letters
             Case { "regoin", "region" }, Case { "layer", "layers" },
             Case { "zoomcentre", "zoom_center" },
             Case { "ga", "" },        // 2 from gain: too far for 2 letters
             Case { "x", "" },         // one letter suggests nothing
             Case { "bogus", "" },     //
             Case { "radiuses", "" },  // 3 from radii, 2 allowed for 8
             Case { "seed", "" },      // a name itself
         }) {
        CAPTURE(c.word);
        CHECK(closest_name(c.word, names) == c.near);
    }
    CHECK(closest_name("seed", {}).empty());
}

TEST_CASE("Suggest: the message", "[suggest]")
{
    CHECK(unknown_key_text("sede", " (in 'sede=3')", { "seed", "res" },
                           "seed, res")
          == "unknown key 'sede' (in 'sede=3'); did you mean 'seed'? "
             "Expected one of seed, res");
    CHECK(unknown_key_text("bogus", "", { "seed", "res" }, "seed, res")
          == "unknown key 'bogus'; expected one of seed, res");
}
