// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "background.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <new>

#include <sys/stat.h>

namespace gardner::composite {

namespace {

    /// The file `image` names, absolute, for messages: the scene reader
    /// has put the scene file's folder before a relative name, and what is
    /// still relative is the current folder's.  A `gardner:` name is
    /// itself.
    std::string tried_path(const std::string& image)
    {
        if (image.compare(0, 8, "gardner:") == 0)
            return image;
        std::error_code ec;
        std::filesystem::path p = std::filesystem::absolute(image, ec);
        return ec ? image : p.lexically_normal().string();
    }

    /// Why `image` could not be opened: the system's reason when no such
    /// file is there (OpenImageIO would repeat the name as given), else
    /// OpenImageIO's (a `gardner:` or REST name is no file).
    std::string open_error(const std::string& image)
    {
        std::string oiio_error = OIIO::geterror();
        struct stat st;
        if (image.compare(0, 8, "gardner:") != 0
            && image.find('?') == std::string::npos
            && stat(image.c_str(), &st) != 0)
            return std::strerror(errno);
        return oiio_error;
    }

}  // namespace

Status
prepare_background(const BackgroundDesc& desc, const ColorPipeline& color,
                   int width, int height, uint64_t max_source_bytes,
                   Background& out)
{
    out          = Background();
    out.kind     = desc.kind;
    out.zenith   = desc.zenith;
    out.horizon  = desc.horizon;
    out.exponent = desc.exponent;
    // Scene colours are in the working space; premultiply the colour.
    out.color = glm::dvec4(glm::dvec3(desc.color) * desc.color.a, desc.color.a);
    if (desc.kind != BackgroundDesc::Kind::Image)
        return {};

    // Read through ImageInput into a buffer allocated here, after the
    // size in the header has been checked against the memory limit:
    // ImageBuf::read() crashes when its own allocation fails.
    auto in = OIIO::ImageInput::open(desc.image);
    if (!in)
        return Status::error("background.image: cannot read '"
                             + tried_path(desc.image)
                             + "': " + open_error(desc.image));
    OIIO::ImageSpec spec  = in->spec();
    const uint64_t values = uint64_t(std::max(spec.width, 0))
                            * uint64_t(std::max(spec.height, 0))
                            * uint64_t(std::max(spec.depth, 1))
                            * uint64_t(std::max(spec.nchannels, 0));
    if (values == 0 || spec.deep)
        return Status::error(
            "background.image: '" + desc.image
            + "' has no pixels to read (expected a flat 2D image)");
    if (values > max_source_bytes / sizeof(float))
        return Status::error(
            "background.image: '" + desc.image + "' is "
            + std::to_string(spec.width) + "x" + std::to_string(spec.height)
            + " with " + std::to_string(spec.nchannels) + " channel(s), "
            + std::to_string(values * sizeof(float) >> 20)
            + " MiB as float, more than the "
            + std::to_string(max_source_bytes >> 20)
            + " MiB the memory limit leaves for it; use a smaller "
              "plate or raise the limit with --max-memory");
    std::unique_ptr<float[]> pixels(new (std::nothrow) float[values]);
    if (!pixels)
        return Status::error("background.image: '" + desc.image
                             + "': cannot allocate "
                             + std::to_string(values * sizeof(float) >> 20)
                             + " MiB for its pixels");
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeFloat, pixels.get()))
        return Status::error("background.image: cannot read '"
                             + tried_path(desc.image) + "': " + in->geterror());
    in->close();
    spec.set_format(OIIO::TypeFloat);
    OIIO::ImageBuf src(spec, pixels.get());  // wraps, does not copy

    // The colour space: declared, else the file's metadata.
    std::string from;
    if (!desc.colorspace.empty()) {
        from = color.resolve_colorspace(desc.colorspace);
        if (from.empty())
            return Status::error(
                "background.colorspace: '" + desc.colorspace
                + "' is not a colour space of the OpenColorIO config "
                + color.config_description());
    } else {
        std::string meta = spec.get_string_attribute("oiio:ColorSpace");
        from             = meta.empty() ? "" : color.resolve_colorspace(meta);
        if (from.empty())
            return Status::error(
                "background.colorspace: the image "
                + (meta.empty() ? std::string("declares no colour space")
                                : "declares '" + meta
                                      + "', which the config does not "
                                        "know")
                + "; give one, e.g. \"sRGB - Texture\"");
    }

    // RGB(A) by name, else the first channel as grey.
    int r = spec.channelindex("R"), g = spec.channelindex("G"),
        b = spec.channelindex("B"), a = spec.alpha_channel;
    if (a < 0)
        a = spec.channelindex("A");
    if (r < 0 || g < 0 || b < 0)
        r = g = b = 0;
    OIIO::ImageBuf resized;
    if (spec.width != width || spec.height != height) {
        OIIO::ROI roi(0, width, 0, height, 0, 1, 0, spec.nchannels);
        resized = OIIO::ImageBufAlgo::resize(src, "", 0, roi);
        if (resized.has_error())
            return Status::error("background.image: cannot resize '"
                                 + desc.image + "': " + resized.geterror());
    }
    const OIIO::ImageBuf& plate = resized.initialized() ? resized : src;
    const size_t n              = size_t(width) * height;
    out.plate.assign(n * 4, 0.0f);
    out.plate_width  = width;
    out.plate_height = height;
    std::vector<float> pixel(spec.nchannels);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            plate.getpixel(x + plate.xbegin(), y + plate.ybegin(), pixel.data(),
                           spec.nchannels);
            float* p    = &out.plate[(size_t(y) * width + x) * 4];
            float alpha = a >= 0 ? pixel[a] : 1.0f;
            // OpenImageIO hands over associated alpha; the colour transform
            // wants straight colour.
            float un = alpha > 0 && alpha < 1 ? 1 / alpha : 1.0f;
            p[0]     = pixel[r] * un;
            p[1]     = pixel[g] * un;
            p[2]     = pixel[b] * un;
            p[3]     = alpha;
        }
    if (Status s = color.to_working(from, out.plate.data(), n, 4); !s.ok())
        return s.prefixed("background.colorspace: ");
    // An inf or NaN in the plate (or made by its conversion) would spread
    // into every cloud pixel over it: refused, naming the first.
    for (size_t k = 0; k < n; ++k)
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(out.plate[4 * k + c]))
                return Status::error(
                    "background.image: '" + desc.image + "' at pixel ("
                    + std::to_string(k % size_t(width)) + ", "
                    + std::to_string(k / size_t(width))
                    + ") of the frame is not finite in the working space "
                      "(inf or NaN); expected finite colours");
    for (size_t k = 0; k < n; ++k)
        for (int c = 0; c < 3; ++c)
            out.plate[4 * k + c] *= out.plate[4 * k + 3];
    return {};
}

}  // namespace gardner::composite
