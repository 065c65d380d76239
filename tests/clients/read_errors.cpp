// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// The plug-in's read errors, asked for directly through ImageInput's
/// native read calls (public virtual methods that OpenImageIO's own
/// wrappers guard, so only a client calling them reaches these messages):
/// each bad request fails, with the message of the error catalogue, and
/// leaves the reader usable.
///
///   gardner_read_errors   (OIIO_LIBRARY_PATH must reach the plug-in)

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <string>
#include <vector>

using namespace OIIO;

namespace {

int g_passed = 0, g_failed = 0;

void
check(bool ok, const std::string& what)
{
    std::printf("%s: %s\n", ok ? "PASS" : "FAIL", what.c_str());
    (ok ? g_passed : g_failed)++;
}

bool
has(const std::string& text, const std::string& part)
{
    return text.find(part) != std::string::npos;
}

}  // namespace



int
main()
{
    std::vector<float> buf(64 * 64 * 2);

    auto flat = ImageInput::open("gardner:res=64x32");
    check(bool(flat), "a scanline image opens");
    if (flat) {
        bool ok         = flat->read_native_tile(0, 0, 0, 0, 0, buf.data());
        std::string err = flat->geterror();
        check(!ok && has(err, "the image is not tiled (name it with tile=WxH)"),
              "read_native_tile on a scanline image: '" + err + "'");
        ok  = flat->read_native_scanlines(0, 0, 30, 40, 0, buf.data());
        err = flat->geterror();
        check(!ok && has(err, "is outside MIP level 0 (64x32, 2 channels)"),
              "scanlines past the last row: '" + err + "'");
        check(!flat->seek_subimage(0, 1),
              "seek_subimage to level 1 of an image without mip=1 fails");
        check(flat->read_native_scanlines(0, 0, 0, 4, 0, buf.data()),
              "the reader still reads after the errors");
    }

    auto tiled = ImageInput::open("gardner:res=64x64:tile=16x16:mip=1");
    check(bool(tiled), "a tiled MIP-mapped image opens");
    if (tiled) {
        bool ok         = tiled->read_native_tile(0, 0, 5, 0, 0, buf.data());
        std::string err = tiled->geterror();
        check(!ok
                  && has(err, "tile origin 5,0 is not a multiple of the tile "
                              "size 16x16"),
              "a misaligned tile origin: '" + err + "'");
        ok  = tiled->read_native_tile(0, 9, 0, 0, 0, buf.data());
        err = tiled->geterror();
        check(!ok
                  && has(err, "subimage 0 MIP level 9 does not exist (one "
                              "subimage, 7 levels)"),
              "a MIP level past 1x1: '" + err + "'");
        ok  = tiled->read_native_tile(1, 0, 0, 0, 0, buf.data());
        err = tiled->geterror();
        check(!ok && has(err, "subimage 1 MIP level 0 does not exist"),
              "a second subimage: '" + err + "'");
        check(tiled->read_native_tile(0, 6, 0, 0, 0, buf.data()),
              "the 1x1 level's tile reads after the errors");
    }

    std::printf("%d passed, %d failed\n", g_passed, g_failed);
    return g_failed ? 1 : 0;
}
