// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// gardner-povray's command line (tools/gardner-povray/command_line.h):
// every option read into Options, each refusal's exact text and status;
// and what its writer refuses.

#include "gardner-povray/command_line.h"
#include "gardner-povray/run.h"

#include "cli_support.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace gardner::povray;
using gardner::Status;

using gardner_test::Parsed;

namespace {

Parsed
parse(std::vector<const char*> args, Options& o, std::string& error)
{
    return gardner_test::parse_command("gardner-povray", std::move(args), o,
                                       error);
}

std::string
error_of(std::vector<const char*> args)
{
    return gardner_test::command_error<Options>("gardner-povray",
                                                std::move(args));
}

}  // namespace

TEST_CASE("povray options: the defaults and every option read", "[povray]")
{
    Options o;
    std::string error;
    REQUIRE(parse({ "s.json", "-o", "s.pov" }, o, error) == Parsed::Run);
    CHECK(o.scene_file == "s.json");
    CHECK_FALSE(o.default_scene);
    CHECK(o.out == "s.pov");
    CHECK(o.sigma == 0.006);
    CHECK(o.samples == 640);
    CHECK(o.width == 0);
    CHECK(o.only.empty());

    REQUIRE(
        parse({ "--default-scene", "-o", "d.pov", "--layer", "a", "--layer",
                "b", "--sigma", "0.01", "--samples", "20", "--res", "160x90" },
              o, error)
        == Parsed::Run);
    CHECK(o.default_scene);
    CHECK(o.only == std::set<std::string> { "a", "b" });
    CHECK(o.sigma == 0.01);
    CHECK(o.samples == 20);
    CHECK(o.width == 160);
    CHECK(o.height == 90);

    CHECK(parse({ "--help" }, o, error) == Parsed::Done);
    CHECK(parse({ "-h" }, o, error) == Parsed::Done);
    CHECK(parse({ "--version" }, o, error) == Parsed::Done);
}

TEST_CASE("povray options: a refusal names the option and what it expects",
          "[povray]")
{
    CHECK(error_of({ "--default-scene", "-o", "x.pov", "--res", "70000x9" })
          == "--res: '70000x9' is out of range; expected WxH with W and H "
             "integers from 1 to 65536");
    CHECK(error_of({ "--default-scene", "-o", "x.pov", "--sigma", "0" })
          == "--sigma: '0'; expected a density > 0 per world unit");
    CHECK(error_of({ "--default-scene", "-o", "x.pov", "--samples", "0" })
          == "--samples: '0'; expected an integer in 1..10000");
    CHECK(error_of({ "a.json", "b.json", "-o", "x.pov" })
          == "more than one scene given");
    CHECK(error_of({ "-o", "x.pov" })
          == "expected one scene file or --default-scene");
    CHECK(error_of({ "a.json", "--default-scene", "-o", "x.pov" })
          == "expected one scene file or --default-scene");
    CHECK(error_of({ "--default-scene" }) == "expected -o OUT.pov");
    CHECK(error_of({ "--default-scene", "-o" }) == "-o needs a value");
    CHECK(error_of({ "--rez", "8x8" }).rfind("unknown option '--rez'", 0) == 0);
}

TEST_CASE("povray: a layer that is not there is refused before writing",
          "[povray]")
{
    Options o;
    std::string error;
    REQUIRE(parse({ "--default-scene", "-o", "never.pov", "--layer", "moon" },
                  o, error)
            == Parsed::Run);
    Status e = run(o);
    CHECK(e.exit_status() == 1);
    CHECK(e.message() == "--layer moon: the scene has no layer of that name");
}
