// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// Sequences (lib/gardner/scene/sequence.h, keyframes.h): oiiotool's frame ranges
// and frame-number wildcards, and keyframed scene values checked against
// the interpolation written out here.

#include "gardner/scene/keyframes.h"
#include "gardner/scene/sequence.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace gardner::scene;

namespace {

std::string
frames_error(const std::string& text)
{
    std::vector<int> f;
    return parse_frames(text, f).message();
}

/// The value of `value` (JSON text) at `time`, as JSON text.
std::string
at(const std::string& value, double time)
{
    Json j = parse_json("{\"v\": " + value + "}");
    resolve_keyframes(j, time);
    return j["v"].dump();
}

std::string
keyframe_error(const std::string& value)
{
    try {
        at(value, 0);
    } catch (const SceneError& e) {
        return e.what();
    }
    return {};
}

}  // namespace

TEST_CASE("frame ranges read as oiiotool's --frames", "[animation]")
{
    // oiiotool's documented semantics (OpenImageIO's
    // Filesystem::enumerate_sequence): A-B inclusive, either way round;
    // xS every S-th from A; yS the complement of xS within A-B; a negative
    // step starts from B; negative frames; comma-separated, in order.
    using V = std::vector<int>;
    std::vector<int> f;
    REQUIRE(parse_frames("1-5", f).message().empty());
    CHECK(f == V { 1, 2, 3, 4, 5 });
    REQUIRE(parse_frames("1-9x4,20,30-31", f).message().empty());
    CHECK(f == V { 1, 5, 9, 20, 30, 31 });
    REQUIRE(parse_frames("7", f).message().empty());
    CHECK(f == V { 7 });
    REQUIRE(parse_frames("10-1", f).message().empty());
    CHECK(f == V { 10, 9, 8, 7, 6, 5, 4, 3, 2, 1 });
    REQUIRE(parse_frames("1-10x3", f).message().empty());
    CHECK(f == V { 1, 4, 7, 10 });
    REQUIRE(parse_frames("1-10y3", f).message().empty());
    CHECK(f == V { 2, 3, 5, 6, 8, 9 });
    REQUIRE(parse_frames("10-1x3", f).message().empty());
    CHECK(f == V { 10, 7, 4, 1 });
    REQUIRE(parse_frames("1-10x-3", f).message().empty());
    CHECK(f == V { 10, 7, 4, 1 });
    REQUIRE(parse_frames("-3--1", f).message().empty());
    CHECK(f == V { -3, -2, -1 });
    REQUIRE(parse_frames("-2-2x2,-7", f).message().empty());
    CHECK(f == V { -2, 0, 2, -7 });
    REQUIRE(
        parse_frames("1-3,2", f).message().empty());  // as given, repeats kept
    CHECK(f == V { 1, 2, 3, 2 });
    const std::string expected
        = "expected frames as oiiotool's --frames gives them: N, A-B, A-BxS "
          "or A-ByS (S a whole number, not 0), comma-separated, frames in "
          "-99999999..99999999";
    // What enumerate_sequence would read as something else.
    CHECK(frames_error("1-10x0") == "'1-10x0' in '1-10x0': " + expected);
    CHECK(frames_error("1.5") == "'1.5' in '1.5': " + expected);
    CHECK(frames_error("a-3") == "'a-3' in 'a-3': " + expected);
    CHECK(frames_error("1,,2") == "'' in '1,,2': " + expected);
    CHECK(frames_error("3-") == "'3-' in '3-': " + expected);
    CHECK(frames_error("--5") == "'--5' in '--5': " + expected);
    CHECK(frames_error(" 1") == "' 1' in ' 1': " + expected);
    CHECK(frames_error("1-5x") == "'1-5x' in '1-5x': " + expected);
    CHECK(frames_error("5x2") == "'5x2' in '5x2': " + expected);
    CHECK(frames_error("100000000")
          == "'100000000' in '100000000': " + expected);
    CHECK(frames_error("1-10y1")
          == "'1-10y1': no frames (a y step of 1 "
             "leaves none)");
    // Counted before any list is built.
    CHECK(frames_error("0-99999999")
          == "'0-99999999': more than a million frames");
    CHECK(frames_error("0-999999,0-1")
          == "'0-999999,0-1': more than a million frames");
}

