// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "exr.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/sysutil.h>

#include <cmath>
#include <cstring>
#include <exception>

namespace gardner::composite {

namespace {

    struct CompressionName {
        const char* name;
        Imf::Compression compression;
    };

    const CompressionName kCompressions[] = {
        { "none", Imf::NO_COMPRESSION },   { "rle", Imf::RLE_COMPRESSION },
        { "zips", Imf::ZIPS_COMPRESSION }, { "zip", Imf::ZIP_COMPRESSION },
        { "piz", Imf::PIZ_COMPRESSION },   { "pxr24", Imf::PXR24_COMPRESSION },
        { "b44", Imf::B44_COMPRESSION },   { "b44a", Imf::B44A_COMPRESSION },
        { "dwaa", Imf::DWAA_COMPRESSION }, { "dwab", Imf::DWAB_COMPRESSION },
    };

    /// `name` or `name:level` (zip and zips only, level 1..9); level 0 if none.
    bool parse_compression(const std::string& text, Imf::Compression& c,
                           int& level)
    {
        std::string name = text.substr(0, text.find(':'));
        level            = 0;
        if (name.size() < text.size()) {
            std::string l = text.substr(name.size() + 1);
            if ((name != "zip" && name != "zips") || l.size() != 1 || l[0] < '1'
                || l[0] > '9')
                return false;
            level = l[0] - '0';
        }
        for (const CompressionName& k : kCompressions)
            if (name == k.name) {
                c = k.compression;
                return true;
            }
        return false;
    }

}  // namespace

bool
is_exr_compression(const std::string& name)
{
    Imf::Compression c;
    int level;
    return parse_compression(name, c, level);
}

ExrImage::ExrImage(const PixelRect& data, int full_width, int full_height,
                   std::vector<std::string> names, bool half, float far_depth)
    : m_data(data)
    , m_width(data.x1 - data.x0)
    , m_height(data.y1 - data.y0)
    , m_full_width(full_width)
    , m_full_height(full_height)
    , m_names(std::move(names))
    , m_far_depth(far_depth)
{
    const int width = m_width, height = m_height;
    for (const std::string& n : m_names) {
        bool h = half && n != "Z";  // distances need float's digits
        if (n == "Z")
            m_z = int(m_half.size());
        m_half.push_back(h);
        m_offset.push_back(m_pixel_bytes);
        m_pixel_bytes += h ? sizeof(Imath::half) : sizeof(float);
    }
    size_t bytes = m_pixel_bytes * size_t(width) * height;
    m_storage.allocate((bytes + sizeof(float) - 1) / sizeof(float));
}

void
ExrImage::store_row(int j, const float* row)
{
    auto* dst = reinterpret_cast<unsigned char*>(m_storage.data())
                + size_t(j - m_data.y0) * m_width * m_pixel_bytes;
    const size_t nch = m_names.size();
    for (int i = 0; i < m_width; ++i, dst += m_pixel_bytes) {
        const float* src = row + size_t(i) * nch;
        for (size_t c = 0; c < nch; ++c) {
            if (m_half[c]) {
                Imath::half h(src[c]);  // round to nearest
                std::memcpy(dst + m_offset[c], &h, sizeof(h));
            } else {
                float v = src[c];
                if (int(c) == m_z && v == HUGE_VALF)
                    v = m_far_depth;
                std::memcpy(dst + m_offset[c], &v, sizeof(float));
            }
        }
    }
}

Status
ExrImage::write(const std::string& path, const std::string& compression,
                const OIIO::ParamValueList& metadata,
                const ExrHeaderExtras& extras) const
{
    Imf::Compression comp;
    int level;
    if (!parse_compression(compression, comp, level))
        return Status::error("unknown EXR compression '" + compression + "'");
    try {
        // OpenEXR's compression threads follow OpenImageIO's `threads`
        // attribute, which --threads sets (0: one per core).
        int threads = 0;
        OIIO::getattribute("threads", threads);
        if (threads <= 0)
            threads = int(OIIO::Sysutil::hardware_concurrency());
        if (Imf::globalThreadCount() != threads)
            Imf::setGlobalThreadCount(threads);
        Imath::Box2i display({ 0, 0 }, { m_full_width - 1, m_full_height - 1 });
        Imath::Box2i window({ m_data.x0, m_data.y0 },
                            { m_data.x1 - 1, m_data.y1 - 1 });
        Imf::Header header(display, window);
        header.compression() = comp;
        if (level > 0)
            header.zipCompressionLevel() = level;
        for (const OIIO::ParamValue& p : metadata) {
            std::string name = p.name().string();
            if (p.type() == OIIO::TypeString)
                header.insert(name, Imf::StringAttribute(p.get_string()));
            else if (p.type() == OIIO::TypeInt)
                header.insert(name, Imf::IntAttribute(p.get_int()));
            else if (p.type() == OIIO::TypeFloat)
                header.insert(name, Imf::FloatAttribute(p.get_float()));
        }
        if (extras.has_chromaticities) {
            const float* c = extras.chromaticities;
            Imf::addChromaticities(header, Imf::Chromaticities({ c[0], c[1] },
                                                               { c[2], c[3] },
                                                               { c[4], c[5] },
                                                               { c[6], c[7] }));
        }
        if (extras.camera) {
            auto m44 = [](const float* m) {
                return Imath::M44f(m[0], m[1], m[2], m[3], m[4], m[5], m[6],
                                   m[7], m[8], m[9], m[10], m[11], m[12], m[13],
                                   m[14], m[15]);
            };
            Imf::addWorldToCamera(header, m44(extras.world_to_camera));
            Imf::addWorldToNDC(header, m44(extras.world_to_ndc));
        }
        if (extras.fps > 0)
            Imf::addFramesPerSecond(header, Imf::Rational(extras.fps));

        Imf::FrameBuffer fb;
        // OpenEXR addresses pixel (x, y) of the data window at base +
        // x·xstride + y·ystride: the base is moved back by the window's
        // origin.
        const size_t ystride = m_pixel_bytes * m_width;
        char* base           = reinterpret_cast<char*>(
                         const_cast<float*>(m_storage.data()))
                     - ptrdiff_t(m_data.x0) * ptrdiff_t(m_pixel_bytes)
                     - ptrdiff_t(m_data.y0) * ptrdiff_t(ystride);
        for (size_t c = 0; c < m_names.size(); ++c) {
            Imf::PixelType t = m_half[c] ? Imf::HALF : Imf::FLOAT;
            header.channels().insert(m_names[c], Imf::Channel(t));
            fb.insert(m_names[c], Imf::Slice(t, base + m_offset[c],
                                             m_pixel_bytes, ystride));
        }
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(fb);
        file.writePixels(m_height);
    } catch (const std::exception& e) {
        return Status::error(e.what());
    }
    return {};
}

}  // namespace gardner::composite
