// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// gardner-aa's command line (tools/gardner-aa/options.h): every option
// read into Options, and each refusal's exact text.

#include "options.h"
#include "setups.h"

#include "cli_support.h"
#include "gardner_name.h"

#include "gardner/keys.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace gardner::aa;

using gardner_test::Parsed;

namespace {

/// parse_args() on `args` (the program's name is added).
Parsed
parse(std::vector<std::string> args, Options& o, std::string& error)
{
    args.insert(args.begin(), "gardner-aa");
    std::vector<const char*> argv;
    for (const std::string& a : args)
        argv.push_back(a.c_str());
    o = Options();
    return gardner_test::outcome(parse_args(int(argv.size()), argv.data(), o),
                                 error);
}

std::string
error_of(std::vector<std::string> args)
{
    Options o;
    std::string error;
    return parse(std::move(args), o, error) == Parsed::Error ? error : "(none)";
}

}  // namespace

TEST_CASE("aa options: the defaults of --help", "[aa]")
{
    Options o;
    std::string error;
    REQUIRE(parse({}, o, error) == Parsed::Run);
    CHECK(error.empty());
    CHECK(o.setups
          == std::vector<std::string> {
              "sky", "sky_rotated", "zoom", "ellipsoids", "sweep1", "sweep2",
              "sweep3", "sweep4", "sweep5", "sweep6" });
    CHECK((o.width == 512 && o.height == 256));
    CHECK((o.sweep_width == 256 && o.sweep_height == 128));
    CHECK((o.zoom_width == 128 && o.zoom_height == 128));
    CHECK(o.zoom_frames == 12);
    CHECK(o.ref == 16);
    // --frame-res defaults to half of --res.
    CHECK((o.frames == 8 && o.frame_width == 256 && o.frame_height == 128));
    CHECK(o.frame_ref == 8);
    CHECK((o.texture_system && o.revision1 && o.revision2 && o.expect_row));
    CHECK_FALSE(o.sideband_row);
    CHECK(o.bake_max == 4096);
    CHECK(o.time == 0.1);
    CHECK(o.threads == 0);
    CHECK(o.out.empty());
    CHECK_FALSE(o.quiet);
    CHECK(o.command == "gardner-aa");
}

TEST_CASE("aa options: every option and key is read", "[aa]")
{
    Options o;
    std::string error;
    REQUIRE(parse({ "--setups",
                    "zoom,sky,sweep4",
                    "--res",
                    "96x64",
                    "--sweep-res",
                    "40x20",
                    "--zoom-res",
                    "48x40",
                    "--zoom-frames",
                    "6",
                    "--ref",
                    "8",
                    "--frames",
                    "3",
                    "--frame-ref",
                    "2",
                    "--no-revision-1",
                    "--no-revision-2",
                    "--no-erf",
                    "--sidebands",
                    "--no-texture-system",
                    "--bake-max",
                    "64",
                    "--time",
                    "0.25",
                    "--threads",
                    "3",
                    "--out",
                    "o/aa",
                    "-q",
                    "seed=3",
                    "pitch=20" },
                  o, error)
            == Parsed::Run);
    CHECK(error.empty());
    CHECK(o.setups == std::vector<std::string> { "zoom", "sky", "sweep4" });
    CHECK((o.width == 96 && o.height == 64));
    CHECK((o.sweep_width == 40 && o.sweep_height == 20));
    CHECK((o.zoom_width == 48 && o.zoom_height == 40));
    CHECK(o.zoom_frames == 6);
    CHECK(o.ref == 8);
    CHECK((o.frames == 3 && o.frame_width == 48 && o.frame_height == 32));
    CHECK(o.frame_ref == 2);
    CHECK_FALSE(
        (o.revision1 || o.revision2 || o.expect_row || o.texture_system));
    CHECK(o.sideband_row);
    CHECK(o.bake_max == 64);
    CHECK(o.time == 0.25);
    CHECK(o.threads == 3);
    CHECK(o.out == "o/aa");
    CHECK(o.quiet);
    CHECK(o.model.texture.seed == 3);
    CHECK(o.setup.pitch == 20);
    CHECK(o.command.rfind("gardner-aa --setups zoom,sky,sweep4 --res 96x64", 0)
          == 0);

    REQUIRE(
        parse({ "--frame-res", "30x20", "--res", "96x64", "--quiet" }, o, error)
        == Parsed::Run);
    CHECK((o.frame_width == 30 && o.frame_height == 20));
    CHECK(o.quiet);
}