TEST_CASE("a #### output name is warned about, oiiotool's 16 digits",
          "[animation]")
{
    CHECK(frame_pattern_warning("f.#.exr", 0).empty());
    CHECK(frame_pattern_warning("f.@@@@.exr", 0).empty());
    CHECK(frame_pattern_warning("f.####.exr", 4).empty());
    CHECK(frame_pattern_warning("out/f.####.exr", 0)
          == "-o out/f.####.exr: '####' is 16 digits in oiiotool's "
             "convention (4 per #), which this follows, not 4 as in Nuke's; "
             "for 4 digits write '@@@@' or give --framepadding 4");
    CHECK(frame_file_name("f.####.exr", 7).size()
          == std::string("f..exr").size() + 16);
}

TEST_CASE("frame-number wildcards as oiiotool substitutes them", "[animation]")
{
    // oiiotool (OpenImageIO's parse_pattern): each # is four digits, each
    // @ one, %0Nd N; --framepadding sets a #/@ run's digits.
    CHECK(frame_file_name("c.#.exr", 7) == "c.0007.exr");
    CHECK(frame_file_name("c.##.exr", 7) == "c.00000007.exr");
    CHECK(frame_file_name("c.#.exr", 7, 2) == "c.07.exr");
    CHECK(frame_file_name("c.####.exr", 7) == "c.0000000000000007.exr");
    CHECK(frame_file_name("c.####.exr", 7, 3) == "c.007.exr");
    CHECK(frame_file_name("c.@@@.exr", 7) == "c.007.exr");
    CHECK(frame_file_name("c.%04d.exr", 42) == "c.0042.exr");
    CHECK(frame_file_name("c.%d.exr", 42) == "c.42.exr");
    CHECK(frame_file_name("c.#.exr", 123456) == "c.123456.exr");
    CHECK(frame_file_name("100%.exr", 3) == "100%.exr");
    CHECK(has_frame_pattern("a.#.exr"));
    CHECK(has_frame_pattern("a.%03d.exr"));
    CHECK(has_frame_pattern("a.@.exr"));
    CHECK_FALSE(has_frame_pattern("a.exr"));
    CHECK_FALSE(has_frame_pattern("100%.exr"));
}

TEST_CASE("keyframed values interpolate and hold", "[animation]")
{
    const std::string lin = "{\"keyframes\": [[1, 10], [3, 30], [4, 0]]}";
    CHECK(at(lin, 0) == "10.0");  // held before the first key
    CHECK(at(lin, 2) == "20.0");
    CHECK(at(lin, 3.5) == "15.0");
    CHECK(at(lin, 9) == "0.0");  // held after the last
    // smooth: u²(3 - 2u) of the segment's fraction u.
    const std::string smooth
        = "{\"keyframes\": [[0, 0], [2, 8]], \"interpolation\": \"smooth\"}";
    double u = 0.25;
    CHECK(Json::parse(at(smooth, 0.5)).get<double>()
          == Approx(8 * u * u * (3 - 2 * u)).epsilon(1e-15));
    CHECK(at("{\"keyframes\": [[0, 1], [1, 5]], \"interpolation\": \"step\"}",
             0.99)
          == "1.0");
    CHECK(at("{\"keyframes\": [[0, [0, 10, 2]], [2, [4, 20, 2]]]}", 1)
          == "[2.0,15.0,2.0]");
    // Nested anywhere: inside arrays and objects.
    Json j = parse_json(
        "{\"a\": [{\"b\": {\"keyframes\": [[0, 0], [1, 1]]}}, 3]}");
    resolve_keyframes(j, 0.5);
    CHECK(j.dump() == "{\"a\":[{\"b\":0.5},3]}");
}

TEST_CASE("malformed keyframes are refused with their path", "[animation]")
{
    CHECK(keyframe_error("{\"keyframes\": [[1, 0], [1, 2]]}")
          == "v.keyframes[1]: keyframe times must increase; 1 follows 1");
    CHECK(keyframe_error("{\"keyframes\": [[0, 1], [1, [1, 2]]]}")
          == "v.keyframes[1][1]: every keyframe needs a value of the first's "
             "shape (1), got [1,2]");
    CHECK(keyframe_error("{\"keyframes\": [[0]]}")
          == "v.keyframes[0]: expected [time in seconds, value], got [0]");
    CHECK(keyframe_error("{\"keyframes\": []}")
          == "v.keyframes: expected a non-empty array of [time, value] pairs, "
             "got []");
    CHECK(keyframe_error("{\"keyframes\": [[0, \"a\"]]}")
          == "v.keyframes[0][1]: expected a number or an array of numbers, "
             "got \"a\"");
    CHECK(keyframe_error(
              "{\"keyframes\": [[0, 1]], \"interpolation\": \"cubic\"}")
          == "v.interpolation: expected \"linear\", \"smooth\" or \"step\", "
             "got \"cubic\"");
    CHECK(keyframe_error("{\"keyframes\": [[0, 1]], \"ease\": 1}")
              .find("v.ease: unknown key")
          == 0);
}

