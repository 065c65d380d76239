// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "color.h"

#include <OpenColorIO/OpenColorIO.h>

#include <cstdlib>
#include <sstream>
#include <vector>

namespace OCIO = OCIO_NAMESPACE;

namespace gardner::composite {

struct ColorPipeline::Impl {
    OCIO::ConstConfigRcPtr config;
    OCIO::ConstCPUProcessorRcPtr display;
};

ColorPipeline::ColorPipeline()
    : m_impl(new Impl)
{
}
ColorPipeline::~ColorPipeline() = default;

namespace {

    std::string quoted_list(const std::vector<std::string>& items)
    {
        std::string s;
        for (const std::string& i : items)
            s += (s.empty() ? "'" : ", '") + i + "'";
        return s;
    }

    std::vector<std::string>
    colorspace_names(const OCIO::ConstConfigRcPtr& config)
    {
        std::vector<std::string> names;
        for (int i = 0; i < config->getNumColorSpaces(); ++i)
            names.emplace_back(config->getColorSpaceNameByIndex(i));
        return names;
    }

    /// Whether colour space `cs` can be the working space: scene-referred,
    /// not data, and linear: its encoding is `scene-linear`, or, in a config
    /// that gives no encodings, it is the config's scene_linear role.
    bool is_scene_linear(const OCIO::ConstConfigRcPtr& config,
                         const OCIO::ConstColorSpaceRcPtr& cs)
    {
        if (!cs || cs->isData()
            || cs->getReferenceSpaceType() != OCIO::REFERENCE_SPACE_SCENE)
            return false;
        std::string encoding = cs->getEncoding();
        if (!encoding.empty())
            return encoding == "scene-linear";
        OCIO::ConstColorSpaceRcPtr role = config->getColorSpace(
            OCIO::ROLE_SCENE_LINEAR);
        return role && std::string(role->getName()) == cs->getName();
    }

    std::vector<std::string>
    scene_linear_names(const OCIO::ConstConfigRcPtr& config)
    {
        std::vector<std::string> names;
        for (int i = 0; i < config->getNumColorSpaces(); ++i) {
            const char* name = config->getColorSpaceNameByIndex(i);
            if (is_scene_linear(config, config->getColorSpace(name)))
                names.emplace_back(name);
        }
        return names;
    }

