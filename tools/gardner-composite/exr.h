// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The scene-linear multi-layer OpenEXR: assembled row by row, as the
/// render threads finish them, directly in the file's own pixel layout
/// (half colour, float Z), and written with OpenEXR, whose threads compress
/// it.  No full-size float copy of the image is ever made: on a machine
/// where touching fresh memory is dear, that copy and OpenImageIO's own
/// conversion buffer cost as much as the compression.

#include "render.h"

#include <OpenImageIO/paramlist.h>

#include <string>
#include <vector>

namespace gardner::composite {

/// EXR compression names, as oiiotool spells them, optionally with a zlib
/// level (`zip:4`); returns whether `name` is one.
bool is_exr_compression(const std::string& name);

class ExrImage {
public:
    /// `names` in pixel order; "Z" is always float, the others half when
    /// `half`, else float.  The pixels are the data window `data` of a
    /// `full_width` × `full_height` frame (the display window): a part of a
    /// frame keeps its place, and `oiiotool --paste` puts parts together.
    ExrImage(const PixelRect& data, int full_width, int full_height,
             std::vector<std::string> names, bool half);

    /// Store row `j` of the frame (data width × names floats).  Distinct
    /// rows may be stored from different threads at once.
    void store_row(int j, const float* row);

    /// Write the image to `path`.  `metadata` becomes header attributes
    /// (strings, integers and floats); `working_space` names the
    /// chromaticities written for the spaces whose primaries are known.
    /// Returns an empty string or the reason.
    std::string write(const std::string& path, const std::string& compression,
                      const OIIO::ParamValueList& metadata,
                      const std::string& working_space) const;

private:
    PixelRect m_data;
    int m_width, m_height; ///< of the data window
    int m_full_width, m_full_height;
    std::vector<std::string> m_names;
    std::vector<bool> m_half;     ///< per channel
    std::vector<size_t> m_offset; ///< per channel, bytes into a pixel
    size_t m_pixel_bytes = 0;
    PixelBuffer m_storage; ///< the file's layout, in float units
};

} // namespace gardner::composite
