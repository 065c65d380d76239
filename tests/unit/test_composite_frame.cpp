// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// gardner-composite's frames and runs (frame.h, run.h): each check that can
// fail does so before any pixel is rendered or file touched, with the
// message and exit status main() prints, and a frame that succeeds leaves
// exactly its outputs.

#include "frame.h"
#include "gardner/scene/json_reader.h"
#include "gardner/scene/scene.h"
#include "run.h"

#include <OpenImageIO/sysutil.h>

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

using namespace gardner::scene;
using namespace gardner::composite;
using gardner::Status;
namespace fs = std::filesystem;

namespace {

/// A folder of its own under $TMPDIR, removed with what it holds.
struct TempDir {
    std::string path;
    TempDir()
    {
        const char* tmp = std::getenv("TMPDIR");
        std::string t   = std::string(tmp && *tmp ? tmp : "/tmp")
                        + "/gardner-frame-test.XXXXXX";
        std::vector<char> buf(t.begin(), t.end());
        buf.push_back('\0');
        REQUIRE(mkdtemp(buf.data()));
        path = buf.data();
    }
    ~TempDir() { fs::remove_all(path); }
    /// The names of the files in the folder.
    std::set<std::string> files() const
    {
        std::set<std::string> names;
        for (const auto& e : fs::directory_iterator(path))
            names.insert(e.path().filename().string());
        return names;
    }
};

/// The built-in default scene at W×H, quiet, to `outputs`.
Options
default_scene(int W, int H, std::vector<std::string> outputs)
{
    Options o;
    o.default_scene = true;
    o.res_w         = W;
    o.res_h         = H;
    o.outputs       = std::move(outputs);
    o.quiet         = true;
    o.progress      = ProgressMode::None;
    return o;
}

const SceneDocument&
default_document()
{
    static const SceneDocument document = [] {
        SceneDocument d;
        d.parse(default_scene_text()).message();
        return d;
    }();
    return document;
}

/// plan_frame() of `o` for one frame at time 0.
Status
plan(const Options& o, FramePlan& p)
{
    return plan_frame(o, default_document(), "", { 0.0, -1, o.outputs }, p);
}

const char* const kMemoryAdvice
    = "; lower the resolution or raise the limit with --max-memory";

}  // namespace

TEST_CASE("the memory estimate counts each large buffer once", "[frame]")
{
    TempDir dir;
    FramePlan p;
    Options o = default_scene(1000, 500, { dir.path + "/a.exr" });
    REQUIRE(plan(o, p).ok());
    REQUIRE(p.scene.layers.size() == 3);
    // half RGBA of the composite and of each of 3 layers, float Z.
    const uint64_t pixels = 1000 * 500;
    CHECK(p.need == pixels * ((4 + 4 * 3) * 2 + 4));
    CHECK(estimate_memory(p.scene, p.region, p.files, false)
          == pixels * ((4 + 4 * 3) * 4 + 4));
    // A display output adds float RGBA and the writer's copy.
    o.outputs.push_back(dir.path + "/a.png");
    REQUIRE(plan(o, p).ok());
    CHECK(p.need == pixels * ((4 + 4 * 3) * 2 + 4) + pixels * 4 * (4 + 4));
    // A region counts only its own pixels.
    o.outputs.pop_back();
    o.region_text = "0,0,100,50";
    REQUIRE(plan(o, p).ok());
    CHECK(p.need == 100 * 50 * ((4 + 4 * 3) * 2 + 4));
    CHECK(dir.files().empty());
}

TEST_CASE("a frame larger than --max-memory is refused before any file is "
          "touched",
          "[frame]")
{
    TempDir dir;
    FramePlan p;
    Options o    = default_scene(1000, 1000, { dir.path + "/a.exr" });
    o.max_memory = uint64_t(1) << 20;
    Status e     = plan(o, p);
    // 10⁶ pixels × 36 bytes = 34.33 MiB.
    CHECK(e.exit_status() == 1);
    CHECK(e.message()
          == std::string("default scene: the render needs about 34.3 MiB "
                         "(1000x1000, 3 layer(s)), more than the limit of "
                         "1.0 MiB")
                 + kMemoryAdvice);
    CHECK(dir.files().empty());
    // render_frame() stops at the same check, with the same error.
    Status r = render_frame(o, default_document(), "", { 0.0, -1, o.outputs });
    CHECK(r.exit_status() == 1);
    CHECK(r.message() == e.message());
    CHECK(dir.files().empty());
}

TEST_CASE("without --max-memory the limit is half of the physical memory",
          "[frame]")
{
    TempDir dir;
    FramePlan p;
    Options o = default_scene(65536, 65536, { dir.path + "/a.exr" });
    CHECK(default_memory_limit() == OIIO::Sysutil::physical_memory() / 2);
    // 2³² pixels × 36 bytes = 144 GiB.
    const uint64_t need = (uint64_t(1) << 32) * 36;
    if (default_memory_limit() >= need) {
        WARN("this machine has the memory for a 65536x65536 frame");
        return;
    }
    Status e = plan(o, p);
    CHECK(e.exit_status() == 1);
    const std::string head
        = "default scene: the render needs about 144.0 GiB (65536x65536, 3 "
          "layer(s)), more than the limit of ";
    const std::string tail = std::string(" (half of the physical memory)")
                             + kMemoryAdvice;
    CHECK(e.message().rfind(head, 0) == 0);
    REQUIRE(e.message().size() > tail.size());
    CHECK(e.message().substr(e.message().size() - tail.size()) == tail);
}

