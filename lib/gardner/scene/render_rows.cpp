// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The renderer's samples: shading and compositing them one at a time or in
// packets, rows of pixels, traced samples, and the threads over rows.

#include "gardner/scene/render.h"

#include <glm/geometric.hpp>

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

namespace gardner::scene {

namespace {

    /// Whether a hit of the layer whose composite so far is L, behind the
    /// composite C, adds nothing: both are opaque and Z is already set.
    inline bool hidden(const double* C, const double* L, double dist)
    {
        return C[3] == 1 && L[3] == 1 && dist != HUGE_VAL;
    }

    /// *over* (model.md §9): the premultiplied colour `c` of the next hit
    /// behind the composite C and its layer's L; Z, the distance `s_dist` of
    /// the nearest hit whose opacity passes 0.5, into `dist`.
    inline void composite_over(const double* c, double s_dist, double* C,
                               double* L, double& dist)
    {
        double w = 1 - C[3], wl = 1 - L[3];
        for (int k = 0; k < 4; ++k) {
            C[k] += w * c[k];
            L[k] += wl * c[k];
        }
        if (c[3] > 0.5 && dist == HUGE_VAL)
            dist = s_dist;
    }

}  // namespace

int
Renderer::tile_of(int i, int j) const
{
    return (j / kTile) * m_tiles_x + i / kTile;
}

void
Renderer::shade_sample(double px, double py, double scale, bool cull, int tile,
                       const SurfaceShader* shader, std::vector<Hit>& hits,
                       double* acc, float& z) const
{
    Ray ray     = sample_ray(px, py, scale);
    const int i = int(px), j = int(py);
    hits.clear();
    find_hits(ray, i, j, cull, tile, hits);

    // *over*, nearest first (model.md §9), into the composite (acc[0..3])
    // and each layer alone (acc[4 + 4l ..]).  A hidden hit adds exactly
    // zero to both, so it is not shaded at all.
    double* C         = acc;
    double dist       = std::numeric_limits<double>::infinity();
    const double dlen = glm::length(ray.d);
    for (const Hit& h : hits) {
        double* L = acc + 4 + 4 * h.layer;
        if (hidden(C, L, dist))
            continue;
        Surface sf;
        prepare_hit(ray, h, shader != nullptr, sf);
        double T, TR;
        if (shader) {
            shader->shade({ 1, sf.three_d, sf.material, &sf.Pt, &sf.dPdu,
                            &sf.dPdv, &sf.limb, &T, &TR });
        } else {
            const Material& m = m_materials[sf.material];
            double s2 = 0;  // σ² from the same weights as T (model.md §5.5)
            double* removed = m.wants_sigma2() ? &s2 : nullptr;
            T               = sf.three_d
                                  ? m.texture->eval3d(sf.Pt, sf.fp, removed)
                                  : m.texture->eval2d(sf.Pt.x, sf.Pt.y, sf.fp, removed);
            TR              = translucency(h, sf, T, s2);
        }
        double c[4];
        finish_hit(ray, h, sf, T, TR, c);
        composite_over(c, h.s * dlen, C, L, dist);
    }
    glm::dvec4 bg = background(i, j, ray.d);
    double w      = 1 - C[3];
    for (int k = 0; k < 4; ++k)
        C[k] += w * bg[k];
    z = float(dist);
}

/// The packet render's buffers for one thread, kept from call to call.
struct Renderer::Scratch {
    struct Sample {
        Ray ray;
        int i = 0, j = 0;        ///< its pixel
        int begin = 0, end = 0;  ///< its hits, hits[begin, end)
        int next    = 0;         ///< the first not composited yet
        double dist = 0;         ///< Z so far
    };
    /// The hits of one pass that share a material and a dimension, laid
    /// out as the packet evaluator (or a SurfaceShader) takes them.
    struct Queue {
        std::vector<int> sample;
        std::vector<Surface> surface;
        std::vector<double> X, Y;
        std::vector<glm::dvec3> P, dPdu, dPdv;
        std::vector<Footprint> fp;
        std::vector<LimbSample> limb;
        std::vector<double> T, TR, s2;
        void clear()
        {
            sample.clear();
            surface.clear();
            X.clear();
            Y.clear();
            P.clear();
            dPdu.clear();
            dPdv.clear();
            fp.clear();
            limb.clear();
        }
    };
    int nacc = 0;  ///< accumulated channels per sample: all but Z
    std::vector<Sample> samples;
    std::vector<Hit> hits;
    std::vector<double> acc;    ///< per sample, nacc channels
    std::vector<Queue> queues;  ///< 2 per material: planes, ellipsoids
    std::vector<double> sum;

