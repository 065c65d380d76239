// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The project's version, set once by CMake's project(VERSION): the
/// programs' --version, the outputs' `Software` attribute and the
/// plug-in's all read it from here (version.cpp is generated from
/// version.cpp.in).

namespace gardner {

/// "MAJOR.MINOR.PATCH", e.g. "0.1.0".
const char*
version();

/// The parts of version().
int
version_major();
int
version_minor();
int
version_patch();

}  // namespace gardner
