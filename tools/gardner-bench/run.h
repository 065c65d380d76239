// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// A run of gardner-bench: every case timed on the same pixel grid and its
/// row printed, then the scene reader on scenes of two sizes.

#include "command_line.h"

#include <cstdio>

namespace gardner::bench {


/// Time every case `options` asks for and print the table to `out`.  A
/// --scene that cannot be read or rendered is a usage error, found before
/// anything is timed.
Status
run(const Options& options, std::FILE* out);

/// The text of a scene of one `ellipsoids` layer of `n` small ellipsoids
/// ahead of the camera (every tenth with a `gain` of its own), the same
/// every run: the scene_read rows' input.
std::string
ellipsoid_scene_text(int n);

}  // namespace gardner::bench
