// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// gardner-bench's command line (tools/gardner-bench/command_line.h): every
// option read into Options, each refusal's exact text and status; and the
// scene its scene_read rows read.

#include "gardner-bench/command_line.h"
#include "gardner-bench/run.h"

#include "gardner/scene/scene.h"

#include "cli_support.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace gardner::bench;

using gardner_test::Parsed;

namespace {

Parsed
parse(std::vector<const char*> args, Options& o, std::string& error)
{
    return gardner_test::parse_command("gardner-bench", std::move(args), o,
                                       error);
}

std::string
error_of(std::vector<const char*> args)
{
    return gardner_test::command_error<Options>("gardner-bench",
                                                std::move(args));
}

}  // namespace

TEST_CASE("bench options: the defaults and every option read", "[bench]")
{
    Options o;
    std::string error;
    REQUIRE(parse({}, o, error) == Parsed::Run);
    CHECK(o.width == 2048);
    CHECK(o.height == 1024);
    CHECK(o.repeat == 3);
    CHECK(o.isa == gardner::PacketIsa::Best);
    CHECK(o.terms.empty());
    CHECK_FALSE(o.scene_given);
    REQUIRE(o.scene.size() > 13);
    CHECK(o.scene.compare(o.scene.size() - 13, 13, "bench500.json") == 0);

    REQUIRE(parse({ "--res", "64x32", "--repeat", "2", "--isa", "sse2",
                    "--terms", "4", "--scene", "s.json" },
                  o, error)
            == Parsed::Run);
    CHECK(o.width == 64);
    CHECK(o.height == 32);
    CHECK(o.repeat == 2);
    CHECK(o.isa == gardner::PacketIsa::SSE2);
    CHECK(o.terms == "4");
    CHECK(o.params.texture.terms == 4);
    CHECK(o.scene == "s.json");
    CHECK(o.scene_given);

    CHECK(parse({ "--help" }, o, error) == Parsed::Done);
    CHECK(parse({ "-h" }, o, error) == Parsed::Done);
    CHECK(parse({ "--version" }, o, error) == Parsed::Done);
}

TEST_CASE("bench options: a refusal names the option and what it expects",
          "[bench]")
{
    CHECK(error_of({ "--res", "0x5" })
          == "--res: '0x5' is out of range; expected WxH with W and H "
             "integers from 1 to 65536");
    CHECK(error_of({ "--res", "64" })
          == "--res: '64' is not of the form WxH; expected WxH with W and H "
             "integers from 1 to 65536");
    CHECK(error_of({ "--repeat", "0" })
          == "--repeat: '0'; expected an integer >= 1");
    CHECK(error_of({ "--isa", "neon" })
          == "--isa: 'neon'; expected sse2, avx2 or avx512f");
    CHECK(error_of({ "--terms", "17" }).rfind("--terms: key 'terms': '17'", 0)
          == 0);
    CHECK(error_of({ "--repeat" }) == "--repeat needs a value");
    CHECK(error_of({ "--bogus" }) == "unknown option '--bogus'");
}

TEST_CASE("bench: the scene_read rows' scene is read whole", "[bench]")
{
    gardner::scene::Scene scene;
    REQUIRE(gardner::scene::parse_scene(ellipsoid_scene_text(1000), "", scene)
                .message()
                .empty());
    REQUIRE(scene.layers.size() == 1);
    REQUIRE(scene.layers[0].ellipsoids.size() == 1000);
    CHECK(scene.layers[0].ellipsoids[999].ellipsoid.center().y
          == Approx(1000.0 + 999 % 101 - 50).epsilon(1e-12));
}
