// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "progress.h"

#include <unistd.h>

namespace gardner::composite {

ProgressBar::ProgressBar(std::FILE* stream, bool enabled)
    : m_stream(stream)
    , m_active(enabled && isatty(fileno(stream)))
    , m_start(std::chrono::steady_clock::now())
{
}

void
ProgressBar::update(int done, int total)
{
    if (!m_active || total <= 0)
        return;
    constexpr int kWidth = 40;
    double f             = double(done) / total;
    double elapsed       = std::chrono::duration<double>(
                         std::chrono::steady_clock::now() - m_start)
                         .count();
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
ProgressBar::finish()
{
    if (m_active && m_drawn) {
        std::fprintf(m_stream, "\r%70s\r", "");
        std::fflush(m_stream);
    }
    m_drawn = false;
}

} // namespace gardner::composite