    void clear(int channels)
    {
        nacc = channels;
        samples.clear();
        hits.clear();
        acc.clear();
    }
};

void
Renderer::start_sample(double px, double py, double scale, bool cull,
                       Scratch& scr) const
{
    Scratch::Sample sm;
    // The pixel whose tile and bounds decide which ellipsoids the ray
    // tests (render() never leaves the image; a traced position may).
    sm.i     = std::clamp(int(std::floor(px)), 0, width() - 1);
    sm.j     = std::clamp(int(std::floor(py)), 0, height() - 1);
    sm.ray   = sample_ray(px, py, scale);
    sm.begin = int(scr.hits.size());
    find_hits(sm.ray, sm.i, sm.j, cull, tile_of(sm.i, sm.j), scr.hits);
    sm.end  = int(scr.hits.size());
    sm.next = sm.begin;
    sm.dist = std::numeric_limits<double>::infinity();
    scr.samples.push_back(sm);
    scr.acc.resize(scr.acc.size() + size_t(scr.nacc), 0.0);
}

void
Renderer::shade_samples(const SurfaceShader* shader, Scratch& scr,
                        SampleTrace* first) const
{
    // Pass by pass, each sample's next hit that is not hidden: its
    // geometry, queued by material; then one packet evaluation per queue,
    // and each hit composited.  A sample's hits are composited in order,
    // as shade_sample() does, so only T can differ (within
    // kPacketTolerance).
    const int ns   = int(scr.samples.size());
    const int nacc = scr.nacc;
    scr.queues.resize(2 * m_materials.size());
    for (;;) {
        for (Scratch::Queue& q : scr.queues)
            q.clear();
        bool queued = false;
        for (int si = 0; si < ns; ++si) {
            Scratch::Sample& sm = scr.samples[size_t(si)];
            const double* C     = &scr.acc[size_t(si) * nacc];
            while (sm.next < sm.end
                   && hidden(C, C + 4 + 4 * scr.hits[size_t(sm.next)].layer,
                             sm.dist))
                ++sm.next;
            if (sm.next == sm.end)
                continue;
            Surface sf;
            prepare_hit(sm.ray, scr.hits[size_t(sm.next)], shader != nullptr,
                        sf);
            Scratch::Queue& q = scr.queues[2 * size_t(sf.material) + sf.three_d];
            q.sample.push_back(si);
            q.surface.push_back(sf);
            if (shader) {
                q.P.push_back(sf.Pt);
                q.dPdu.push_back(sf.dPdu);
                q.dPdv.push_back(sf.dPdv);
                q.limb.push_back(sf.limb);
            } else if (sf.three_d) {
                q.P.push_back(sf.Pt);
            } else {
                q.X.push_back(sf.Pt.x);
                q.Y.push_back(sf.Pt.y);
            }
            q.fp.push_back(sf.fp);
            queued = true;
        }
        if (!queued)
            break;
        for (size_t k = 0; k < scr.queues.size(); ++k) {
            Scratch::Queue& q = scr.queues[k];
            const int count   = int(q.sample.size());
            if (count == 0)
                continue;
            const Material& m  = m_materials[k / 2];
            const bool three_d = k % 2;
            q.T.resize(size_t(count));
            q.TR.resize(size_t(count));
            q.s2.assign(size_t(count), 0.0);
            if (shader) {
                shader->shade({ count, three_d, int(k / 2), q.P.data(),
                                q.dPdu.data(), q.dPdv.data(), q.limb.data(),
                                q.T.data(), q.TR.data() });
            } else {
                double* removed = m.wants_sigma2() ? q.s2.data() : nullptr;
                if (three_d)
                    m.texture->eval3d_packet(q.P.data(), q.fp.data(), count,
                                             q.T.data(), removed);
                else
                    m.texture->eval2d_packet(q.X.data(), q.Y.data(),
                                             q.fp.data(), count, q.T.data(),
                                             removed);
            }
            for (int e = 0; e < count; ++e) {
                const int si        = q.sample[e];
                Scratch::Sample& sm = scr.samples[size_t(si)];
                const Hit& h        = scr.hits[size_t(sm.next)];
                const Surface& sf   = q.surface[e];
                double* C           = &scr.acc[size_t(si) * nacc];
                if (!shader)
                    q.TR[e] = translucency(h, sf, q.T[e], q.s2[e]);
                double c[4];
                finish_hit(sm.ray, h, sf, q.T[e], q.TR[e], c);
                const double dlen = glm::length(sm.ray.d);
                if (first && sm.next == sm.begin) {
                    SampleTrace& f = first[si];
                    f.T            = q.T[e];
                    f.fp           = sf.fp;
                    f.three_d      = sf.three_d;
                    f.distance     = h.s * dlen;
                    f.surface      = h.object < 0
                                         ? h.layer
                                         : m_objects[size_t(h.object)].surface;
                }
                composite_over(c, h.s * dlen, C, C + 4 + 4 * h.layer, sm.dist);
                ++sm.next;
            }
        }
    }
    // The background under each sample.
    for (int si = 0; si < ns; ++si) {
        const Scratch::Sample& sm = scr.samples[size_t(si)];
        double* C                 = &scr.acc[size_t(si) * nacc];
        glm::dvec4 bg             = background(sm.i, sm.j, sm.ray.d);
        double w                  = 1 - C[3];
        for (int k = 0; k < 4; ++k)
            C[k] += w * bg[k];
    }
}

void
Renderer::render_row_packets(int j, int x0, int x1,
                             const RenderOptions& options, Scratch& scr,
                             float* out) const
{
    const int n = std::max(1, options.samples), nch = nchannels();
    const int nacc = nch - 1;

    // Every sample's ray and hits, pixel by pixel, samples as
    // render_pixel() takes them; shaded and composited in packets.
    scr.clear(nacc);
    for (int i = x0; i < x1; ++i)
        for (int sy = 0; sy < n; ++sy)
            for (int sx = 0; sx < n; ++sx)
                start_sample(i + (sx + 0.5) / n, j + (sy + 0.5) / n, 1.0 / n,
                             options.cull, scr);
    shade_samples(options.shader, scr, nullptr);

    // Each pixel the mean of its samples, summed in render_pixel()'s order.
    const double inv = 1.0 / (double(n) * n);
    scr.sum.resize(size_t(nacc));
    for (int i = x0, si = 0; i < x1; ++i) {
        float* o   = out + size_t(i - x0) * nch;
        float zmin = std::numeric_limits<float>::infinity();
        std::fill(scr.sum.begin(), scr.sum.end(), 0.0);
        for (int s = 0; s < n * n; ++s, ++si) {
            const double* C = &scr.acc[size_t(si) * nacc];
            for (int c = 0; c < nacc; ++c)
                scr.sum[c] += C[c];
            zmin = std::min(zmin, float(scr.samples[size_t(si)].dist));
        }
        for (int c = 0; c < nacc; ++c)
            o[c] = float(n > 1 ? scr.sum[c] * inv : scr.sum[c]);
        o[nch - 1] = zmin;
    }
}

void
Renderer::trace(int n, const double* px, const double* py, double scale,
                const RenderOptions& options, SampleTrace* out) const
{
    thread_local Scratch scr;
    scr.clear(nchannels() - 1);
    for (int k = 0; k < n; ++k) {
        out[k] = SampleTrace();
        start_sample(px[k], py[k], scale, options.cull, scr);
    }
    shade_samples(options.shader, scr, out);
    for (int k = 0; k < n; ++k)
        std::copy_n(&scr.acc[size_t(k) * scr.nacc], 4, out[k].rgba);
}

void
Renderer::render_pixel(int i, int j, int samples, bool cull, float* out,
                       const SurfaceShader* shader) const
{
    const int nch = nchannels();
    thread_local std::vector<Hit> hits;
    thread_local std::vector<double> acc, sum;
    const int tile = tile_of(i, j);
    const int n    = std::max(1, samples);
    float zmin     = std::numeric_limits<float>::infinity();
    sum.assign(size_t(nch - 1), 0.0);
    for (int sy = 0; sy < n; ++sy)
        for (int sx = 0; sx < n; ++sx) {
            float z;
            acc.assign(size_t(nch - 1), 0.0);
            shade_sample(i + (sx + 0.5) / n, j + (sy + 0.5) / n, 1.0 / n, cull,
                         tile, shader, hits, acc.data(), z);
            for (int c = 0; c < nch - 1; ++c)
                sum[c] += acc[c];
            zmin = std::min(zmin, z);
        }
    const double inv = 1.0 / (double(n) * n);
    for (int c = 0; c < nch - 1; ++c)
        out[c] = float(n > 1 ? sum[c] * inv : sum[c]);
    out[nch - 1] = zmin;  // Z: the nearest of the samples'
}

PixelRect
Renderer::region_of(const RenderOptions& options) const
{
    if (options.region.empty())
        return { 0, width(), 0, height() };
    return options.region;
}

void
Renderer::render(const RenderOptions& options, const RowSink& sink) const
{
    using clock       = std::chrono::steady_clock;
    const PixelRect R = region_of(options);
    const int W = R.x1 - R.x0, H = R.y1 - R.y0, nch = nchannels();
    std::atomic<int> rows_done { 0 };
    // Progress from whichever thread finishes a row, one at a time, at
    // most ten times a second but also as each tenth of the rows is done
    // (progress lines report every tenth); a thread that finds it busy
    // moves on.
    std::mutex progress_mutex;
    clock::time_point last_report = clock::now();
    int last_tenth                = 0;

    auto report = [&]() {
        std::unique_lock<std::mutex> lock(progress_mutex, std::try_to_lock);
        if (!lock.owns_lock())
            return;
        const int done        = rows_done.load();
        const int tenth       = int(int64_t(done) * 10 / H);
        clock::time_point now = clock::now();
        if (now - last_report < std::chrono::milliseconds(100)
            && tenth == last_tenth)
            return;
        last_report = now, last_tenth = tenth;
        options.progress(done, H);
    };
    // One row per task, in a buffer that stays in cache.  A pixel depends
    // only on its column and row, so the split changes no bit.
    OIIO::parallel_for(
        0, H,
        [&](int k) {
            thread_local std::vector<float> row;
            thread_local Scratch scratch;
            row.resize(size_t(W) * nch);
            if (options.packets)
                render_row_packets(R.y0 + k, R.x0, R.x1, options, scratch,
                                   row.data());
            else
                for (int i = 0; i < W; ++i)
                    render_pixel(R.x0 + i, R.y0 + k, options.samples,
                                 options.cull, row.data() + size_t(i) * nch,
                                 options.shader);
            sink(R.y0 + k, row.data());
            rows_done.fetch_add(1);
            if (options.progress)
                report();
        },
        OIIO::paropt(options.threads, OIIO::paropt::SplitDir::Y, 1));
    if (options.progress)
        options.progress(H, H);
}

void
Renderer::render(const RenderOptions& options, PixelBuffer& pixels) const
{
    const PixelRect R       = region_of(options);
    const size_t row_floats = size_t(R.x1 - R.x0) * nchannels();
    pixels.allocate(row_floats * (R.y1 - R.y0));
    render(options, [&](int j, const float* row) {
        std::copy(row, row + row_floats,
                  pixels.data() + (j - R.y0) * row_floats);
    });
}

}  // namespace gardner::scene
