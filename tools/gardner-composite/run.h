// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// A whole run of gardner-composite: the scene file read and parsed once,
/// then one frame, or a sequence whose outputs and keyframed scene are
/// checked wherever they can fail before the first frame is rendered.

#include "command_line.h"
#include "frame.h"

namespace gardner::composite {

/// Render what `options` ask for; the error has the exit status it calls
/// for (frame.h), and nothing is printed but progress and the -v summary.
Status
run(const Options& options);

}  // namespace gardner::composite
