// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "sampling.h"

#include "gardner/util/hash.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace gardner::aa {

const char* const kChannelNames[kChannels] = { "T", "TR", "S" };

namespace {

    /// The jitter of cell (cx, cy) of a render with `seed`: two numbers in
    /// [0, 1).
    inline void jitter(uint64_t seed, int64_t cx, int64_t cy, double& u,
                       double& v)
    {
        uint64_t h = mix64(
            seed * 0x9e3779b97f4a7c15ull
            ^ mix64(uint64_t(cx) * 0xd1b54a32d192ed03ull + uint64_t(cy)));
        u = hash_to_unit(h);
        v = hash_to_unit(mix64(h + 0x9e3779b97f4a7c15ull));
    }

    /// The centres (i + 0.5, j + 0.5) of row j, `width` pixels.
    void centre_row(int width, int j, std::vector<double>& px,
                    std::vector<double>& py)
    {
        px.resize(size_t(width));
        py.assign(size_t(width), j + 0.5);
        for (int i = 0; i < width; ++i)
            px[i] = i + 0.5;
    }

}  // namespace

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

Frame
render_centres(const View& view, const Shader& shader, int threads)
{
    Frame f;
    f.resize(view.width(), view.height());
    OIIO::parallel_for(
        0, f.height,
        [&](int j) {
            thread_local std::vector<double> px, py;
            thread_local std::vector<Sample> row;
            centre_row(f.width, j, px, py);
            row.resize(size_t(f.width));
            view.sample_row(f.width, px.data(), py.data(), shader, row.data());
            for (int i = 0; i < f.width; ++i) {
                const Sample& s = row[i];
                size_t k        = size_t(j) * f.width + i;
                f.T[k]          = float(s.T);
                f.TR[k]         = float(s.TR);
                f.S[k]          = float(s.S);
                f.nu[k]         = float(s.nu);
                f.distance[k]   = float(s.distance);
                f.id[k]         = s.id;
                f.uniform[k]    = s.id >= 0;
            }
        },
        row_tasks(threads));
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
    // Blocks, one row of blocks per task: r × r jittered cells each, the
    // whole row's cells in one View::sample_row() call.
    OIIO::parallel_for(
        0, out.bh,
        [&](int by) {
            const int cells = r * r;
            thread_local std::vector<double> px, py;
            thread_local std::vector<Sample> row;
            px.resize(size_t(out.bw) * cells);
            py.resize(px.size());
            row.resize(px.size());
            for (int bx = 0; bx < out.bw; ++bx)
                for (int b = 0; b < r; ++b)
                    for (int a = 0; a < r; ++a) {
                        int64_t cx = int64_t(bx) * r + a,
                                cy = int64_t(by) * r + b;
                        double u, v;
                        jitter(seed, cx, cy, u, v);
                        size_t c = size_t(bx) * cells + size_t(b) * r + a;
                        px[c]    = (cx + u) / n;
                        py[c]    = (cy + v) / n;
                    }
            view.sample_row(int(px.size()), px.data(), py.data(), shader,
                            row.data());
            for (int bx = 0; bx < out.bw; ++bx) {
                double sum[kChannels] = { 0, 0, 0 };
                int common            = -3;  // none seen yet
                for (int c = 0; c < cells; ++c) {
                    const Sample& smp = row[size_t(bx) * cells + c];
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
        },
        row_tasks(threads));
    // Pixels: s × s blocks each, averaged over n² samples.
    Frame& f = out.image;
    f.resize(W, H);
    const double inv = 1.0 / (double(n) * n);
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) {
            double sum[kChannels] = { 0, 0, 0 };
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
    OIIO::parallel_for(
        0, H,
        [&](int j) {
            thread_local std::vector<double> px, py;
            thread_local std::vector<Sample> row;
            centre_row(W, j, px, py);
            row.resize(size_t(W));
            view.sample_row(W, px.data(), py.data(), shader, row.data());
            for (int i = 0; i < W; ++i) {
                const Sample& c = row[i];
                size_t k        = size_t(j) * W + i;
                f.nu[k]         = float(c.nu);
                f.distance[k]   = float(c.distance);
            }
        },
        row_tasks(threads));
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
    OIIO::parallel_for(
        0, f.height,
        [&](int q) {
            thread_local std::vector<double> px, py;
            thread_local std::vector<Sample> row;
            px.resize(size_t(f.width));
            py.assign(size_t(f.width), double(q + s / 2) / s);
            row.resize(size_t(f.width));
            for (int p = 0; p < f.width; ++p)
                px[p] = double(p + s / 2) / s;
            view.sample_row(f.width, px.data(), py.data(), shader, row.data());
            for (int p = 0; p < f.width; ++p) {
                const Sample& smp = row[p];
                size_t k          = size_t(q) * f.width + p;
                f.v[0][k]         = float(smp.T);
                f.v[1][k]         = float(smp.TR);
                f.v[2][k]         = float(smp.S);
                f.id[k]           = smp.id;
            }
        },
        row_tasks(threads));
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
    // The samples' positions, made once; a pass renders them in rows of W
    // through View::sample_row(), as the renders do.
    std::vector<double> px, py;
    px.reserve(size_t(visits) * n * n);
    py.reserve(px.capacity());
    for (int64_t p = 0; p < pixels; p += k) {
        int i = int(p % W), j = int(p / W);
        if (n == 1) {
            px.push_back(i + 0.5);
            py.push_back(j + 0.5);
            continue;
        }
        for (int b = 0; b < n; ++b)
            for (int a = 0; a < n; ++a) {
                double u, v;
                jitter(7, int64_t(i) * n + a, int64_t(j) * n + b, u, v);
                px.push_back(i + (a + u) / n);
                py.push_back(j + (b + v) / n);
            }
    }
    const int64_t total = int64_t(px.size());
    std::vector<Sample> row(size_t(std::min<int64_t>(W, total)));
    volatile double sink = 0;
    auto pass            = [&]() {
        double acc = 0;
        for (int64_t first = 0; first < total; first += W) {
            int m = int(std::min<int64_t>(W, total - first));
            view.sample_row(m, px.data() + first, py.data() + first, shader,
                                       row.data());
            for (int q = 0; q < m; ++q)
                acc += row[q].T + row[q].TR + row[q].S;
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

}  // namespace gardner::aa