TEST_CASE("an output that cannot be written is refused before the render",
          "[frame]")
{
    TempDir dir;
    FramePlan p;
    const std::string missing = dir.path + "/nowhere/a.exr";
    Status e                  = plan(default_scene(32, 18, { missing }), p);
    CHECK(e.exit_status() == 1);
    CHECK(e.message()
          == "-o " + missing + ": the folder '" + dir.path
                 + "/nowhere' does not exist");

    // Two names for one file (the command line refuses the same name
    // twice; these differ only in the wildcard) are a usage error.
    const std::string twice = dir.path + "/a.exr";
    e                       = plan(default_scene(32, 18, { twice, twice }), p);
    CHECK(e.exit_status() == 2);
    CHECK(e.message() == "-o " + twice + ": given twice");
    CHECK(dir.files().empty());
}

TEST_CASE("a part of a frame is written only as OpenEXR", "[frame]")
{
    TempDir dir;
    FramePlan p;
    const std::string png = dir.path + "/a.png";
    Options o             = default_scene(32, 18, { dir.path + "/a.exr", png });
    o.region_text         = "0,0,16,9";
    Status e              = plan(o, p);
    CHECK(e.exit_status() == 2);
    CHECK(e.message()
          == "-o " + png
                 + ": a part of a frame (--region, --tile) is written only "
                   "as OpenEXR, whose data window keeps its place in the "
                   "frame; make the display image from the assembled frame");
}

TEST_CASE("a bad --region or --tile is a usage error", "[frame]")
{
    Options o = default_scene(32, 18, {});
    PixelRect r;
    o.region_text = "0,0,40,9";
    Status e      = frame_region(o, 32, 18, r);
    CHECK(e.exit_status() == 2);
    CHECK(e.message()
          == "--region: '0,0,40,9'; expected X0,Y0,X1,Y1, whole pixels with "
             "0 <= X0 < X1 <= 32 and 0 <= Y0 < Y1 <= 18 (the frame is "
             "32x18)");
    o.region_text = "";
    o.tile        = 3;
    o.tiles       = 64;
    e             = frame_region(o, 4, 4, r);
    CHECK(e.exit_status() == 2);
    CHECK(e.message().rfind("--tile 3/64: the ", 0) == 0);
    o.tile  = 2;
    o.tiles = 4;
    CHECK(frame_region(o, 32, 18, r).ok());
    CHECK(r.x0 == 16);
    CHECK(r.x1 == 32);
    CHECK(r.y0 == 0);
    CHECK(r.y1 == 9);
}

TEST_CASE("a camera that sees nothing names the scene", "[frame]")
{
    TempDir dir;
    Options o       = default_scene(32, 18, { dir.path + "/a.exr" });
    o.default_scene = false;
    o.scene_file    = "down.json";
    o.res_w = o.res_h = 0;
    SceneDocument down;
    REQUIRE(down.parse(R"({
        "camera": {"position": [0, 0, 0], "heading": 0, "pitch": -60,
                   "vfov": 30, "resolution": [32, 18]},
        "layers": [{"name": "sky", "type": "plane", "altitude": 12}]})")
                .message()
            == "");
    Status e = render_frame(o, down, "", { 0.0, -1, o.outputs });
    CHECK(e.exit_status() == 1);
    CHECK(e.message()
          == "down.json: camera: sees nothing: every plane layer is out of "
             "view and every ellipsoid is outside the frame, behind the "
             "camera or around it");
    CHECK(dir.files().empty());
}

TEST_CASE("a frame leaves exactly its outputs", "[frame]")
{
    TempDir dir;
    Options o = default_scene(32, 18,
                              { dir.path + "/a.exr", dir.path + "/a.png" });
    Status e  = render_frame(o, default_document(), "", { 0.0, -1, o.outputs });
    INFO(e.message());
    CHECK(e.ok());
    CHECK(dir.files() == std::set<std::string> { "a.exr", "a.png" });
}

TEST_CASE("a sequence checks every frame's outputs before the first render",
          "[frame]")
{
    TempDir dir;
    // The folder holds the frame number: frame 2's does not exist.
    fs::create_directory(dir.path + "/f1");
    Options o = default_scene(32, 18, { dir.path + "/f@/a.exr" });
    o.frames  = { 1, 2 };
    Status e  = run(o);
    CHECK(e.exit_status() == 1);
    CHECK(e.message()
          == "-o " + dir.path + "/f2/a.exr: the folder '" + dir.path
                 + "/f2' does not exist");
    CHECK(fs::is_empty(dir.path + "/f1"));

    fs::create_directory(dir.path + "/f2");
    e = run(o);
    INFO(e.message());
    CHECK(e.ok());
    CHECK(fs::exists(dir.path + "/f1/a.exr"));
    CHECK(fs::exists(dir.path + "/f2/a.exr"));
}
