// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "fft.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace gardner::aa {

Status
dft2d(const std::vector<float>& x, int width, int height,
      std::vector<std::complex<float>>& X, int threads)
{
    OIIO::ImageSpec spec(width, height, 1, OIIO::TypeDesc::FLOAT);
    // Wraps `x` without a copy; ImageBufAlgo::fft reads it only.
    OIIO::ImageBuf src(spec, const_cast<float*>(x.data()));
    OIIO::ImageBuf dst;
    if (!OIIO::ImageBufAlgo::fft(dst, src, {}, threads))
        return Status::error("ImageBufAlgo::fft: " + dst.geterror());
    // Two float channels, real and imaginary: std::complex<float>'s layout.
    X.resize(size_t(width) * height);
    if (!dst.get_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, 2),
                        OIIO::TypeDesc::FLOAT, X.data()))
        return Status::error("ImageBufAlgo::fft: " + dst.geterror());
    return {};
}

}  // namespace gardner::aa
