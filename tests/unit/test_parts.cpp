// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// Parts of a frame (lib/gardner/scene/parts.h): the --tile grid
// covers every pixel of the frame exactly once, as square as N allows, and
// --region is read with the frame's bounds in its message.

#include "gardner/scene/parts.h"

#include <catch2/catch.hpp>

#include <vector>

using namespace gardner::scene;

TEST_CASE("parts: the tile grid is as square as N allows", "[parts]")
{
    const int want[][3] = { { 1, 1, 1 }, { 2, 1, 2 },  { 4, 2, 2 },
                            { 5, 1, 5 }, { 6, 2, 3 },  { 8, 2, 4 },
                            { 9, 3, 3 }, { 12, 3, 4 }, { 16, 4, 4 } };
    for (const auto& w : want) {
        int rows, cols;
        tile_grid(w[0], rows, cols);
        CAPTURE(w[0]);
        CHECK(rows == w[1]);
        CHECK(cols == w[2]);
    }
}

TEST_CASE("parts: the tiles cover the frame once", "[parts]")
{
    for (int W : { 1, 7, 101 })
        for (int H : { 1, 5, 57 })
            for (int N = 1; N <= 24; ++N) {
                std::vector<int> count(size_t(W) * H, 0);
                bool any_empty = false;
                for (int i = 1; i <= N; ++i) {
                    PixelRect r;
                    if (!tile_rect(i, N, W, H, r).message().empty()) {
                        any_empty = true;
                        continue;
                    }
                    for (int y = r.y0; y < r.y1; ++y)
                        for (int x = r.x0; x < r.x1; ++x)
                            ++count[size_t(y) * W + x];
                }
                int rows, cols;
                tile_grid(N, rows, cols);
                CAPTURE(W, H, N);
                // A tile is empty only when the grid has more columns than
                // pixels across (or rows than down).
                CHECK(any_empty == (cols > W || rows > H));
                bool once = true;
                for (int c : count)
                    once = once && c == 1;
                CHECK(once);
            }
    PixelRect r;
    CHECK(tile_rect(2, 4, 101, 57, r).message().empty());
    CHECK((r.x0 == 50 && r.x1 == 101 && r.y0 == 0 && r.y1 == 28));
    CHECK(tile_rect(1, 3, 2, 2, r).message()
          == "the 1x3 grid of a 2x2 frame leaves this tile empty; use fewer "
             "tiles");
}

TEST_CASE("parts: --region is whole pixels inside the frame", "[parts]")
{
    PixelRect r;
    REQUIRE(parse_region("10,5,60,40", 101, 57, r).message().empty());
    CHECK((r.x0 == 10 && r.y0 == 5 && r.x1 == 60 && r.y1 == 40));
    REQUIRE(parse_region("0,0,101,57", 101, 57, r).message().empty());
    const std::string expected
        = "expected X0,Y0,X1,Y1, whole pixels with 0 <= X0 < X1 <= 101 and "
          "0 <= Y0 < Y1 <= 57 (the frame is 101x57)";
    for (const char* bad : { "0,0,102,10", "5,5,5,9", "-1,0,4,4", "1.5,0,4,4",
                             "1,2,3", "a,b,c,d", "0,0,1e9,4" }) {
        CAPTURE(bad);
        CHECK(parse_region(bad, 101, 57, r).message() == expected);
    }
}
