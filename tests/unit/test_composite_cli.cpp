// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// gardner-composite's command line (command_line.h), its progress lines
// (common/progress.h), the EXR's far depth (exr.h) and the working space's
// chromaticities (color.h).

#include "color.h"
#include "command_line.h"
#include "exr.h"

#include "cli_support.h"
#include "common/program.h"
#include "common/progress.h"

#include <OpenImageIO/argparse.h>
#include <OpenImageIO/imageio.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <regex>
#include <string>
#include <unistd.h>
#include <vector>

using namespace gardner::scene;
using namespace gardner::composite;
using namespace gardner::tools;

using gardner_test::Parsed;

namespace {

/// parse_command_line() on `args` (the program's name is added).
Parsed
parse(std::vector<std::string> args, Options& o, std::string& error)
{
    args.insert(args.begin(), "gardner-composite");
    std::vector<const char*> argv;
    for (const std::string& a : args)
        argv.push_back(a.c_str());
    o = Options();
    return gardner_test::outcome(parse_command_line(int(argv.size()),
                                                    argv.data(), o),
                                 error);
}

std::string
error_of(std::vector<std::string> args)
{
    Options o;
    std::string error;
    return parse(std::move(args), o, error) == Parsed::Error ? error : "(none)";
}

/// What `update` calls write in Lines mode.
std::string
lines_of(const std::vector<std::pair<int, double>>& updates, int total)
{
    char* buf    = nullptr;
    size_t size  = 0;
    std::FILE* f = open_memstream(&buf, &size);
    {
        Progress p(f, ProgressMode::Lines, "gardner-composite: frame 3: ");
        for (const auto& [done, t] : updates)
            p.update(done, total, t);
        p.finish();
    }
    std::fclose(f);
    std::string out(buf, size);
    free(buf);
    return out;
}

}  // namespace

TEST_CASE("the command line keeps every option and its meaning", "[cli]")
{
    Options o;
    std::string e;
    REQUIRE(parse({ "s.json",  "-o",
                    "a.#.exr", "-o",
                    "b.@.png", "--samples",
                    "3",       "--type",
                    "float",   "--compression",
                    "zips:4",  "--res",
                    "64x32",   "--threads",
                    "2",       "--frames",
                    "10-1x3",  "--fps",
                    "25",      "--framepadding",
                    "3",       "--tile",
                    "2/4",     "--max-memory",
                    "2G",      "--far-depth",
                    "1e6",     "--progress",
                    "lines",   "--working-space",
                    "ACEScg",  "--view",
                    "Raw",     "-v" },
                  o, e)
            == Parsed::Run);
    CHECK(e.empty());
    CHECK(o.scene_file == "s.json");
    CHECK(o.outputs == std::vector<std::string> { "a.#.exr", "b.@.png" });
    CHECK(o.samples == 3);
    CHECK(o.type == OIIO::TypeDesc::FLOAT);
    CHECK(o.compression == "zips:4");
    CHECK((o.res_w == 64 && o.res_h == 32));
    CHECK(o.threads == 2);
    CHECK(o.frames == std::vector<int> { 10, 7, 4, 1 });
    CHECK(o.fps == 25);
    CHECK(o.frame_padding == 3);
    CHECK((o.tile == 2 && o.tiles == 4));
    CHECK(o.max_memory == (uint64_t(2) << 30));
    CHECK(o.far_depth == 1e6f);
    CHECK(o.progress == ProgressMode::Lines);
    CHECK(o.color.working_space == "ACEScg");
    CHECK(o.color.working_space_from == "--working-space");
    CHECK(o.color.view == "Raw");
    CHECK(o.verbose);
    CHECK(!o.quiet);

    REQUIRE(parse({ "--default-scene", "-q", "-o", "x.exr" }, o, e)
            == Parsed::Run);
    CHECK(o.default_scene);
    CHECK(o.quiet);
    CHECK(o.far_depth == kDefaultFarDepth);
    CHECK(o.progress == ProgressMode::Auto);
    CHECK(o.frames.empty());
    // A scene from standard input, and values that start with '-'.
    REQUIRE(parse({ "-", "-o", "x.#.exr", "--frames", "-5--3" }, o, e)
            == Parsed::Run);
    CHECK(o.scene_file == "-");
    CHECK(o.frames == std::vector<int> { -5, -4, -3 });
    CHECK(parse({ "--print-default-scene" }, o, e) == Parsed::Run);
    CHECK(o.print_default_scene);
}

