// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// A run of gardner-povray: the scene read, its ellipsoid layers written
/// as one POV-Ray 3.7 scene of scattering media.

#include "command_line.h"

#include "gardner/scene/scene.h"

#include <string>

namespace gardner::povray {


/// The POV-Ray scene of `scene`'s ellipsoid layers (those of
/// `options.only`, if any) into `pov`; `name` names the scene in its first
/// line.  Nothing is written to a file.
Status
povray_scene(const scene::Scene& scene, const std::string& name,
             const Options& options, std::string& pov);

/// Read the scene `options` name and write its POV-Ray scene to
/// `options.out`; nothing is written if anything fails.
Status
run(const Options& options);

}  // namespace gardner::povray
