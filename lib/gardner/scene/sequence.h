// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Sequences: frame ranges and frame-numbered file names as oiiotool spells
/// them.  A frame's time is `frame / fps` seconds; scene values that
/// change with it are keyframed (docs/compositor.md, SceneDocument).

#include "gardner/status.h"

#include <string>
#include <vector>

namespace gardner::scene {

/// The frames of oiiotool's `--frames` syntax, in its order, by OpenImageIO's
/// own Filesystem::enumerate_sequence: comma-separated `N`, `A-B` (A to B,
/// descending when B < A), `A-BxS` (every S-th frame from A towards B; a
/// negative S counts from B towards A) and `A-ByS` (the frames of A-B that
/// A-BxS leaves out); frames may be negative (`-5--1`), |frame| <=
/// 99999999, at most a million in all; or the reason.
Status
parse_frames(const std::string& text, std::vector<int>& frames);

/// A warning for an output name whose `#` run is longer than one when no
/// --framepadding is given (`####` is 16 digits in oiiotool's convention,
/// which frame_file_name() follows, but 4 in Nuke's), else empty (a
/// warning, not an error: the run goes on).
std::string
frame_pattern_warning(const std::string& name, int padding);

/// Whether `name` holds a frame-number wildcard: `#`, `@` or printf's
/// `%d` / `%0Nd` (OpenImageIO's Filesystem::parse_pattern, as oiiotool).
bool
has_frame_pattern(const std::string& name);

/// `name` with its wildcard replaced by `frame`, by OpenImageIO's own
/// Filesystem::parse_pattern and enumerate_file_sequence, exactly as
/// oiiotool does it: a run of N `#` is the frame number with 4·N digits
/// (`#` is 0007, `####` sixteen digits), N `@` N digits, `%0Nd` N digits
/// and `%d` as many as it takes; `padding` > 0 (--framepadding) sets the
/// digits of a `#` or `@` run.  A name without a wildcard is returned as
/// it is.
std::string
frame_file_name(const std::string& name, int frame, int padding = 0);

}  // namespace gardner::scene