TEST_CASE("a bad command line names the option and what it expects", "[cli]")
{
    const std::vector<std::string> good { "--default-scene", "-o", "x.exr" };
    auto with = [&](std::vector<std::string> extra) {
        std::vector<std::string> a = good;
        a.insert(a.end(), extra.begin(), extra.end());
        return error_of(a);
    };
    CHECK(with({ "--samples", "0" })
          == "--samples: '0' is not an integer in 1..64");
    CHECK(with({ "--samples", "2.5" })
          == "--samples: '2.5' is not an integer in 1..64");
    CHECK(with({ "--threads", "0" })
          == "--threads: '0' is not an integer in 1..1024");
    CHECK(with({ "--res", "64" })
          == "--res: '64' is not of the form WxH; expected WxH with W and H "
             "integers from 1 to 65536");
    // The sides' range is the key table's camera.resolution.
    CHECK(with({ "--res", "65537x1" })
          == "--res: '65537x1' is out of range; expected WxH with W and H "
             "integers from 1 to 65536");
    CHECK(with({ "--res", "65536x1" }) == "(none)");
    CHECK(with({ "--type", "double" })
          == "--type: 'double'; expected half or float");
    CHECK(with({ "--far-depth", "0" })
          == "--far-depth: '0' is not a number in (0, 3.4e38]");
    CHECK(with({ "--far-depth", "inf" })
          == "--far-depth: 'inf' is not a number in (0, 3.4e38]");
    CHECK(with({ "--progress", "dots" })
          == "--progress: 'dots'; expected bar, lines or none");
    CHECK(with({ "--max-memory", "12X" })
          == "--max-memory: '12X' is not a size; expected a whole number of "
             "bytes >= 1, optionally with K, M, G or T");
    CHECK(with({ "--tile", "5/4" })
          == "--tile: '5/4'; expected I/N with N in 1..65536 and I in 1..N "
             "(tile I of N)");
    CHECK(with({ "--fps", "0" }) == "--fps: '0' is not a number > 0");
    CHECK(with({ "--bogus" }) == "unknown option '--bogus'");
    CHECK(with({ "--samples" }) == "--samples needs a value");
    CHECK(with({ "--frames", "1", "--time", "2" })
          == "give --frames or --time, not both");
    CHECK(with({ "--region", "0,0,4,4", "--tile", "1/2" })
          == "give --region or --tile, not both");
    CHECK(with({ "--frames", "1-3" })
          == "-o x.exr: with several --frames every output needs a "
             "frame-number wildcard (# for 4 digits, @ for one, or %04d)");
    // An output no writer takes, however the scene reads.
    CHECK(with({ "-o", "out.exrr" })
          == "-o out.exrr: unsupported output type '.exrr'; expected .exr "
             "(scene-linear) or .png, .jpg, .tif (display-referred)");
    CHECK(with({ "-o", "out/" })
          == "-o out/: unsupported output type ''; expected .exr "
             "(scene-linear) or .png, .jpg, .tif (display-referred)");
    CHECK(with({ "-o", "out/.exr" }) == "-o out/.exr: the file name is empty");
    CHECK(with({ "-o", "x.exr" }) == "-o x.exr: given twice");
    CHECK(error_of({ "-o", "x.exr" })
          == "no scene: give a scene file or --default-scene");
    CHECK(error_of({ "--default-scene" }) == "no output: give -o FILE");
    CHECK(error_of({ "a.json", "b.json", "-o", "x.exr" })
          == "one scene file only (got 'a.json' and 'b.json')");
    CHECK(error_of({ "a.json", "--default-scene", "-o", "x.exr" })
          == "give a scene file or --default-scene, not both");

    Options o;
    std::string e;
    REQUIRE(parse({ "--default-scene", "-o", "f.####.exr", "--frames", "1-2" },
                  o, e)
            == Parsed::Run);
    REQUIRE(o.warnings.size() == 1);
    CHECK(o.warnings[0].rfind("-o f.####.exr: '####' is 16 digits", 0) == 0);
}

