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

#include "gardner/scene/render.h"
#include "gardner/status.h"

#include <OpenImageIO/paramlist.h>

#include <string>
#include <vector>

namespace gardner::composite {

using namespace gardner::scene;  // the scene library, which the tool fronts

/// EXR compression names, as oiiotool spells them, optionally with a zlib
/// level (`zip:4`); returns whether `name` is one.
bool
is_exr_compression(const std::string& name);

/// The far depth written for `Z` where a ray meets nothing (the model's
/// +inf, model.md §9), unless --far-depth says otherwise: finite, so that
/// a filter (`oiiotool --resize`, a blur) mixing it with real depths gives
/// a large depth and not inf - inf = NaN, and 1e10 world units, beyond any
/// scene distance (coordinates are meaningful to 1e5, model.md §3) with room
/// for a filter's sums and squares in float (3.4e38).
constexpr float kDefaultFarDepth = 1e10f;

/// Standard OpenEXR header attributes besides the metadata list.
struct ExrHeaderExtras {
    /// worldToCamera and worldToNDC (Imath row-vector 4x4, p' = p·M), when
    /// `camera` is set.
    bool camera               = false;
    float world_to_camera[16] = {};
    float world_to_ndc[16]    = {};
    /// framesPerSecond (a rational) when > 0: sequences only.
    double fps = 0;
    /// chromaticities (red, green, blue, white xy) when set.
    bool has_chromaticities = false;
    float chromaticities[8] = {};
};

class ExrImage {
public:
    /// `names` in pixel order; "Z" is always float, the others half when
    /// `half`, else float.  The pixels are the data window `data` of a
    /// `full_width` × `full_height` frame (the display window): a part of a
    /// frame keeps its place, and `oiiotool --paste` puts parts together.
    ExrImage(const PixelRect& data, int full_width, int full_height,
             std::vector<std::string> names, bool half,
             float far_depth = kDefaultFarDepth);

    /// Store row `j` of the frame (data width × names floats).  Distinct
    /// rows may be stored from different threads at once.  A `Z` of +inf
    /// (nothing hit) is stored as the far depth.
    void store_row(int j, const float* row);

    /// Write the image to `path`.  `metadata` becomes header attributes
    /// (strings, integers and floats), `extras` the standard attributes.
    /// OK, or the reason.
    Status write(const std::string& path, const std::string& compression,
                 const OIIO::ParamValueList& metadata,
                 const ExrHeaderExtras& extras) const;

private:
    PixelRect m_data;
    int m_width, m_height;  ///< of the data window
    int m_full_width, m_full_height;
    std::vector<std::string> m_names;
    std::vector<bool> m_half;      ///< per channel
    std::vector<size_t> m_offset;  ///< per channel, bytes into a pixel
    size_t m_pixel_bytes = 0;
    int m_z              = -1;  ///< the channel index of Z, or -1
    float m_far_depth;
    PixelBuffer m_storage;  ///< the file's layout, in float units
};

}  // namespace gardner::composite
