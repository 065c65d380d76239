// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// The packet evaluator: GardnerTexture::eval2d() and eval3d() for eight
/// samples at once, one sample per lane of a vector of doubles
/// (texture_packet_kernel.inc).  The kernel is built for SSE2, AVX2 and
/// AVX-512 and chosen at run time; every build performs the same IEEE
/// operations on each lane, so the instruction set changes no bit.

#include "gardner/texture.h"

#include "gardner/util/math.h"

#include <algorithm>
#include <cmath>

namespace gardner {

namespace {

    /// What the kernel needs of a texture, as scalars.
    struct PacketModel {
        const GardnerTexture::Term* terms;
        int n;
        bool three_d;
        AAMode mode;
        double q_pi, two_q_pi, cut;  ///< qπ, 2qπ (truncate, fade), 2πq (box)
        bool small_cut;              ///< aa_cutoff <= 1: box sincs of |u| < π
        double phase, zphase, J0, J0z, K, T0;
        /// FX_i/2 == FX_(i-1) bit for bit (and FY's), as with lacunarity 2.
        bool half_is_prev_x[kAutoMaxTerms], half_is_prev_y[kAutoMaxTerms];
    };

    /// One packet's samples lane by lane: texture-space position, footprint.
    struct PacketIn {
        double x[8], y[8], z[8];
        double ax[8], ay[8], az[8], bx[8], by[8], bz[8];
    };

    using PacketKernel = void (*)(const PacketModel&, const PacketIn&, double*,
                                  double*);

}  // namespace

#define GARDNER_ISA_KERNEL "texture_packet_kernel.inc"
#include "isa_builds.inc"
#undef GARDNER_ISA_KERNEL

namespace {

    PacketIsa best_isa()
    {
        static const PacketIsa best = [] {
            __builtin_cpu_init();
            if (__builtin_cpu_supports("avx512f"))
                return PacketIsa::AVX512;
            if (__builtin_cpu_supports("avx2"))
                return PacketIsa::AVX2;
            return PacketIsa::SSE2;
        }();
        return best;
    }

    PacketKernel kernel_of(PacketIsa isa)
    {
        switch (packet_isa_resolve(isa)) {
        case PacketIsa::AVX512: return avx512::filtered_packet;
        case PacketIsa::AVX2: return avx2::filtered_packet;
        default: return sse2::filtered_packet;
        }
    }