    std::string where(const std::string& from, const char* fallback)
    {
        return from.empty() ? fallback : from;
    }

}  // namespace

Expected<std::unique_ptr<ColorPipeline>>
ColorPipeline::Create(const ColorSettings& s)
{
    std::unique_ptr<ColorPipeline> p(new ColorPipeline);
    try {
        // As every OCIO tool: --colorconfig, else $OCIO, else ours.
        const char* env = std::getenv("OCIO");
        if (!s.config_file.empty()) {
            p->m_config_desc  = s.config_file;
            p->m_impl->config = OCIO::Config::CreateFromFile(
                s.config_file.c_str());
        } else if (env && *env) {
            p->m_config_desc  = env;
            p->m_impl->config = OCIO::Config::CreateFromFile(env);
        } else {
            p->m_config_desc = "built-in (tools/ocio/config.ocio)";
            std::istringstream in(builtin_ocio_config_text());
            p->m_impl->config = OCIO::Config::CreateFromStream(in);
        }
    } catch (const OCIO::Exception& e) {
        std::string from = !s.config_file.empty() ? "--colorconfig" : "$OCIO";
        return Status::error(
            from + ": cannot load the OpenColorIO config: " + e.what());
    }
    const OCIO::ConstConfigRcPtr& config = p->m_impl->config;
    std::string cfg = " of the OpenColorIO config " + p->m_config_desc;

    // The working space: a scene colour space of the config.
    std::string ws      = s.working_space.empty() ? kDefaultWorkingSpace
                                                  : s.working_space;
    std::string ws_from = where(s.working_space_from, "color.working_space");
    OCIO::ConstColorSpaceRcPtr wcs = config->getColorSpace(ws.c_str());
    if (!wcs)
        return Status::error(ws_from + ": '" + ws + "' is not a colour space"
                             + cfg + "; expected one of "
                             + quoted_list(colorspace_names(config)));
    if (wcs->isData())
        return Status::error(ws_from + ": '" + ws
                             + "' is a data space; the working "
                               "space must hold colours");
    // Light adds and scales only in a scene-linear space (model.md §9's
    // composite); a display space would also label the EXR wrongly.
    if (!is_scene_linear(config, wcs)) {
        std::string kind     = wcs->getReferenceSpaceType()
                                   == OCIO::REFERENCE_SPACE_DISPLAY
                                   ? "a display-referred space"
                                   : "scene-referred but not linear";
        std::string encoding = wcs->getEncoding();
        if (!encoding.empty())
            kind += ", encoding " + encoding;
        std::vector<std::string> valid = scene_linear_names(config);
        return Status::error(
            ws_from + ": '" + ws + "' is " + kind
            + "; the working space must be scene-linear: "
            + (valid.empty() ? std::string("the config") + cfg + " has none"
                             : "one of " + quoted_list(valid)));
    }
    p->m_working = wcs->getName();

    // Display and view: the config's defaults unless named.
    std::string display = s.display.empty() ? config->getDefaultDisplay()
                                            : s.display;
    std::vector<std::string> displays;
    bool display_ok = false;
    for (int i = 0; i < config->getNumDisplays(); ++i) {
        displays.emplace_back(config->getDisplay(i));
        display_ok |= displays.back() == display;
    }
    if (!display_ok)
        return Status::error(where(s.display_from, "color.display") + ": '"
                             + display + "' is not a display" + cfg
                             + "; expected one of " + quoted_list(displays));
    std::string view = s.view.empty() ? config->getDefaultView(display.c_str())
                                      : s.view;
    std::vector<std::string> views;
    bool view_ok = false;
    for (int i = 0; i < config->getNumViews(display.c_str()); ++i) {
        views.emplace_back(config->getView(display.c_str(), i));
        view_ok |= views.back() == view;
    }
    if (!view_ok)
        return Status::error(where(s.view_from, "color.view") + ": '" + view
                             + "' is not a view of display '" + display + "'"
                             + cfg + "; expected one of " + quoted_list(views));
    p->m_display = display;
    p->m_view    = view;

    if (!s.look.empty() && !config->getLook(s.look.c_str())) {
        std::vector<std::string> looks;
        for (int i = 0; i < config->getNumLooks(); ++i)
            looks.emplace_back(config->getLookNameByIndex(i));
        return Status::error(where(s.look_from, "color.look") + ": '" + s.look
                             + "' is not a look" + cfg + "; expected one of "
                             + (looks.empty() ? "(none)" : quoted_list(looks)));
    }
    p->m_look = s.look;

    if (!s.display_outputs)
        return p;  // moved into the Expected (implicit move, C++17)
    try {
        // Look (in its process space, back to the working space), then
        // the display's view.
        OCIO::GroupTransformRcPtr group = OCIO::GroupTransform::Create();
        if (!p->m_look.empty()) {
            OCIO::LookTransformRcPtr look = OCIO::LookTransform::Create();
            look->setSrc(p->m_working.c_str());
            look->setDst(p->m_working.c_str());
            look->setLooks(p->m_look.c_str());
            group->appendTransform(look);
        }
        OCIO::DisplayViewTransformRcPtr dv
            = OCIO::DisplayViewTransform::Create();
        dv->setSrc(p->m_working.c_str());
        dv->setDisplay(display.c_str());
        dv->setView(view.c_str());
        group->appendTransform(dv);
        p->m_impl->display
            = config->getProcessor(group)->getDefaultCPUProcessor();
    } catch (const OCIO::Exception& e) {
        return Status::error(where(s.view_from, "color.view")
                             + ": cannot build the display transform: "
                             + e.what());
    }
    return p;
}

namespace {

    /// Whether `t` (a colour space's transform, groups searched) names a
    /// chromatic adaptation: OpenColorIO's built-in styles end in `_BFD`
    /// (Bradford) or name `CAT02`.
    bool adapts_white(const OCIO::ConstTransformRcPtr& t)
    {
        if (!t)
            return false;
        if (auto g = OCIO::DynamicPtrCast<const OCIO::GroupTransform>(t)) {
            for (int k = 0; k < g->getNumTransforms(); ++k)
                if (adapts_white(g->getTransform(k)))
                    return true;
            return false;
        }
        if (auto b = OCIO::DynamicPtrCast<const OCIO::BuiltinTransform>(t)) {
            std::string style = b->getStyle();
            return style.find("_BFD") != std::string::npos
                   || style.find("CAT") != std::string::npos;
        }
        return false;
    }

    /// CIE xy of XYZ.
    void xy_of(const double xyz[3], float* out)
    {
        double sum = xyz[0] + xyz[1] + xyz[2];
        out[0]     = float(xyz[0] / sum);
        out[1]     = float(xyz[1] / sum);
    }

