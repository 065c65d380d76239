// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The full sideband sum of texture_sidebands.cpp, included there once per
// instruction set (isa_builds.inc), each time in its own namespace.  A
// vector holds consecutive sidebands n of one row m of the grid; every lane
// keeps its own sums in the grid's lane arrays, which the caller adds up in
// lane order.  A lane's operations are the same IEEE operations in every
// build, without contraction, and a chunk of lanes that the band skips
// would add only zeros, so every instruction set gives the same bits.

#include "vector_ops.inc"

/// Σ over the grid's rows and lanes of j·w·sin(phase) and (j·w)², into
/// g.sum[l] and g.k2[l], and into g.any[l] whether a sideband with
/// |j| >= kSidebandJ has a weight that is not 0.
static void
sideband_grid_sum(SidebandGrid& g)
{
    const vd zero = splat(0.0), one = splat(1.0);
    for (int r = 0; r < g.rows; ++r) {
        const vd Jm = splat(g.Jm[r]), U = splat(g.U[r]), V = splat(g.V[r]);
        const vd sU = splat(g.sU[r]), cU = splat(g.cU[r]);
        const vd sV = splat(g.sV[r]), cV = splat(g.cV[r]);
        const vd sC = splat(g.sC[r]), cC = splat(g.cC[r]);
        const int l0 = g.first[r] / kVectorLanes * kVectorLanes;
        for (int l = l0; l <= g.last[r]; l += kVectorLanes) {
            const vd u  = U + load(g.nu + l);
            const vd v  = V + load(g.nv + l);
            const vd au = vabs(u), av = vabs(v);
            const vd rho = au > av ? au : av;
            vd w;
            if (g.mode == AAMode::Box) {
                // sin(u/2)/(u/2)·sin(v/2)/(v/2), sinc_of()'s limit below
                // |u/2| = 1e-4, in one division.
                const vd su      = sU * load(g.cu + l) + cU * load(g.su + l);
                const vd sv      = sV * load(g.cv + l) + cV * load(g.sv + l);
                const vm small_u = au < 2e-4, small_v = av < 2e-4;
                const vd num_u = small_u ? one - u * u / 24.0 : 2.0 * su;
                const vd num_v = small_v ? one - v * v / 24.0 : 2.0 * sv;
                const vd den_u = small_u ? one : u;
                const vd den_v = small_v ? one : v;
                w              = (num_u * num_v) / (den_u * den_v);
                w              = rho < g.cut ? w : zero;
            } else if (g.mode == AAMode::Fade) {
                vd t = (rho - g.q_pi) / (2.0 * g.q_pi - g.q_pi);
                t    = t < 0.0 ? zero : (t > 1.0 ? one : t);
                w    = one - t * t * (3.0 - 2.0 * t);
            } else {
                w = rho <= g.cut ? one : zero;
            }
            const vd j  = load(g.J + l) * Jm;
            const vd ph = sC * load(g.ct + l) + cC * load(g.st + l);
            const vd jw = j * w;
            store(g.sum + l, load(g.sum + l) + jw * ph);
            store(g.k2 + l, load(g.k2 + l) + jw * jw);
            vm on;
            __builtin_memcpy(&on, g.any + l, sizeof(on));
            on = on | ((w != 0.0) & (vabs(j) >= kSidebandJ));
            __builtin_memcpy(g.any + l, &on, sizeof(on));
        }
    }
}
