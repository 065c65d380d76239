// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// No partial outputs: every file and folder gardner-aa creates before its
/// outputs are complete is registered here, and removed if the program
/// ends early, from fatal() or on SIGINT, SIGTERM or SIGHUP.

#include <string>

namespace gardner::aa {

/// Remove `path` (a file, or an empty folder) if the program ends early.
/// The first call installs the signal handlers.
void
cleanup_register(const std::string& path);

/// Remove every registered path now, most recent first; only unlink() and
/// rmdir(), so a signal handler may call it.
void
cleanup_now();

}  // namespace gardner::aa