TEST_CASE("ArgParse's refusals read in the tools' words", "[cli]")
{
    // ArgParse's own messages, from a real parse, as every tool prints them.
    auto refusal = [](std::vector<const char*> argv) {
        OIIO::ArgParse ap;
        ap.arg("--res %s:WxH");
        ap.exit_on_error(false);
        argv.insert(argv.begin(), "tool");
        REQUIRE(ap.parse_args(int(argv.size()), argv.data()) < 0);
        return argparse_error(ap.geterror());
    };
    CHECK(refusal({ "--bogus" }) == "unknown option '--bogus'");
    CHECK(refusal({ "--res" }) == "--res needs a value");
    const std::string near = refusal({ "--rse", "4x4" });
    CHECK(near.rfind("unknown option '--rse'", 0) == 0);
    // Anything else is kept as ArgParse says it.
    CHECK(argparse_error("something else") == "something else");
}

TEST_CASE("progress: notes carry the label and the seconds, clear a bar",
          "[cli]")
{
    auto written = [](ProgressMode mode, bool bar_first) {
        char* buf    = nullptr;
        size_t size  = 0;
        std::FILE* f = open_memstream(&buf, &size);
        {
            Progress p(f, mode, "gardner-aa: ");
            if (bar_first)
                p.update(1, 2, 1.0);
            p.note("baking 512x512", 12.3);
        }
        std::fclose(f);
        std::string out(buf, size);
        free(buf);
        return out;
    };
    CHECK(written(ProgressMode::Lines, false)
          == "gardner-aa: [  12.3s] baking 512x512\n");
    CHECK(written(ProgressMode::None, false).empty());
    // The bar is cleared (70 blanks between carriage returns) first.
    const std::string bar   = written(ProgressMode::Bar, true);
    const std::string clear = "\r" + std::string(70, ' ') + "\r";
    const size_t at         = bar.find(clear);
    REQUIRE(at != std::string::npos);
    CHECK(bar.substr(at + clear.size())
          == "gardner-aa: [  12.3s] baking 512x512\n");
}

