// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Progress with the time remaining: a bar redrawn in place on a terminal,
/// or plain lines for a render farm's log (no carriage returns).

#include <chrono>
#include <cstdio>
#include <string>

namespace gardner::composite {

/// `--progress`: how progress is shown.
enum class ProgressMode {
    Auto,  ///< Bar on a terminal; Lines off a terminal with -v; else None
    Bar,   ///< a bar redrawn in place
    Lines, ///< a line each 10 percent
    None,
};

/// The mode `requested` stands for: Auto becomes Bar when stderr is a
/// terminal (and not `quiet`), Lines when it is not and `verbose` asks for
/// a report, else None; `quiet` makes Auto None.  An explicit mode is kept.
ProgressMode resolve_progress_mode(ProgressMode requested, bool quiet,
                                   bool verbose, bool terminal);

class Progress {
public:
    /// Report on `stream` in `mode` (Bar, Lines or None, not Auto).  Lines
    /// start with `label` ("gardner-composite: frame 12: ").
    Progress(std::FILE* stream, ProgressMode mode, std::string label = {});

    bool active() const { return m_mode != ProgressMode::None; }
    /// `done` of `total` units finished.
    void update(int done, int total);
    /// Likewise, `elapsed` seconds after the start (for the tests).
    void update(int done, int total, double elapsed);
    /// Clear the bar (a line mode has nothing to clear).
    void finish();

private:
    std::FILE* m_stream;
    ProgressMode m_mode;
    std::string m_label;
    bool m_drawn   = false;
    int m_reported = 0; ///< Lines: the tenths already reported
    std::chrono::steady_clock::time_point m_start;
};

} // namespace gardner::composite
