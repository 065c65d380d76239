// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "sampling.h"

#include "gardner/util/hash.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace gardner::aa {

const char* const kChannelNames[kChannels] = {"T", "TR", "S"};

namespace {

/// The jitter of cell (cx, cy) of a render with `seed`: two numbers in
/// [0, 1).
inline void
jitter(uint64_t seed, int64_t cx, int64_t cy, double& u, double& v)
{
    uint64_t h
        = mix64(seed * 0x9e3779b97f4a7c15ull
                ^ mix64(uint64_t(cx) * 0xd1b54a32d192ed03ull + uint64_t(cy)));
    u = hash_to_unit(h);
    v = hash_to_unit(mix64(h + 0x9e3779b97f4a7c15ull));
}

} // namespace

void
Frame::resize(int w, int h)
{
    width    = w;
    height   = h;
    size_t n = size();
    T.assign(n, 0.f);
    TR.assign(n, 1.f);
    S.assign(n, 0.f);
    nu.assign(n, 0.f);
    distance.assign(n, 0.f);
    id.assign(n, -1);
    uniform.assign(n, 0);
}

void
parallel_for(int count, int threads, const std::function<void(int)>& fn)
{
    int nt = threads > 0
                 ? threads
                 : int(std::max(1u, std::thread::hardware_concurrency()));
    nt     = std::max(1, std::min(nt, count));
    std::atomic<int> next {0};
    auto work = [&]() {
        for (int k; (k = next.fetch_add(1)) < count;)
            fn(k);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < nt; ++t)
        pool.emplace_back(work);
    work();
    for (auto& t : pool)
        t.join();
}

Frame
render_centres(const View& view, const Shader& shader, int threads)
{
    Frame f;
    f.resize(view.width(), view.height());
    parallel_for(f.height, threads, [&](int j) {
        for (int i = 0; i < f.width; ++i) {
            Sample s      = view.sample(i + 0.5, j + 0.5, shader);
            size_t k      = size_t(j) * f.width + i;
            f.T[k]        = float(s.T);
            f.TR[k]       = float(s.TR);
            f.S[k]        = float(s.S);
            f.nu[k]       = float(s.nu);
            f.distance[k] = float(s.distance);
            f.id[k]       = s.id;
            f.uniform[k]  = s.id >= 0;
        }
    });
    return f;
}

Supersampled
render_supersampled(const View& view, const Shader& shader, int n, int s,
                    uint64_t seed, int threads)
{
    Supersampled out;
    const int W = view.width(), H = view.height(), r = n / s;
    out.n           = n;
    out.s           = s;
    out.bw          = W * s;
    out.bh          = H * s;
    const size_t nb = size_t(out.bw) * out.bh;
    for (auto& b : out.block)
        b.assign(nb, 0.f);
    out.block_id.assign(nb, -2);
    // Blocks, one row of blocks per task: r × r jittered cells each.
    parallel_for(out.bh, threads, [&](int by) {
        for (int bx = 0; bx < out.bw; ++bx) {
            double sum[kChannels] = {0, 0, 0};
            int common            = -3; // none seen yet
            for (int b = 0; b < r; ++b)
                for (int a = 0; a < r; ++a) {
                    int64_t cx = int64_t(bx) * r + a, cy = int64_t(by) * r + b;
                    double u, v;
                    jitter(seed, cx, cy, u, v);
                    Sample smp
                        = view.sample((cx + u) / n, (cy + v) / n, shader);
                    sum[0] += smp.T;
                    sum[1] += smp.TR;
                    sum[2] += smp.S;
                    common = common == -3 ? smp.id
                                          : (common == smp.id ? common : -2);
                }
            size_t k = size_t(by) * out.bw + bx;
            for (int c = 0; c < kChannels; ++c)
                out.block[c][k] = float(sum[c]);
            out.block_id[k] = common;
        }
    });
    // Pixels: s × s blocks each, averaged over n² samples.
    Frame& f = out.image;
    f.resize(W, H);
    const double inv = 1.0 / (double(n) * n);
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) {
            double sum[kChannels] = {0, 0, 0};
            int common = out.block_id[size_t(j * s) * out.bw + i * s];
            for (int b = 0; b < s; ++b)
                for (int a = 0; a < s; ++a) {
                    size_t k = size_t(j * s + b) * out.bw + (i * s + a);
                    for (int c = 0; c < kChannels; ++c)
                        sum[c] += out.block[c][k];
                    if (out.block_id[k] != common)
                        common = -2;
                }
            size_t k     = size_t(j) * W + i;
            f.T[k]       = float(sum[0] * inv);
            f.TR[k]      = float(sum[1] * inv);
            f.S[k]       = float(sum[2] * inv);
            f.id[k]      = common;
            f.uniform[k] = common >= 0;
        }
    // Geometry of the centre samples (for the bands), from any shader.
    parallel_for(H, threads, [&](int j) {
        for (int i = 0; i < W; ++i) {
            Sample c      = view.sample(i + 0.5, j + 0.5, shader);
            size_t k      = size_t(j) * W + i;
            f.nu[k]       = float(c.nu);
            f.distance[k] = float(c.distance);
        }
    });
    return out;
}

