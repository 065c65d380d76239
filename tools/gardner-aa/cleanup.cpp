// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "cleanup.h"

#include <atomic>
#include <csignal>
#include <cstring>
#include <unistd.h>

namespace gardner::aa {

namespace {

    constexpr int kMaxPaths = 1024;
    constexpr int kMaxPath  = 4096;
    char g_paths[kMaxPaths][kMaxPath];
    std::atomic<int> g_count { 0 };

    extern "C" void on_signal(int sig)
    {
        cleanup_now();
        std::signal(sig, SIG_DFL);
        std::raise(sig);
    }

}  // namespace

void
cleanup_register(const std::string& path)
{
    int k = g_count.load();
    if (k == 0) {
        std::signal(SIGINT, on_signal);
        std::signal(SIGTERM, on_signal);
        std::signal(SIGHUP, on_signal);
    }
    if (k >= kMaxPaths || path.size() >= size_t(kMaxPath))
        return;
    std::memcpy(g_paths[k], path.c_str(), path.size() + 1);
    g_count.store(k + 1);
}

void
cleanup_now()
{
    for (int k = g_count.load() - 1; k >= 0; --k)
        if (unlink(g_paths[k]) != 0)
            rmdir(g_paths[k]);
}

}  // namespace gardner::aa
