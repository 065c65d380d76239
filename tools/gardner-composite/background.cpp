// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "background.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace gardner::composite {

std::string
prepare_background(const BackgroundDesc& desc, const ColorPipeline& color,
                   int width, int height, Background& out)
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

    OIIO::ImageBuf src(desc.image);
    if (!src.read(0, 0, true, OIIO::TypeFloat))
        return "background.image: cannot read '" + desc.image
               + "': " + src.geterror();
    const OIIO::ImageSpec& spec = src.spec();

    // The colour space: declared, else the file's metadata.
    std::string from;
    if (!desc.colorspace.empty()) {
        from = color.resolve_colorspace(desc.colorspace);
        if (from.empty())
            return "background.colorspace: '" + desc.colorspace
                   + "' is not a colour space of the OpenColorIO config "
                   + color.config_description();
    } else {
        std::string meta = spec.get_string_attribute("oiio:ColorSpace");
        from             = meta.empty() ? "" : color.resolve_colorspace(meta);
        if (from.empty())
            return "background.colorspace: the image "
                   + (meta.empty() ? std::string("declares no colour space")
                                   : "declares '" + meta
                                         + "', which the config does not "
                                           "know")
                   + "; give one, e.g. \"sRGB - Texture\"";
    }

    // RGB(A) by name, else the first channel as grey.
    int r = spec.channelindex("R"), g = spec.channelindex("G"),
        b = spec.channelindex("B"), a = spec.alpha_channel;
    if (a < 0)
        a = spec.channelindex("A");
    if (r < 0 || g < 0 || b < 0)
        r = g = b = 0;
    OIIO::ImageBuf plate = src;
    if (spec.width != width || spec.height != height) {
        OIIO::ROI roi(0, width, 0, height, 0, 1, 0, spec.nchannels);
        plate = OIIO::ImageBufAlgo::resize(src, "", 0, roi);
        if (plate.has_error())
            return "background.image: cannot resize '" + desc.image
                   + "': " + plate.geterror();
    }
    const size_t n = size_t(width) * height;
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
    std::string err = color.to_working(from, out.plate.data(), n, 4);
    if (!err.empty())
        return "background.colorspace: " + err;
    for (size_t k = 0; k < n; ++k)
        for (int c = 0; c < 3; ++c)
            out.plate[4 * k + c] *= out.plate[4 * k + 3];
    return {};
}

} // namespace gardner::composite
