// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Progress for the tools: a bar redrawn in place on a terminal, or plain
/// lines with the time remaining for a render farm's log (no carriage
/// returns), and time-stamped notes between them.
///
///     Progress progress(stderr,
///                       resolve_progress_mode(mode, quiet, verbose,
///                                             isatty(fileno(stderr))),
///                       "gardner-composite: frame 12: ");
///     for (int k = 0; k < n; ++k) { ...; progress.update(k + 1, n); }
///     progress.finish();
///
/// Not thread-safe: call it from one thread.

#include <chrono>
#include <cstdio>
#include <string>

namespace gardner::tools {

/// How progress is shown (gardner-composite's `--progress`).
enum class ProgressMode {
    Auto,   ///< Bar on a terminal; Lines off a terminal with -v; else None
    Bar,    ///< a bar redrawn in place
    Lines,  ///< a line each 10 percent
    None,   ///< nothing
};

/// The mode `requested` stands for: Auto becomes Bar when stderr is a
/// terminal (and not `quiet`), Lines when it is not and `verbose` asks for
/// a report, else None; `quiet` makes Auto None.  An explicit mode is kept.
ProgressMode
resolve_progress_mode(ProgressMode requested, bool quiet, bool verbose,
                      bool terminal);

class Progress {
public:
    /// Report on `stream` in `mode` (Auto counts as None: resolve it
    /// first).  Lines and notes start with `label` ("gardner-composite:
    /// frame 12: "); the clock starts now.
    Progress(std::FILE* stream, ProgressMode mode, std::string label = {});

    /// False in mode None: nothing is ever printed.
    bool active() const { return m_mode != ProgressMode::None; }
    /// `done` of `total` units finished.  Lines: a line for each whole
    /// tenth passed, each once, even when one update passes several
    /// ("label 30%, 2.1 s, about 4.9 s left", the last "label100%,
    /// 7.0 s"); Bar: the bar redrawn.
    void update(int done, int total);
    /// Likewise, `elapsed` seconds after the start (for the tests).
    void update(int done, int total, double elapsed);
    /// A line "label[  12.3s] what" with the seconds since the start,
    /// clearing a bar first; nothing in mode None.
    void note(const std::string& what);
    /// Likewise, `elapsed` seconds after the start (for the tests).
    void note(const std::string& what, double elapsed);
    /// Clear the bar (a line mode has nothing to clear).
    void finish();

private:
    double elapsed() const;

    std::FILE* m_stream;
    ProgressMode m_mode;
    std::string m_label;
    bool m_drawn   = false;  ///< Bar: a bar is on the line
    int m_reported = 0;      ///< Lines: the tenths already reported
    std::chrono::steady_clock::time_point m_start;
};

}  // namespace gardner::tools