Fine
render_fine(const View& view, const Shader& shader, int s, int threads)
{
    Fine f;
    f.s            = s;
    f.width        = (view.width() - 1) * s;
    f.height       = (view.height() - 1) * s;
    const size_t n = size_t(f.width) * f.height;
    for (auto& v : f.v)
        v.assign(n, 0.f);
    f.id.assign(n, -1);
    parallel_for(f.height, threads, [&](int q) {
        for (int p = 0; p < f.width; ++p) {
            Sample smp = view.sample(double(p + s / 2) / s,
                                     double(q + s / 2) / s, shader);
            size_t k   = size_t(q) * f.width + p;
            f.v[0][k]  = float(smp.T);
            f.v[1][k]  = float(smp.TR);
            f.v[2][k]  = float(smp.S);
            f.id[k]    = smp.id;
        }
    });
    return f;
}

double
time_per_pixel(const View& view, const Shader& shader, int n,
               double min_seconds)
{
    const int W = view.width(), H = view.height();
    const int64_t pixels = int64_t(W) * H;
    // About a million samples per pass at most: every k-th pixel, k odd
    // so that the visited pixels cover every column.
    int64_t k = std::max<int64_t>(1, pixels * n * n / 1000000);
    if (k > 1 && k % 2 == 0)
        ++k;
    const int64_t visits = (pixels + k - 1) / k;
    volatile double sink = 0;
    auto pass            = [&]() {
        double acc = 0;
        for (int64_t p = 0; p < pixels; p += k) {
            int i = int(p % W), j = int(p / W);
            if (n == 1) {
                Sample smp = view.sample(i + 0.5, j + 0.5, shader);
                acc += smp.T + smp.TR + smp.S;
                continue;
            }
            for (int b = 0; b < n; ++b)
                for (int a = 0; a < n; ++a) {
                    double u, v;
                    jitter(7, int64_t(i) * n + a, int64_t(j) * n + b, u, v);
                    Sample smp
                        = view.sample(i + (a + u) / n, j + (b + v) / n, shader);
                    acc += smp.T + smp.TR + smp.S;
                }
        }
        sink = sink + acc;
    };
    double best = 1e300;
    for (int run = 0; run < 3; ++run) {
        int reps = 0;
        auto t0  = std::chrono::steady_clock::now();
        double elapsed;
        do {
            pass();
            ++reps;
            elapsed = std::chrono::duration<double>(
                          std::chrono::steady_clock::now() - t0)
                          .count();
        } while (elapsed < min_seconds);
        best = std::min(best, elapsed / reps);
    }
    return best / double(visits) * 1e9;
}

} // namespace gardner::aa
