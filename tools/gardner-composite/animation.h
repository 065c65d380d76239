// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Sequences: frame ranges and frame-numbered file names as oiiotool spells
/// them, and scene values that depend on the frame time.
///
/// A frame's time is `frame / fps` seconds.  Any number, or array of
/// numbers, of a scene file may instead be a keyframed value,
///
///     "heading": { "keyframes": [[0, 10], [10, 40]], "interpolation": "smooth" }
///
/// pairs of [time in seconds, value] with increasing times, interpolated
/// `linear` (the default), `smooth` (smoothstep ease between keys) or
/// `step`, and held before the first key and after the last.
/// resolve_keyframes() replaces each such object by its value at one time,
/// before the scene is read, so every reader of the scene sees plain
/// values and checks them as it always does.

#include "json_reader.h"

#include <string>
#include <vector>

namespace gardner::composite {

/// Replace every keyframed value in `root` by its value at `time`.  Throws
/// SceneError naming the JSON path of a malformed one.
void
resolve_keyframes(Json& root, double time);

/// The earliest and latest key time of all keyframed values of `root`
/// (comments aside); false when it has none.
bool
keyframe_time_span(const Json& root, double& first, double& last);

/// The frames whose scenes a sequence checks before it renders any: every
/// frame within the keys' time span (where keyframed values change), and
/// the first and last frame before and after it, where the scene differs
/// only in its time (texture time, wind drift: largest at the ends).  The
/// other frames are checked as they are rendered.  Sorted, each once.
std::vector<int>
frames_to_check(const Json& root, const std::vector<int>& frames, double fps);

/// The frames of oiiotool's `--frames` syntax, in its order, by OpenImageIO's
/// own Filesystem::enumerate_sequence: comma-separated `N`, `A-B` (A to B,
/// descending when B < A), `A-BxS` (every S-th frame from A towards B; a
/// negative S counts from B towards A) and `A-ByS` (the frames of A-B that
/// A-BxS leaves out); frames may be negative (`-5--1`), |frame| <=
/// 99999999, at most a million in all.  Returns an empty string or the
/// reason.
std::string
parse_frames(const std::string& text, std::vector<int>& frames);

/// A warning for an output name whose `#` run is longer than one when no
/// --framepadding is given (`####` is 16 digits in oiiotool's convention,
/// which frame_file_name() follows, but 4 in Nuke's), else empty.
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

}  // namespace gardner::composite
