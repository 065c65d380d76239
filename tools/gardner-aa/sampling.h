// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The samplers: one sample per pixel at its centre; n × n stratified
/// (jittered) samples per pixel with a box filter; the continuous signal a
/// 1-spp render samples, on a finer grid, for the spectrum; and timing.
/// Every pixel is computed on its own from its position and a fixed hash,
/// so results do not depend on the thread count.  Rows run in parallel
/// with OpenImageIO's parallel_for on its thread pool (`threads` below: at
/// most that many threads, 0 for the pool and the caller, OpenImageIO's
/// `threads` attribute).

#include "setups.h"

#include <OpenImageIO/parallel.h>

#include <cstdint>
#include <vector>

namespace gardner::aa {

/// One image of the three measured channels, with per-pixel geometry.
struct Frame {
    int width = 0, height = 0;
    std::vector<float> T, TR, S;  ///< row-major, row 0 at the top
    std::vector<float> nu;        ///< Sample::nu of the centre sample
    std::vector<float> distance;  ///< Sample::distance of the centre sample
    std::vector<int> id;          ///< Sample::id of the centre sample
    /// Per pixel: every sample of a supersampled render saw the same
    /// surface (id >= 0).  Edge pixels are not the texture's business:
    /// series truncation cannot antialias a silhouette.
    std::vector<uint8_t> uniform;

    void resize(int w, int h);
    size_t size() const { return size_t(width) * height; }
    const std::vector<float>& channel(int c) const
    {
        return c == 0 ? T : (c == 1 ? TR : S);
    }
};

constexpr int kChannels = 3;
extern const char* const kChannelNames[kChannels];  ///< T, TR, S

/// One sample per pixel at its centre.
Frame
render_centres(const View& view, const Shader& shader, int threads);

/// The box-filtered supersampled render, plus the sums of its samples in
/// blocks of (n/s)² cells, (W·s) × (H·s) blocks: what the aliased-energy
/// measurement needs to box-filter the reference at any block corner.
struct Supersampled {
    Frame image;
    int n = 1, s = 1;
    int bw = 0, bh = 0;  ///< W·s, H·s
    std::vector<float> block[kChannels];
    std::vector<int> block_id;  ///< the blocks' common id, or -2 (mixed)
};

/// n × n stratified samples per pixel, jittered within each cell by a hash
/// of (seed, cell), averaged with equal weights; `s` must divide n.
Supersampled
render_supersampled(const View& view, const Shader& shader, int n, int s,
                    uint64_t seed, int threads);

/// The signal a 1-spp render samples, at pixel positions (q + s/2)/s for
/// q in [0, (W-1)·s) × [0, (H-1)·s): each point with the footprint of one
/// pixel step there.
struct Fine {
    int width = 0, height = 0, s = 1;
    std::vector<float> v[kChannels];
    std::vector<int> id;
};
Fine
render_fine(const View& view, const Shader& shader, int s, int threads);

/// Nanoseconds per pixel for `n` × `n` stratified samples (n = 1: the
/// centre), on one thread, the best of several runs of at least
/// `min_seconds` each; large renders time every k-th pixel.  The samples
/// go through View::sample_row() W at a time, as the renders' rows; the
/// time to place them is not counted.
double
time_per_pixel(const View& view, const Shader& shader, int n,
               double min_seconds);

/// The parallel_for options of a loop over rows: at most `threads`
/// threads (0: OpenImageIO's pool and the caller), down to one row a task
/// (parallel_for's default would keep fewer than 1024 rows on one thread).
inline OIIO::paropt
row_tasks(int threads)
{
    return OIIO::paropt(threads, OIIO::paropt::SplitDir::Y, 1);
}

}  // namespace gardner::aa
