// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner-povray: write a gardner scene's ellipsoids as a POV-Ray 3.7
/// scene, the physically based reference of docs/look.md.  Each ellipsoid
/// layer is one hollow `merge` of the ellipsoids (so overlaps hold the
/// density once) filled with homogeneous, isotropic, single-scattering
/// media of density sigma per world unit; the camera is the scene's
/// (explicit direction, right and up vectors: POV-Ray's handedness and its
/// horizontal `angle` never enter); the sun a parallel light whose light
/// the media attenuate; the background black.  Plane layers are left out.
/// The options are command_line.h's, the writing run.cpp's.

#include "command_line.h"
#include "run.h"

#include "common/program.h"

#include <string>

int
main(int argc, char** argv)
{
    using namespace gardner::povray;
    return gardner::tools::run_program<Options>("gardner-povray", argc, argv,
                                                parse_command_line,
                                                [](const Options& o) {
                                                    return run(o);
                                                });
}
