// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Colour through OpenColorIO: which config (as every OCIO tool chooses it:
/// --colorconfig FILE, else $OCIO, else the config shipped with gardner,
/// tools/ocio/config.ocio, compiled in), the working space, and the
/// processors that bring background images into the working space and the
/// composite out to a display.

#include "gardner/status.h"

#include <memory>
#include <string>

namespace gardner::composite {

/// What the command line and the scene ask for; empty means "default".
/// Each name carries where it came from (`--view`, `color.view`) for
/// messages.
struct ColorSettings {
    std::string config_file;  ///< --colorconfig; empty: $OCIO or built-in
    std::string working_space, working_space_from;
    std::string display, display_from;
    std::string view, view_from;
    std::string look, look_from;
    /// Build the display transform (display, view and look are checked
    /// either way).
    bool display_outputs = true;
};

/// The working space when neither the scene nor the command line names one:
/// scene-linear Rec.709 primaries.
constexpr const char* kDefaultWorkingSpace = "Linear Rec.709 (sRGB)";

/// The text of tools/ocio/config.ocio, compiled in.
const std::string&
builtin_ocio_config_text();

class ColorPipeline {
public:
    /// Load the config and check every name against it: the pipeline, or
    /// the failure ("color.view: 'Filmic' is not a view of display 'sRGB -
    /// Display'; expected one of ...").
    static Expected<std::unique_ptr<ColorPipeline>>
    Create(const ColorSettings& settings);
    ~ColorPipeline();

    /// Where the config came from: a file name or "built-in".
    const std::string& config_description() const { return m_config_desc; }
    const std::string& working_space() const { return m_working; }
    const std::string& display() const { return m_display; }
    const std::string& view() const { return m_view; }
    const std::string& look() const { return m_look; }

    /// The working space's primaries and white point as CIE 1931 xy
    /// (red, green, blue, white: 8 numbers, OpenEXR's `chromaticities`),
    /// measured through the config: the images of the unit RGB vectors and
    /// of (1, 1, 1) in CIE XYZ.  A space whose transform to the scene
    /// reference adapts its white (a built-in transform named `_BFD` or
    /// `CAT`) is measured through the `cie_xyz_d65_interchange` role (its
    /// white is then D65); any other through the `aces_interchange` role,
    /// ACES2065-1, with the AP0 primaries and ACES white of SMPTE ST 2065-1.
    /// False when the config lacks the role it needs.
    bool chromaticities(float xy[8]) const;

    /// The canonical name of colour space `name` (aliases resolved), or an
    /// empty string when the config has none of that name.
    std::string resolve_colorspace(const std::string& name) const;

    /// Convert `npixels` straight (un-premultiplied) RGB triples, `stride`
    /// floats apart, from colour space `from` to the working space.
    /// OK, or the reason.
    Status to_working(const std::string& from, float* rgb, size_t npixels,
                      size_t stride) const;

    /// The display-referred image: premultiplied RGBA in the working space,
    /// in place, through look (if any), display and view.  Colour is
    /// un-premultiplied before the transform and premultiplied after, as
    /// `oiiotool --ociodisplay:unpremult=1` does (identical to plain
    /// `--ociodisplay` where alpha is 1).
    void to_display(float* rgba, size_t npixels) const;

private:
    ColorPipeline();
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    std::string m_config_desc, m_working, m_display, m_view, m_look;
};

}  // namespace gardner::composite
