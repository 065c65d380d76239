// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The 2-D discrete Fourier transform the aliased-energy measurement
/// needs, by OpenImageIO's ImageBufAlgo::fft: any width and height (mixed
/// radix, a plain DFT for a large prime factor), in float.

#include "gardner/status.h"

#include <complex>
#include <string>
#include <vector>

namespace gardner::aa {

/// The unitary 2-D DFT of the real row-major `height` × `width` array `x`:
///   X[q][p] = Σ_{j,i} x[j][i] e^{-2πi (p·i/W + q·j/H)} / √(W·H),
/// W = width, H = height,
/// so that Σ|X|² = Σ|x|² (Parseval).  Row-major like `x`; frequency index
/// p is p - width for p > width/2, likewise q.  Rows and columns run on at
/// most `threads` threads (0: OpenImageIO's pool); the result does not
/// depend on it.  OpenImageIO's error if it fails.
Status
dft2d(const std::vector<float>& x, int width, int height,
      std::vector<std::complex<float>>& X, int threads);

}  // namespace gardner::aa
