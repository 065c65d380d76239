// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Scene values that depend on the frame time (inside the library: the
/// tools reach them through SceneDocument, scene.h).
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

#include "gardner/scene/json_reader.h"

#include <vector>

namespace gardner::scene {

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

}  // namespace gardner::scene
