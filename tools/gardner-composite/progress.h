// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// A progress bar with the time remaining, on a terminal only.

#include <chrono>
#include <cstdio>

namespace gardner::composite {

class ProgressBar {
public:
    /// Draws on `stream` only when it is a terminal and `enabled`.
    ProgressBar(std::FILE* stream, bool enabled);

    bool active() const { return m_active; }
    /// `done` of `total` units finished.
    void update(int done, int total);
    /// Clear the bar.
    void finish();

private:
    std::FILE* m_stream;
    bool m_active;
    bool m_drawn = false;
    std::chrono::steady_clock::time_point m_start;
};

} // namespace gardner::composite
