// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The bulk plane view's row kernel (PlaneView::render()), included by
// plane_view.cpp once per instruction set inside `#pragma GCC target`, each
// time in its own namespace.  Every pixel takes the same IEEE float (or
// double) operations in the same order whatever the instruction set, the
// vector width or the chunk it falls in (plane_view.cpp is built with
// -ffp-contract=off), so the instruction set changes no bit.

/// Sx and Sy (model.md §3, separable form: plane_view.h) of the N pixels
/// from column k0 of the tables, summed term by term in registers.
template<int N>
inline __attribute__((always_inline)) void
plane_sums(const PlaneRowArgs& r, size_t k0, float* __restrict px,
           float* __restrict py)
{
    float sx[N], sy[N];
    for (int k = 0; k < N; ++k) {
        sx[k] = 0.0f;
        sy[k] = r.sy0;
    }
    for (int i = 0; i < r.nx; ++i) {
        const float* __restrict sa = r.sinA + size_t(i) * r.cw + k0;
        const float* __restrict ca = r.cosA + size_t(i) * r.cw + k0;
        const float ai = r.a[i], bi = r.b[i];
        for (int k = 0; k < N; ++k)
            sx[k] += ai * sa[k] + bi * ca[k];
    }
    for (int i = 0; i < r.ny; ++i) {
        const float* __restrict sp = r.sinPY + size_t(i) * r.cw + k0;
        const float* __restrict cp = r.cosPY + size_t(i) * r.cw + k0;
        const float ci = r.c[i], di = r.d[i];
        for (int k = 0; k < N; ++k)
            sy[k] += ci * cp[k] + di * sp[k];
    }
    for (int k = 0; k < N; ++k) {
        px[k] = sx[k];
        py[k] = sy[k];
    }
}

/// A row's w values of T and TR to `T` and `TR` (either may be null),
/// `xstride` floats apart; interleaved pairs and planes in vector stores.
inline __attribute__((always_inline)) void
plane_store(const float* __restrict px, const float* __restrict py, int w,
            float* T, float* TR, std::ptrdiff_t xstride)
{
    if (T && TR == T + 1 && xstride == 2) {
        float* __restrict out = T;
        for (int k = 0; k < w; ++k) {
            out[2 * k]     = px[k];
            out[2 * k + 1] = py[k];
        }
        return;
    }
    if (xstride == 1) {
        if (T)
            for (int k = 0; k < w; ++k)
                T[k] = px[k];
        if (TR)
            for (int k = 0; k < w; ++k)
                TR[k] = py[k];
        return;
    }
    if (T)
        for (int k = 0; k < w; ++k)
            T[k * xstride] = px[k];
    if (TR)
        for (int k = 0; k < w; ++k)
            TR[k * xstride] = py[k];
}

/// One row of a block: Sx and Sy of its w pixels into px and py, then, in
/// place, T (eq. 3) into px and TR (eq. 9) into py, and those to `T` and
/// `TR` as plane_store().
void
plane_row(const PlaneRowArgs& r, int w, float* __restrict px,
          float* __restrict py, float* T, float* TR, std::ptrdiff_t xstride)
{
    constexpr int kChunk = 32;  // floats: 2 to 8 vector registers a sum
    int k0               = 0;
    for (; k0 + kChunk <= w; k0 += kChunk)
        plane_sums<kChunk>(r, r.off + size_t(k0), px + k0, py + k0);
    for (; k0 + 8 <= w; k0 += 8)
        plane_sums<8>(r, r.off + size_t(k0), px + k0, py + k0);
    for (; k0 < w; ++k0)
        plane_sums<1>(r, r.off + size_t(k0), px + k0, py + k0);
    if (!r.double_ramp) {
        const float K = r.K, T0 = r.T0, T1 = r.T1, invD = r.invD;
        for (int k = 0; k < w; ++k) {
            float t = clamp01(K * (px[k] + T0) * (py[k] + T0));
            px[k]   = t;
            py[k]   = clamp01(1.0f - (t - T1) * invD);
        }
    } else {
        const float K = r.K, T0 = r.T0;
        const double T1 = r.T1d, D = r.Dd;
        for (int k = 0; k < w; ++k) {
            float t = clamp01(K * (px[k] + T0) * (py[k] + T0));
            px[k]   = t;
            py[k]   = float(clamp01(1.0 - (double(t) - T1) / D));
        }
    }
    plane_store(px, py, w, T, TR, xstride);
}
