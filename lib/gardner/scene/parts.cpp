// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/scene/parts.h"

#include "gardner/params.h"

#include <cmath>
#include <cstdint>

namespace gardner::scene {

void
tile_grid(int tiles, int& rows, int& cols)
{
    rows = 1;
    for (int r = 1; int64_t(r) * r <= tiles; ++r)
        if (tiles % r == 0)
            rows = r;
    cols = tiles / rows;
}

Status
tile_rect(int tile, int tiles, int width, int height, PixelRect& out)
{
    int rows, cols;
    tile_grid(tiles, rows, cols);
    const int r = (tile - 1) / cols, c = (tile - 1) % cols;
    auto edge = [](int size, int k, int n) {
        return int(int64_t(size) * k / n);
    };
    out = { edge(width, c, cols), edge(width, c + 1, cols),
            edge(height, r, rows), edge(height, r + 1, rows) };
    if (out.empty())
        return Status::error("the " + std::to_string(rows) + "x"
                             + std::to_string(cols) + " grid of a "
                             + std::to_string(width) + "x"
                             + std::to_string(height)
                             + " frame leaves this tile empty; use fewer "
                               "tiles");
    return {};
}

Status
parse_region(const std::string& text, int width, int height, PixelRect& out)
{
    double v[4];
    bool ok = gardner::parse_numbers(text, 4, v).ok();
    for (int k = 0; ok && k < 4; ++k)
        ok = v[k] == std::floor(v[k]) && std::fabs(v[k]) <= 65536;
    if (ok) {
        out = { int(v[0]), int(v[2]), int(v[1]), int(v[3]) };
        ok  = v[0] >= 0 && v[1] >= 0 && v[2] <= width && v[3] <= height
             && !out.empty();
    }
    if (ok)
        return {};
    return Status::error("expected X0,Y0,X1,Y1, whole pixels with 0 <= X0 < "
                         "X1 <= "
                         + std::to_string(width)
                         + " and 0 <= Y0 < Y1 <= " + std::to_string(height)
                         + " (the frame is " + std::to_string(width) + "x"
                         + std::to_string(height) + ")");
}

}  // namespace gardner::scene
