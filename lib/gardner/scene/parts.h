// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Parts of a frame for render farms: `--tile I/N` and `--region`.  A
/// pixel's value depends only on its column and row (render.h), so parts
/// rendered apart and pasted together equal the whole frame bit for bit.

#include "gardner/scene/render.h"

#include <string>

namespace gardner::scene {

/// The grid of `--tile I/N`: rows × cols = N with rows the largest divisor
/// of N not above √N (4: 2×2, 6: 2×3, 8: 2×4, a prime: 1×N).
void
tile_grid(int tiles, int& rows, int& cols);

/// Tile `tile` (1..tiles, row by row from the top left) of a `width` ×
/// `height` frame: columns from floor(W·c/cols) to floor(W·(c+1)/cols),
/// rows likewise; or the reason the tile is empty (more tiles than pixels
/// along a side).
Status
tile_rect(int tile, int tiles, int width, int height, PixelRect& out);

/// `--region X0,Y0,X1,Y1`: whole pixels with 0 <= X0 < X1 <= width and
/// 0 <= Y0 < Y1 <= height; or what is expected.
Status
parse_region(const std::string& text, int width, int height, PixelRect& out);

}  // namespace gardner::scene