TEST_CASE("nesting is bounded: a deep document is refused by its path",
          "[animation]")
{
    // 30000 `[` inside a comment: comments are skipped, never walked.
    std::string deep = "{\"comment\": " + std::string(30000, '[')
                       + std::string(30000, ']') + "}";
    std::string err;
    try {
        parse_json(deep);
    } catch (const SceneError& e) {
        err = e.what();
    }
    std::string path = "comment";
    for (size_t k = 1; k < kMaxJsonDepth; ++k)
        path += "[0]";
    CHECK(err
          == path
                 + ": nested deeper than 64 arrays and objects; a scene "
                   "needs a few");
    // kMaxJsonDepth levels are read, and walked.
    std::string ok = std::string(kMaxJsonDepth, '[')
                     + "{\"keyframes\": [[0, 1], [2, 3]]}"
                     + std::string(kMaxJsonDepth, ']');
    CHECK_THROWS_AS(parse_json(ok), SceneError);  // the object is one more
    ok = std::string(kMaxJsonDepth - 1, '[') + "{\"v\": 1}"
         + std::string(kMaxJsonDepth - 1, ']');
    CHECK_NOTHROW(parse_json(ok));
    // A document built in code, deeper than the bound, is refused by the
    // walk instead of recursing without end.
    Json built = 1;
    for (int k = 0; k < 1000; ++k)
        built = Json::array({ built });
    CHECK_THROWS_WITH(resolve_keyframes(built, 0),
                      Catch::Contains("nested deeper than 64"));
}

TEST_CASE("comments are not walked, keyframes-like or not", "[animation]")
{
    Json j = parse_json("{\"comment\": {\"keyframes\": \"x\"}, \"a\": {"
                        "\"comment\": {\"keyframes\": 1}, \"keyframes\": "
                        "[[0, 2]]}}");
    resolve_keyframes(j, 0);
    CHECK(j.dump() == "{\"a\":2.0,\"comment\":{\"keyframes\":\"x\"}}");
}

TEST_CASE("interpolating keys near the largest double does not overflow",
          "[animation]")
{
    // b - a = -inf: reported as "null is not a number" before.
    CHECK(at("{\"keyframes\": [[0, 1e308], [1, -1e308]]}", 0.5) == "0.0");
    CHECK(at("{\"keyframes\": [[0, 1.7e308], [1, -1.7e308]]}", 0.25)
          == Json(1.7e308 * 0.75 + -1.7e308 * 0.25).dump());
    // Where b - a is finite the value is a + (b - a) u, as before.
    CHECK(at("{\"keyframes\": [[0, 1], [4, 2]]}", 1) == "1.25");
}

TEST_CASE("a sequence checks every frame within the keys and the ends",
          "[animation]")
{
    std::vector<int> frames;
    REQUIRE(parse_frames("0-999999", frames).message().empty());
    Json still = parse_json("{\"a\": 1}");
    CHECK(frames_to_check(still, frames, 24) == std::vector<int> { 0, 999999 });
    // Keys from 1 s to 2 s at 24 fps: frames 24..48, and the ends.
    Json keyed = parse_json(
        "{\"a\": {\"keyframes\": [[1, 0], [2, 1]]}, \"comment\": "
        "{\"keyframes\": [[100, 0]]}}");
    std::vector<int> expected { 0, 23 };
    for (int f = 24; f <= 48; ++f)
        expected.push_back(f);
    expected.push_back(49);
    expected.push_back(999999);
    CHECK(frames_to_check(keyed, frames, 24) == expected);
    double first, last;
    CHECK(keyframe_time_span(keyed, first, last));
    CHECK(first == 1);
    CHECK(last == 2);
    CHECK_FALSE(keyframe_time_span(still, first, last));
}