    bool finite_sample(const glm::dvec3& p, const Footprint& fp)
    {
        double s = 0;
        for (int c = 0; c < 3; ++c)
            s += 0.0 * p[c] + 0.0 * fp.a[c] + 0.0 * fp.b[c];
        return s == 0.0;  // NaN where any of them is infinite or NaN
    }

}  // namespace



bool
packet_isa_supported(PacketIsa isa)
{
    switch (isa) {
    case PacketIsa::AVX512: return best_isa() == PacketIsa::AVX512;
    case PacketIsa::AVX2: return best_isa() != PacketIsa::SSE2;
    default: return true;
    }
}



PacketIsa
packet_isa_resolve(PacketIsa isa)
{
    return isa == PacketIsa::Best || !packet_isa_supported(isa) ? best_isa()
                                                                : isa;
}



const char*
packet_isa_name(PacketIsa isa)
{
    switch (isa == PacketIsa::Best ? best_isa() : isa) {
    case PacketIsa::AVX512: return "avx512f";
    case PacketIsa::AVX2: return "avx2";
    default: return "sse2";
    }
}



void
GardnerTexture::eval2d_packet(const double* X, const double* Y,
                              const Footprint* fp, int n, double* T,
                              double* removed) const
{
    // eval_packet()'s points, a few packets at a time.
    constexpr int kChunk = 16 * kPacketLanes;
    glm::dvec3 P[kChunk];
    for (int k = 0; k < n; k += kChunk) {
        const int m = std::min(kChunk, n - k);
        for (int l = 0; l < m; ++l)
            P[l] = glm::dvec3(X[k + l], Y[k + l], 0.0);
        eval_packet(PacketIsa::Best, false, P, fp + k, m, T + k,
                    removed ? removed + k : nullptr);
    }
}



void
GardnerTexture::eval3d_packet(const glm::dvec3* P, const Footprint* fp, int n,
                              double* T, double* removed) const
{
    eval_packet(PacketIsa::Best, true, P, fp, n, T, removed);
}



void
GardnerTexture::eval_packet(PacketIsa isa, bool three_d, const glm::dvec3* P,
                            const Footprint* fp, int n, double* T,
                            double* removed) const
{
    if (m_params.aa_phase != AAPhase::Filter) {
        for (int k = 0; k < n; ++k)
            T[k]
                = eval_at(to_texture_space(
                              three_d ? P[k] : glm::dvec3(P[k].x, P[k].y, 0.0)),
                          three_d, fp[k], removed ? removed + k : nullptr, isa);
        return;
    }
    PacketModel model;
    model.terms     = m_terms.data();
    model.n         = int(m_terms.size());
    model.three_d   = three_d;
    model.mode      = m_params.aa;
    model.q_pi      = m_params.aa_cutoff * kPi;  // as weight() of texture.cpp
    model.two_q_pi  = 2 * m_params.aa_cutoff * kPi;
    model.cut       = kTwoPi * m_params.aa_cutoff;
    model.small_cut = m_params.aa_cutoff <= 1;
    for (int i = 0; i < model.n; ++i) {
        // The frequencies as filter_weights() forms them.
        auto F = [this](int j, bool y) {
            return kTwoPi * (y ? m_terms[j].fy : m_terms[j].fx);
        };
        model.half_is_prev_x[i] = i > 0 && F(i, false) / 2 == F(i - 1, false);
        model.half_is_prev_y[i] = i > 0 && F(i, true) / 2 == F(i - 1, true);
    }
    model.phase         = m_params.phase;
    model.zphase        = m_params.zphase;
    model.J0            = m_J0;
    model.J0z           = m_J0z;
    model.K             = m_K;
    model.T0            = m_T0;
    PacketKernel kernel = kernel_of(isa);

    PacketIn in;
    double t_lanes[kPacketLanes], r_lanes[kPacketLanes];
    bool plain[kPacketLanes];
    for (int k = 0; k < n; k += kPacketLanes) {
        const int m = std::min(kPacketLanes, n - k);
        for (int l = 0; l < kPacketLanes; ++l) {
            // Lanes past n repeat the first sample; a sample with an
            // infinite or NaN input, whose weights the plain path's
            // arithmetic alone decides, is evaluated there, its lane
            // given the footprint 0.
            const int s  = k + (l < m ? l : 0);
            glm::dvec3 p = P[s];
            if (!three_d)
                p.z = 0.0;
            plain[l]          = !finite_sample(p, fp[s]);
            glm::dvec3 tp     = to_texture_space(p);
            const Footprint f = plain[l] ? Footprint() : fp[s];
            in.x[l] = tp.x, in.y[l] = tp.y, in.z[l] = tp.z;
            in.ax[l] = f.a.x, in.ay[l] = f.a.y, in.az[l] = f.a.z;
            in.bx[l] = f.b.x, in.by[l] = f.b.y, in.bz[l] = f.b.z;
            if (plain[l]) {
                in.x[l] = in.y[l] = in.z[l] = 0.0;
            }
        }
        kernel(model, in, t_lanes, removed ? r_lanes : nullptr);
        for (int l = 0; l < m; ++l) {
            if (plain[l]) {
                glm::dvec3 p = P[k + l];
                if (!three_d)
                    p.z = 0.0;
                T[k + l] = eval_at(to_texture_space(p), three_d, fp[k + l],
                                   removed ? removed + k + l : nullptr);
                continue;
            }
            T[k + l] = t_lanes[l];
            if (removed)
                removed[k + l] = r_lanes[l];
        }
    }
}

}  // namespace gardner