    /// The matrix from linear RGB with primaries and white `xy` (8 numbers)
    /// to XYZ (the white at Y = 1): the columns are the primaries' XYZ scaled
    /// so that they sum to the white's.
    void rgb_to_xyz(const double xy[8], double m[3][3])
    {
        double p[3][3], w[3];
        for (int c = 0; c < 3; ++c) {
            double x = xy[2 * c], y = xy[2 * c + 1];
            p[0][c] = x / y, p[1][c] = 1, p[2][c] = (1 - x - y) / y;
        }
        w[0] = xy[6] / xy[7], w[1] = 1, w[2] = (1 - xy[6] - xy[7]) / xy[7];
        // Solve p·s = w (Cramer's rule).
        auto det = [](const double a[3][3]) {
            return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                   - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                   + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
        };
        const double d = det(p);
        double s[3];
        for (int c = 0; c < 3; ++c) {
            double q[3][3];
            for (int r = 0; r < 3; ++r)
                for (int k = 0; k < 3; ++k)
                    q[r][k] = k == c ? w[r] : p[r][k];
            s[c] = det(q) / d;
        }
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                m[r][c] = p[r][c] * s[c];
    }

}  // namespace

bool
ColorPipeline::chromaticities(float xy[8]) const
{
    const OCIO::ConstConfigRcPtr& config = m_impl->config;
    OCIO::ConstColorSpaceRcPtr cs = config->getColorSpace(m_working.c_str());
    if (!cs)
        return false;
    // A role's name is also the name of its colour space.
    const char* aces = config->hasRole("aces_interchange") ? "aces_interchange"
                                                           : nullptr;
    const char* xyz  = config->hasRole("cie_xyz_d65_interchange")
                           ? "cie_xyz_d65_interchange"
                           : nullptr;
    const bool adapted
        = adapts_white(cs->getTransform(OCIO::COLORSPACE_DIR_TO_REFERENCE))
          || adapts_white(
              cs->getTransform(OCIO::COLORSPACE_DIR_FROM_REFERENCE));
    const bool via_xyz = xyz && (adapted || !aces);
    if (!via_xyz && !aces)
        return false;
    // SMPTE ST 2065-1: the AP0 primaries and the ACES white.
    const double ap0[8] = { 0.7347, 0.2653, 0.0,     1.0,
                            0.0001, -0.077, 0.32168, 0.33767 };
    double ap0_to_xyz[3][3];
    rgb_to_xyz(ap0, ap0_to_xyz);
    try {
        OCIO::ConstCPUProcessorRcPtr p
            = config->getProcessor(m_working.c_str(), via_xyz ? xyz : aces)
                  ->getOptimizedCPUProcessor(OCIO::BIT_DEPTH_F32,
                                             OCIO::BIT_DEPTH_F32,
                                             OCIO::OPTIMIZATION_NONE);
        const double rgb[4][3]
            = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 1 } };
        for (int k = 0; k < 4; ++k) {
            float v[3] = { float(rgb[k][0]), float(rgb[k][1]),
                           float(rgb[k][2]) };
            p->applyRGB(v);
            double out[3];
            for (int r = 0; r < 3; ++r)
                out[r] = via_xyz
                             ? v[r]
                             : ap0_to_xyz[r][0] * v[0] + ap0_to_xyz[r][1] * v[1]
                                   + ap0_to_xyz[r][2] * v[2];
            xy_of(out, xy + 2 * k);
        }
    } catch (const OCIO::Exception&) {
        return false;
    }
    return true;
}

std::string
ColorPipeline::resolve_colorspace(const std::string& name) const
{
    OCIO::ConstColorSpaceRcPtr cs = m_impl->config->getColorSpace(name.c_str());
    return cs ? cs->getName() : std::string();
}

Status
ColorPipeline::to_working(const std::string& from, float* rgb, size_t npixels,
                          size_t stride) const
{
    if (npixels == 0)
        return {};
    try {
        auto cpu = m_impl->config->getProcessor(from.c_str(), m_working.c_str())
                       ->getDefaultCPUProcessor();
        OCIO::PackedImageDesc desc(rgb, long(npixels), 1, 3,
                                   OCIO::BIT_DEPTH_F32, sizeof(float),
                                   ptrdiff_t(stride * sizeof(float)),
                                   ptrdiff_t(npixels * stride * sizeof(float)));
        cpu->apply(desc);
    } catch (const OCIO::Exception& e) {
        return Status::error("cannot convert from '" + from + "' to '"
                             + m_working + "': " + e.what());
    }
    return {};
}

void
ColorPipeline::to_display(float* rgba, size_t npixels) const
{
    // Un-premultiply where 0 < alpha < 1; colour with alpha 0 is left as it
    // is (premultiplied black stays black).
    for (size_t i = 0; i < npixels; ++i) {
        float* p = rgba + 4 * i;
        if (p[3] > 0 && p[3] < 1)
            for (int c = 0; c < 3; ++c)
                p[c] /= p[3];
    }
    OCIO::PackedImageDesc desc(rgba, long(npixels), 1, 4);
    m_impl->display->apply(desc);
    for (size_t i = 0; i < npixels; ++i) {
        float* p = rgba + 4 * i;
        if (p[3] < 1)
            for (int c = 0; c < 3; ++c)
                p[c] *= p[3];
    }
}

}  // namespace gardner::composite