TEST_CASE("progress: a bar on a terminal, lines in a log with -v", "[cli]")
{
    using M = ProgressMode;
    CHECK(resolve_progress_mode(M::Auto, false, false, true) == M::Bar);
    CHECK(resolve_progress_mode(M::Auto, false, true, false) == M::Lines);
    CHECK(resolve_progress_mode(M::Auto, false, false, false) == M::None);
    CHECK(resolve_progress_mode(M::Auto, true, true, true) == M::None);
    CHECK(resolve_progress_mode(M::Lines, true, false, true) == M::Lines);
    CHECK(resolve_progress_mode(M::Bar, false, false, false) == M::Bar);
    CHECK(resolve_progress_mode(M::None, false, true, true) == M::None);

    // 720 rows in updates every 50 rows, 0.1 s per 10 rows: a line at
    // each tenth passed (not at each update), the time left from the
    // rate so far, the last line at 100 %.
    std::vector<std::pair<int, double>> updates;
    for (int done = 0; done < 720; done += 50)
        updates.push_back({ done, done * 0.01 });
    updates.push_back({ 720, 7.2 });
    const std::string out = lines_of(updates, 720);
    CHECK(out.find('\r') == std::string::npos);
    std::vector<std::string> lines;
    for (size_t s = 0, n; (n = out.find('\n', s)) != std::string::npos;
         s        = n + 1)
        lines.push_back(out.substr(s, n - s));
    REQUIRE(lines.size() == 10);
    // 100 rows (1.0 s): the first update past 72 rows.
    CHECK(lines[0]
          == "gardner-composite: frame 3:  10%, 1.0 s, about 6.2 s left");
    CHECK(lines[4]
          == "gardner-composite: frame 3:  50%, 4.0 s, about 3.2 s left");
    CHECK(lines[9] == "gardner-composite: frame 3: 100%, 7.2 s");
    const std::regex form(
        R"(gardner-composite: frame 3: ( [1-9]0%, \d+\.\d s, about \d+\.\d s left|100%, \d+\.\d s))");
    for (const std::string& l : lines)
        CHECK(std::regex_match(l, form));
    // Updates that pass several tenths at once (a fast frame, reported at
    // most ten times a second): still a line for each tenth, each once.
    CHECK(lines_of({ { 0, 0.0 },
                     { 180, 0.1 },
                     { 200, 0.1 },
                     { 540, 0.3 },
                     { 720, 0.4 },
                     { 720, 0.4 } },
                   720)
          == "gardner-composite: frame 3:  10%, 0.1 s, about 0.3 s left\n"
             "gardner-composite: frame 3:  20%, 0.1 s, about 0.3 s left\n"
             "gardner-composite: frame 3:  30%, 0.3 s, about 0.1 s left\n"
             "gardner-composite: frame 3:  40%, 0.3 s, about 0.1 s left\n"
             "gardner-composite: frame 3:  50%, 0.3 s, about 0.1 s left\n"
             "gardner-composite: frame 3:  60%, 0.3 s, about 0.1 s left\n"
             "gardner-composite: frame 3:  70%, 0.3 s, about 0.1 s left\n"
             "gardner-composite: frame 3:  80%, 0.4 s, about 0.0 s left\n"
             "gardner-composite: frame 3:  90%, 0.4 s, about 0.0 s left\n"
             "gardner-composite: frame 3: 100%, 0.4 s\n");
}

TEST_CASE("the EXR's Z is finite where nothing is hit", "[cli]")
{
    char name[] = "/tmp/gardner_far_XXXXXX.exr";
    int fd      = mkstemps(name, 4);
    REQUIRE(fd >= 0);
    close(fd);
    for (float far : { kDefaultFarDepth, 123.5f }) {
        ExrImage img({ 0, 2, 0, 1 }, 2, 1, { "R", "G", "B", "A", "Z" }, true,
                     far);
        const float row[10] = { 0.5f, 0.5f, 0.5f, 1, 42.25f,
                                0,    0,    0,    0, HUGE_VALF };
        img.store_row(0, row);
        ExrHeaderExtras extras;
        REQUIRE(img.write(name, "zip", {}, extras).ok());
        auto in = OIIO::ImageInput::open(name);
        REQUIRE(in);
        float z[2];
        REQUIRE(in->read_image(0, 0, 4, 5, OIIO::TypeFloat, z));
        CHECK(z[0] == 42.25f);
        CHECK(z[1] == far);
    }
    std::remove(name);
}

TEST_CASE("chromaticities come from the config for every working space",
          "[cli]")
{
    // The published primaries and whites: Rec.709 / D65 (ITU-R BT.709),
    // AP1 and AP0 with the ACES white (SMPTE ST 2065-1, S-2014-004).
    struct Case {
        const char* space;
        float xy[8];
    };
    const Case cases[] = {
        { "Linear Rec.709 (sRGB)",
          { 0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f } },
        { "ACEScg",
          { 0.713f, 0.293f, 0.165f, 0.830f, 0.128f, 0.044f, 0.32168f,
            0.33767f } },
        { "ACES2065-1",
          { 0.7347f, 0.2653f, 0.0f, 1.0f, 0.0001f, -0.077f, 0.32168f,
            0.33767f } },
    };
    for (const Case& c : cases) {
        ColorSettings s;
        s.working_space   = c.space;
        s.display_outputs = false;
        auto color        = ColorPipeline::Create(s);
        REQUIRE(color);
        REQUIRE(*color);
        float xy[8];
        REQUIRE((*color)->chromaticities(xy));
        for (int k = 0; k < 8; ++k) {
            INFO(c.space << " [" << k << "]");
            CHECK(std::fabs(xy[k] - c.xy[k]) < 2e-6);
        }
    }
}
