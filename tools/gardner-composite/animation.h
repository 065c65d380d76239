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
void resolve_keyframes(Json& root, double time);

/// The earliest and latest key time of all keyframed values of `root`
/// (comments aside); false when it has none.
bool keyframe_time_span(const Json& root, double& first, double& last);

/// The frames whose scenes a sequence checks before it renders any: every
/// frame within the keys' time span (where keyframed values change), and
/// the first and last frame before and after it, where the scene differs
/// only in its time (texture time, wind drift: largest at the ends).  The
/// other frames are checked as they are rendered.  Sorted, each once.
std::vector<int> frames_to_check(const Json& root,
                                 const std::vector<int>& frames, double fps);

/// The frames of oiiotool's `--frames` syntax: comma-separated `N`, `A-B`
/// and `A-BxS` (every S-th frame from A to B), frames >= 0.  Returns an
/// empty string or the reason.
std::string parse_frames(const std::string& text, std::vector<int>& frames);

/// Whether `name` holds a frame-number wildcard: `#`, `@` or printf's
/// `%d` / `%0Nd` (OpenImageIO's Filesystem::parse_pattern, as oiiotool).
bool has_frame_pattern(const std::string& name);

/// `name` with its wildcard replaced by `frame`, by OpenImageIO's own
/// Filesystem::parse_pattern and enumerate_file_sequence, exactly as
/// oiiotool does it: a run of N `#` is the frame number with 4·N digits
/// (`#` is 0007, `####` sixteen digits), N `@` N digits, `%0Nd` N digits
/// and `%d` as many as it takes; `padding` > 0 (--framepadding) sets the
/// digits of a `#` or `@` run.  A name without a wildcard is returned as
/// it is.
std::string frame_file_name(const std::string& name, int frame,
                            int padding = 0);

} // namespace gardner::composite