TEST_CASE("aa options: --help and --version answer and stop", "[aa]")
{
    Options o;
    std::string error;
    CHECK(parse({ "--version" }, o, error) == Parsed::Done);
    CHECK(parse({ "--res", "96x64", "--help" }, o, error) == Parsed::Done);
    CHECK(parse({ "-h" }, o, error) == Parsed::Done);
    CHECK(error.empty());
}

TEST_CASE("aa options: a refusal names the option and what it expects", "[aa]")
{
    CHECK(error_of({ "--res", "0x5" })
          == "option '--res': '0x5' is out of range; expected WxH with W and "
             "H integers from 2 to 8192");
    CHECK(error_of({ "--zoom-res", "64" })
          == "option '--zoom-res': '64' is not of the form WxH; expected WxH "
             "with W and H integers from 2 to 8192");
    CHECK(error_of({ "--frame-res", "8xa" })
          == "option '--frame-res': '8xa' has a side that is not an integer; "
             "expected WxH with W and H integers from 2 to 8192");
    CHECK(error_of({ "--ref", "6" })
          == "option '--ref': '6' is not valid; expected a multiple of 4 in "
             "4..64 (the spectrum's fine grid has 4 points per pixel)");
    CHECK(error_of({ "--ref", "68" })
          == "option '--ref': '68' is not valid; expected an integer in "
             "4..64");
    CHECK(error_of({ "--zoom-frames", "1" })
          == "option '--zoom-frames': '1' is not valid; expected an integer "
             "in 2..64");
    CHECK(error_of({ "--threads", "x" })
          == "option '--threads': 'x' is not valid; expected an integer in "
             "0..1024");
    CHECK(error_of({ "--time", "-1" })
          == "option '--time': '-1' is not valid; expected a number in [0, "
             "60]");
    CHECK(error_of({ "--setups", "sky,moon" })
          == "option '--setups': 'sky,moon' is not valid; expected a "
             "comma-separated list of sky, sky_rotated, zoom, ellipsoids, "
             "sweep1, sweep2, sweep3, sweep4, sweep5, sweep6");
    CHECK(error_of({ "--setups", "sweep7" })
          == "option '--setups': 'sweep7' is not valid; expected a "
             "comma-separated list of sky, sky_rotated, zoom, ellipsoids, "
             "sweep1, sweep2, sweep3, sweep4, sweep5, sweep6");
    CHECK(error_of({ "--print-scene", "zoom" })
          == "option '--print-scene': 'zoom' is not valid; expected sky, "
             "sky_rotated, ellipsoids or sweep1 .. sweep6");
    CHECK(error_of({ "--sweep-res", "1x1" })
          == "option '--sweep-res': '1x1' is out of range; expected WxH with "
             "W and H integers from 2 to 8192");
    CHECK(error_of({ "--setups", "sky,sky" })
          == "option '--setups': 'sky,sky' is not valid; expected each setup "
             "once");
    CHECK(error_of({ "--out", "" })
          == "option '--out': expected a folder name");
    CHECK(error_of({ "--out" }) == "--out needs a value");
    CHECK(error_of({ "--bogus" }) == "unknown option '--bogus'");
    CHECK(error_of({ "--rez", "8x8" })
          == "unknown option '--rez' (did you mean --res?)");
    CHECK(error_of({ "-5" }) == "unknown option '-5'");
    CHECK(error_of({ "foo" }) == "'foo' is neither an option nor key=value");
    CHECK(error_of({ "aa=box" })
          == "key 'aa': every row sets its own mode; use aa_cutoff for the "
             "cutoff");
    const std::string accepted
        = "the model keys (model names) or the setup keys altitude, "
          "camera_height, heading, pitch, roll, fov, field_pitch, field_fov, "
          "step, zoom, zoom_center";
    CHECK(error_of({ "seeds=3" })
          == "unknown key 'seeds' (in 'seeds=3'); did you mean 'seed'? "
             "Expected one of "
                 + accepted);
    CHECK(error_of({ "zoom_centre=1,2" })
          == "unknown key 'zoom_centre' (in 'zoom_centre=1,2'); did you mean "
             "'zoom_center'? Expected one of "
                 + accepted);
    CHECK(error_of({ "bogus=3" })
          == "unknown key 'bogus' (in 'bogus=3'); expected one of " + accepted);
    CHECK(error_of({ "pitch=100" })
          == "key 'pitch': '100' is out of range; expected a number of "
             "degrees in [-90, 90]");
    CHECK(error_of({ "gain=1.5" })
          == "key 'gain': '1.5' is out of range; expected a number in (0, "
             "1)");
    // The first refusal is the one reported, and nothing after it runs.
    CHECK(error_of({ "--ref", "6", "--res", "0x5", "--help" })
          == "option '--ref': '6' is not valid; expected a multiple of 4 in "
             "4..64 (the spectrum's fine grid has 4 points per pixel)");
}

