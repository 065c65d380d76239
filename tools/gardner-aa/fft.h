// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// A small discrete Fourier transform for the aliased-energy measurement:
/// iterative radix-2 for powers of two, Bluestein's chirp-z algorithm for
/// every other length, and the 2-D transform as rows then columns.

#include <complex>
#include <vector>

namespace gardner::aa {

/// The forward transform X_k = Σ_j x_j e^{-2πi·jk/n}, unnormalised, of one
/// length n >= 1, with its twiddles and chirp precomputed.  Thread-safe:
/// forward() is const and uses only its arguments.
class FFTPlan {
public:
    explicit FFTPlan(size_t n);
    size_t size() const { return m_n; }
    /// In place on x[0..n); `scratch` is resized as needed.
    void forward(std::complex<double>* x,
                 std::vector<std::complex<double>>& scratch) const;

private:
    void radix2(std::complex<double>* a, bool inverse) const;

    size_t m_n = 1, m_m = 1; ///< length, and the power of two used
    std::vector<std::complex<double>> m_twiddle; ///< e^{-2πi k/m}, k < m/2
    std::vector<std::complex<double>> m_chirp;   ///< Bluestein: e^{-iπk²/n}
    std::vector<std::complex<double>> m_kernel;  ///< its conjugate, FFT'd
};

/// In place over a row-major `height` × `width` array, rows and columns
/// split over `threads` threads (0: every core).
void fft2d(std::vector<std::complex<double>>& x, int width, int height,
           int threads = 1);

} // namespace gardner::aa
