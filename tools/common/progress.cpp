// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "common/progress.h"

#include <algorithm>
#include <cstdint>

namespace gardner::tools {

ProgressMode
resolve_progress_mode(ProgressMode requested, bool quiet, bool verbose,
                      bool terminal)
{
    if (requested != ProgressMode::Auto)
        return requested;
    if (quiet)
        return ProgressMode::None;
    if (terminal)
        return ProgressMode::Bar;
    return verbose ? ProgressMode::Lines : ProgressMode::None;
}

Progress::Progress(std::FILE* stream, ProgressMode mode, std::string label)
    : m_stream(stream)
    , m_mode(mode == ProgressMode::Auto ? ProgressMode::None : mode)
    , m_label(std::move(label))
    , m_start(std::chrono::steady_clock::now())
{
}

double
Progress::elapsed() const
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now()
                                         - m_start)
        .count();
}

void
Progress::update(int done, int total)
{
    if (active())
        update(done, total, elapsed());
}

void
Progress::update(int done, int total, double elapsed)
{
    if (!active() || total <= 0)
        return;
    const double f = double(done) / total;
    if (m_mode == ProgressMode::Lines) {
        // A line for each whole tenth passed, each once, whatever the
        // update rate: the renderer reports at most ten times a second, so
        // one update of a fast frame can pass several tenths.
        const int tenths = std::min(int(int64_t(done) * 10 / total), 10);
        if (tenths <= m_reported)
            return;
        for (int t = m_reported + 1; t <= tenths; ++t)
            if (t < 10)
                std::fprintf(m_stream, "%s%3d%%, %.1f s, about %.1f s left\n",
                             m_label.c_str(), t * 10, elapsed,
                             elapsed * (1 - f) / f);
            else
                std::fprintf(m_stream, "%s100%%, %.1f s\n", m_label.c_str(),
                             elapsed);
        m_reported = tenths;
        std::fflush(m_stream);
        return;
    }
    constexpr int kWidth = 40;
    char bar[kWidth + 1];
    int filled = int(f * kWidth);
    for (int k = 0; k < kWidth; ++k)
        bar[k] = k < filled ? '#' : '.';
    bar[kWidth] = 0;
    if (done > 0 && done < total)
        std::fprintf(m_stream, "\r[%s] %3d%%  %.1f s left ", bar, int(f * 100),
                     elapsed * (1 - f) / f);
    else
        std::fprintf(m_stream, "\r[%s] %3d%%              ", bar, int(f * 100));
    std::fflush(m_stream);
    m_drawn = true;
}

void
Progress::note(const std::string& what)
{
    if (active())
        note(what, elapsed());
}

void
Progress::note(const std::string& what, double elapsed)
{
    if (!active())
        return;
    finish();
    std::fprintf(m_stream, "%s[%6.1fs] %s\n", m_label.c_str(), elapsed,
                 what.c_str());
    std::fflush(m_stream);
}

void
Progress::finish()
{
    if (m_mode == ProgressMode::Bar && m_drawn) {
        std::fprintf(m_stream, "\r%70s\r", "");
        std::fflush(m_stream);
    }
    m_drawn = false;
}

}  // namespace gardner::tools
