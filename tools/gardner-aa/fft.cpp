// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "fft.h"

#include "sampling.h" // parallel_for

#include <cmath>

namespace gardner::aa {

namespace {
using cd             = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
} // namespace

FFTPlan::FFTPlan(size_t n)
    : m_n(n)
{
    bool pow2 = (n & (n - 1)) == 0;
    m_m       = 1;
    while (m_m < (pow2 ? n : 2 * n - 1))
        m_m <<= 1;
    m_twiddle.resize(m_m / 2);
    for (size_t k = 0; k < m_m / 2; ++k)
        m_twiddle[k] = std::polar(1.0, -2 * kPi * double(k) / double(m_m));
    if (pow2)
        return;
    // Bluestein: jk = (j² + k² - (k-j)²)/2 turns the DFT into a convolution
    // with the chirp e^{iπk²/n}, done with power-of-two transforms.
    m_chirp.resize(n);
    for (size_t k = 0; k < n; ++k) {
        // k² mod 2n keeps the angle exact for large k.
        double kk  = double((k * k) % (2 * n));
        m_chirp[k] = std::polar(1.0, -kPi * kk / double(n));
    }
    m_kernel.assign(m_m, 0.0);
    m_kernel[0] = std::conj(m_chirp[0]);
    for (size_t k = 1; k < n; ++k)
        m_kernel[k] = m_kernel[m_m - k] = std::conj(m_chirp[k]);
    radix2(m_kernel.data(), false);
}

void
FFTPlan::radix2(cd* a, bool inverse) const
{
    const size_t n = m_m;
    for (size_t i = 1, j = 0; i < n; ++i) { // bit-reversal permutation
        size_t bit = n >> 1;
        for (; j & bit; bit >>= 1)
            j ^= bit;
        j ^= bit;
        if (i < j)
            std::swap(a[i], a[j]);
    }
    for (size_t len = 2; len <= n; len <<= 1) {
        const size_t half = len / 2, step = n / len;
        for (size_t i = 0; i < n; i += len)
            for (size_t k = 0; k < half; ++k) {
                cd w = m_twiddle[k * step];
                if (inverse)
                    w = std::conj(w);
                cd u = a[i + k], v = a[i + k + half] * w;
                a[i + k]        = u + v;
                a[i + k + half] = u - v;
            }
    }
}

void
FFTPlan::forward(cd* x, std::vector<cd>& scratch) const
{
    if (m_n <= 1)
        return;
    if (m_chirp.empty()) {
        radix2(x, false);
        return;
    }
    scratch.assign(m_m, 0.0);
    for (size_t k = 0; k < m_n; ++k)
        scratch[k] = x[k] * m_chirp[k];
    radix2(scratch.data(), false);
    for (size_t k = 0; k < m_m; ++k)
        scratch[k] *= m_kernel[k];
    radix2(scratch.data(), true);
    const double inv = 1.0 / double(m_m);
    for (size_t k = 0; k < m_n; ++k)
        x[k] = scratch[k] * m_chirp[k] * inv;
}

void
fft2d(std::vector<cd>& x, int width, int height, int threads)
{
    FFTPlan rows(static_cast<size_t>(width)), cols(static_cast<size_t>(height));
    parallel_for(height, threads, [&](int j) {
        thread_local std::vector<cd> scratch;
        rows.forward(x.data() + size_t(j) * width, scratch);
    });
    parallel_for(width, threads, [&](int i) {
        thread_local std::vector<cd> scratch, line;
        line.resize(size_t(height));
        for (int j = 0; j < height; ++j)
            line[j] = x[size_t(j) * width + i];
        cols.forward(line.data(), scratch);
        for (int j = 0; j < height; ++j)
            x[size_t(j) * width + i] = line[j];
    });
}

} // namespace gardner::aa