TEST_CASE("aa options: a setup key is refused in the plug-in's words", "[aa]")
{
    using gardner::find_key;
    // set_setup_param's message for `key`=`value`, and whether it is a
    // setup key.
    auto setup_error = [](const std::string& key, const std::string& value) {
        SetupParams p;
        bool known      = false;
        std::string err = set_setup_param(p, key, value, known).message();
        CHECK(known);
        return err;
    };
    // The plug-in's name parser on its key of the same name.
    auto plugin_error = [](const char* key, const std::string& value) {
        gardner::ImageRequest r;
        return gardner::apply_key(r, key, value).message();
    };
    CHECK(setup_error("pitch", "95") == plugin_error("pitch", "95"));
    CHECK(setup_error("pitch", "95")
          == "key 'pitch': '95' is out of range; expected a number of "
             "degrees in [-90, 90]");
    CHECK(setup_error("pitch", "up") == plugin_error("pitch", "up"));
    CHECK(setup_error("fov", "180") == plugin_error("fov", "180"));
    CHECK(setup_error("fov", "180")
          == "key 'fov': '180' is out of range; expected a number of "
             "degrees in (0, 180)");
    CHECK(setup_error("heading", "north") == plugin_error("heading", "north"));
    CHECK(setup_error("altitude", "nan") == plugin_error("altitude", "nan"));
    // field_pitch and field_fov have the ranges of pitch and fov.
    CHECK(find_key("aa", "field_pitch")->range_text()
          == find_key("view", "pitch")->range_text());
    CHECK(setup_error("field_fov", "0")
          == "key 'field_fov': '0' is out of range; expected a number of "
             "degrees in (0, 180)");
    CHECK(setup_error("step", "-1")
          == "key 'step': '-1' is out of range; expected a number >= 0");
    // Accepted values are stored.
    SetupParams p;
    bool known = false;
    CHECK(set_setup_param(p, "field_pitch", "-12.5", known).message().empty());
    CHECK((known && p.field_pitch == -12.5));
    CHECK(set_setup_param(p, "zoom", "0.5,2", known).message().empty());
    CHECK((p.zoom_from == 0.5 && p.zoom_to == 2));
    CHECK(set_setup_param(p, "gain", "0.5", known).message().empty());
    CHECK_FALSE(known);
}
