// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/keys.h"

#include "gardner/util/text.h"

#include <charconv>
#include <cstdlib>

namespace gardner {

namespace {

    constexpr double kInf = HUGE_VAL;

    const Range kAny {};
    const Range kPositive { 0, kInf, false, true };
    const Range kNonNegative { 0, kInf, true, true };
    const Range kUnit { 0, 1, true, true };
    const Range kOpenUnit { 0, 1, false, false };
    const Range kAboveOne { 1, kInf, false, true };
    /// A camera's pitch (and the sun's elevation): straight down to straight up.
    const Range kPitch { -90, 90, true, true };
    /// A pinhole camera's vertical field of view.
    const Range kFov { 0, 180, false, false };
    /// The largest colour a scene may give: the largest half float, so that
    /// the composite stays finite in a half EXR and through the display
    /// transform.
    const Range kSceneColor { 0, 65504, true, true };

    constexpr const char* kDegrees = "a number of degrees";

    KeyDesc real(const char* section, const char* name, Range range,
                 const char* def, const char* noun, const char* description)
    {
        KeyDesc k { section, name, KeyType::Real, range, def };
        k.noun        = noun;
        k.description = description;
        return k;
    }

    KeyDesc typed(const char* section, const char* name, KeyType type,
                  Range range, const char* def, const char* expected,
                  const char* description)
    {
        KeyDesc k { section, name, type, range, def };
        k.expected    = expected;
        k.description = description;
        return k;
    }

    KeyDesc choice(const char* section, const char* name, const char* def,
                   const char* choices, const char* description)
    {
        KeyDesc k { section, name, KeyType::Enum, kAny, def };
        k.choices     = choices;
        k.description = description;
        return k;
    }

    KeyDesc with_expected(KeyDesc k, const char* expected)
    {
        k.expected = expected;
        return k;
    }

    KeyDesc with_note(KeyDesc k, const char* note)
    {
        k.note = note;
        return k;
    }

    std::vector<KeyDesc> build_table()
    {
        using T       = KeyType;
        const char* m = "model";
        const char* v = "view";
        const char* c = "camera";
        const char* a = "aa";
        return {
            // model.md §3-5: the texture function, its animation and filtering.
            typed(m, "terms", T::Int, { 1, 16, true, true }, "6",
                  "an integer from 1 to 16, or 'auto'",
                  "n, sine terms per series; `auto` (§5.4)"),
            real(m, "fx", kPositive, "1", nullptr,
                 "base frequency of term 1, cycles per unit"),
            real(m, "fy", kPositive, "1", nullptr,
                 "base frequency of term 1, cycles per unit"),
            real(m, "lacunarity", kAboveOne, "2", nullptr,
                 "frequency ratio of consecutive terms (eq. 4)"),
            real(m, "c1", kPositive, "1", nullptr,
                 "amplitude C1 of term 1 (eq. 5)"),
            real(m, "gain", kOpenUnit, "0.707", nullptr,
                 "amplitude ratio C(i+1)/C(i) (eq. 5)"),
            with_expected(real(m, "t0", kNonNegative, "auto", nullptr,
                               "contrast offset T0; `auto` = ΣC_i"),
                          "a number >= 0, or 'auto'"),
            real(m, "phase", kNonNegative, "π/2", nullptr,
                 "phase-shift amplitude (eq. 6)"),
            real(m, "zphase", kNonNegative, "π", nullptr,
                 "3-D phase-shift amplitude (eq. 7)"),
            typed(m, "seed", T::Int, kAny, "0", "a 64-bit integer",
                  "random phases; 0 is the paper's texture exactly"),
            typed(m, "offset", T::Vec3, kAny, "0,0,0", nullptr,
                  "translation of texture space"),
            real(m, "time", kAny, "0", nullptr, "seconds (§4)"),
            typed(m, "wind", T::Vec3, kAny, "0,0,0", nullptr,
                  "units per second (§4)"),
            real(m, "evolve", kAny, "0", nullptr, "radians per second (§4)"),
            choice(m, "aa", "box", "none, truncate, fade, box",
                   "weighting mode (§5.3)"),
            real(m, "aa_cutoff", kPositive, "1", nullptr,
                 "q, scales the cut-off (§5.3)"),
            with_expected(choice(m, "aa_phase", "filter",
                                 "filter, carson, sidebands",
                                 "filtering of the phase modulation (§5.2)"),
                          "filter, carson or sidebands (model.md §5.2)"),
            // model.md §6: shading, eq. 8.
            real(m, "ambient", kUnit, "0.5", nullptr, "ambient reflection"),
            real(m, "texmix", kUnit, "0.4", nullptr,
                 "fraction of texture shading"),
            real(m, "specmix", kUnit, "0.25", nullptr,
                 "fraction of specular reflection"),
            real(m, "shininess", kNonNegative, "8", nullptr,
                 "Phong exponent of Is"),
            typed(m, "color", T::Vec3, kNonNegative, "1,1,1", nullptr,
                  "linear RGB in the working colour space"),
            // model.md §7: translucency, eq. 9 and 11.
            real(m, "t1", kAny, "0.25", nullptr, "threshold T1"),
            real(m, "t2", kAny, "0.45", nullptr, "threshold T2 at the limb"),
            real(m, "d", kPositive, "0.25", nullptr,
                 "range D of T over which TR goes from 1 to 0"),
            real(m, "coverage", kUnit, "unset", nullptr,
                 "fraction of the plane not fully transparent; `unset`"),
            real(m, "aa_widen", kNonNegative, "12", nullptr,
                 "widening of the translucency ramp (§5.5)"),
            with_expected(choice(m, "aa_ramp", "widen", "expect, widen, none",
                                 "translucency of the filtered T (§5.5)"),
                          "expect, widen or none (model.md §5.5)"),

            // The plug-in's image and view keys (plugin.md), in the order the
            // metadata lists them.
            choice(v, "preset", "none", nullptr,
                   "a cloud type (presets.h), or `none`"),
            typed(v, "res", T::Size, { 1, 1 << 20, true, true }, "1024x1024",
                  nullptr, "W × H"),
            typed(v, "window", T::List, kAny, "0,0,W/H,1",
                  "four numbers x0,y0,x1,y1 with x0 != x1, y0 != y1 and finite "
                  "sides x1-x0, y1-y0",
                  "plane view: the part of the plane"),
            choice(v, "view", "plane", "plane, sky", "what the image shows"),
            real(v, "camera_height", kAny, "0", nullptr,
                 "sky view: the camera's Z"),
            real(v, "heading", kAny, "0", kDegrees,
                 "sky view: 0 looks along +Y, 90 along +X"),
            real(v, "pitch", kPitch, "15", kDegrees,
                 "sky view: degrees above the horizon"),
            real(v, "roll", kAny, "0", kDegrees, "sky view: > 0 banks right"),
            real(v, "fov", kFov, "60", kDegrees,
                 "sky view: vertical field of view"),
            real(v, "altitude", kAny, "10", nullptr,
                 "sky view: the plane Z = A"),
            typed(v, "channels", T::List, kAny, "T,TR",
                  "a comma-separated list of distinct channels from T, TR, A, "
                  "I, R, G, B, or 'rgba'",
                  "the channels, in order"),
            choice(v, "type", "float", "float, half, uint16, uint8",
                   "the pixel type"),
            typed(v, "tile", T::Size, { 1, 4096, true, true }, "none", nullptr,
                  "`none` (scanlines) or the tile size"),
            typed(v, "mip", T::Bool, kAny, "0", nullptr,
                  "serve every MIP level"),
            typed(v, "tileable", T::Bool, kAny, "0", nullptr,
                  "wrap across the window"),
            typed(
                v, "sun", T::Vec3, kAny, "0,0,1",
                "three numbers x,y,z, not all 0: the direction towards the sun",
                "towards the light"),
            typed(v, "sun_color", T::Vec3, kNonNegative, "1,1,1",
                  "three numbers r,g,b, each >= 0", "the light's colour"),

            // A scene's `camera` (compositor.md).
            typed(c, "position", T::Vec3, kAny, "required", nullptr,
                  "[x, y, z]"),
            typed(c, "look_at", T::Vec3, kAny, "", nullptr,
                  "the point looked at"),
            typed(c, "up", T::Vec3, kAny, "[0, 0, 1]", nullptr,
                  "with look_at: fixes the roll"),
            real(c, "heading", kAny, "0", kDegrees, "0 looks along +Y (north)"),
            real(c, "pitch", kPitch, "0", kDegrees, "> 0 looks up"),
            real(c, "roll", kAny, "0", kDegrees, "> 0 banks right"),
            real(c, "vfov", kFov, "50", kDegrees, "vertical field of view"),
            typed(c, "orthographic", T::Bool, kAny, "false", nullptr,
                  "true for parallel rays"),
            with_note(real(c, "view_height", kPositive, "", nullptr,
                           "orthographic only: the image's height"),
                      "world units"),
            typed(c, "resolution", T::Size, { 1, 65536, true, true },
                  "[1280, 720]", nullptr, "[width, height]"),

            // A scene's `sun`.
            typed("sun", "direction", T::Vec3, kAny, "—", nullptr,
                  "towards the sun, normalised"),
            real("sun", "azimuth", kAny, "0", kDegrees,
                 "as the camera's heading: 0 north = +Y, 90 east = +X"),
            real("sun", "elevation", kPitch, "45", kDegrees,
                 "above the horizon"),
            typed("sun", "color", T::Vec3, kNonNegative, "[1, 1, 1]", nullptr,
                  "[r, g, b], working space"),
            real("sun", "intensity", kNonNegative, "1", nullptr,
                 "multiplies color"),

            // A scene's `haze`, `background` and `background.gradient`.
            with_note(real("haze", "visibility", kPositive, "required",
                           "a distance", "the e-folding distance of haze"),
                      "world units; transmittance exp(-distance / visibility)"),
            typed("haze", "color", T::Vec3, kSceneColor, "the horizon's",
                  nullptr, "[r, g, b], working space"),
            typed("background", "color", T::List, kSceneColor, "", nullptr,
                  "[r, g, b] or [r, g, b, a]"),
            typed(
                "background", "gradient", T::List, kAny, "the default", nullptr,
                "{\"zenith\": [r,g,b], \"horizon\": [r,g,b], \"exponent\": e}"),
            typed("background", "image", T::String, kAny, "", nullptr,
                  "a plate: a file or a `gardner:` name"),
            typed("background", "colorspace", T::String, kAny, "", nullptr,
                  "the plate's colour space"),
            typed("background.gradient", "zenith", T::Vec3, kSceneColor,
                  "[0.045, 0.12, 0.40]", nullptr, "[r, g, b], working space"),
            typed("background.gradient", "horizon", T::Vec3, kSceneColor,
                  "[0.42, 0.55, 0.75]", nullptr, "[r, g, b], working space"),
            real("background.gradient", "exponent", kPositive, "0.5", nullptr,
                 "mix by max(0, dz)^exponent"),

            // A scene's `color`: the OpenColorIO names.
            typed("color", "working_space", T::String, kAny,
                  "Linear Rec.709 (sRGB)", nullptr, "the scene-linear space"),
            typed("color", "display", T::String, kAny, "", nullptr,
                  "for display-referred outputs"),
            typed("color", "view", T::String, kAny, "", nullptr,
                  "for display-referred outputs"),
            typed("color", "look", T::String, kAny, "none", nullptr,
                  "an OCIO look applied before the view"),

            // A scene's layers (their model keys are the model's above).
            typed("layer", "name", T::String, kAny, "required", nullptr,
                  "letters, digits, _ and -: prefixes the EXR channels"),
            choice("layer", "type", "",
                   "plane, ellipsoids, cluster, field, ground",
                   "what the layer is (a preset implies one)"),
            typed("layer", "preset", T::String, kAny, "", nullptr,
                  "a cloud type"),
            real("layer", "altitude", kAny, "", nullptr,
                 "plane: A of eq. 1; cluster, field: the cloud base"),
            real("layer", "shadow_density", kNonNegative, "0",
                 "an optical depth per world unit", "sun-ray optical depth"),
            typed("layer", "texture_rotation", T::List, kAny, "0", nullptr,
                  "degrees about Z, [x, y, z], or \"random\""),

            // A `cluster` layer's shape (model.md §10.3); a heaped preset's
            // shape replaces the defaults.
            typed("cluster", "position", T::List, kAny, "required",
                  "[x, y], the centre of the cloud's footprint",
                  "the centre of the footprint"),
            typed("cluster", "footprint", T::List, kPositive, "1000",
                  "a diameter > 0 or two, [x, y] (world units)",
                  "a diameter, or [x, y]"),
            real("cluster", "height", kPositive, "800", nullptr,
                 "from the base to the top"),
            typed("cluster", "count", T::Int, { 1, 4096, true, true }, "12",
                  nullptr, "ellipsoids"),
            real("cluster", "heading", kAny, "0", kDegrees,
                 "turns the footprint"),
            typed("cluster", "anvil", T::Bool, kAny, "false", nullptr,
                  "a flattened top, as a cumulonimbus has"),
            typed("cluster", "shape_seed", T::Int, kNonNegative, "the seed",
                  nullptr, "the layout's seed; default the texture's `seed`"),

            // A `field` layer: clusters scattered over a region (model.md
            // §10.4).
            typed("field", "region", T::List, kAny, "required",
                  "[x0, y0, x1, y1] with x0 < x1, y0 < y1 and coordinates "
                  "within +-1e9",
                  "the region the clusters cover"),
            real("field", "cover", kOpenUnit, "required",
                 "a fraction of the region",
                 "the fraction of the region under footprints"),
            typed("field", "sizes", T::List, kPositive, "[300, 3000]",
                  "[min, max] footprint diameters", "footprint diameters"),
            real("field", "size_exponent", kAny, "2", nullptr,
                 "footprint density ∝ D^-size_exponent"),
            real("field", "aspect", kPositive, "0.8", nullptr,
                 "height / footprint diameter"),
            real("field", "density", kPositive, "12", nullptr,
                 "ellipsoids per 1000 m of footprint"),
            typed("field", "anvil", T::Bool, kAny, "false", nullptr,
                  "a flattened top on every cluster"),
            typed("field", "shape_seed", T::Int, kNonNegative, "the seed",
                  nullptr, "the layout's seed; default the texture's `seed`"),

            // gardner-aa's scene keys (aa.md); the sky's are the plug-in's.
            real(a, "altitude", kAny, "2", nullptr, "the sky plane Z = A"),
            real(a, "camera_height", kAny, "0", nullptr, "the camera's Z"),
            real(a, "heading", kAny, "0", kDegrees, "as the plug-in's"),
            real(a, "pitch", kPitch, "10", kDegrees, "as the plug-in's"),
            real(a, "roll", kAny, "0", kDegrees, "as the plug-in's"),
            real(a, "fov", kFov, "40", kDegrees, "as the plug-in's"),
            real(a, "field_pitch", kPitch, "6", kDegrees,
                 "ellipsoids: the camera's pitch"),
            real(a, "field_fov", kFov, "40", kDegrees,
                 "ellipsoids: the field of view"),
            real(a, "step", kNonNegative, "0.01", nullptr,
                 "temporal frames: the camera's move per frame"),
        };
    }

}  // namespace

std::string
Range::text() const
{
    if (bounded_below() && bounded_above())
        return std::string("in ") + (lo_closed ? "[" : "(") + format_number(lo)
               + ", " + format_number(hi) + (hi_closed ? "]" : ")");
    if (bounded_below())
        return (lo_closed ? ">= " : "> ") + format_number(lo);
    if (bounded_above())
        return (hi_closed ? "<= " : "< ") + format_number(hi);
    return {};
}

std::string
KeyDesc::expected_text() const
{
    if (expected)
        return expected;
    std::string range_part = range.text();
    std::string s;
    switch (type) {
    case KeyType::Int:
        s = "an integer";
        if (!range_part.empty())
            s += " " + range_part;
        break;
    case KeyType::Real:
        s = noun ? noun : "a number";
        if (!range_part.empty())
            s += " " + range_part;
        break;
    case KeyType::Vec3:
        s = "three comma-separated numbers x,y,z";
        if (!range_part.empty())
            s += ", each a number " + range_part;
        break;
    case KeyType::Enum:
        s = std::string("one of ") + (choices ? choices : "");
        break;
    case KeyType::Bool: s = "0 or 1"; break;
    case KeyType::Size:
        s = "WxH with W and H integers from " + format_number(range.lo) + " to "
            + format_number(range.hi);
        break;
    case KeyType::String: s = "a non-empty string"; break;
    case KeyType::List: s = description; break;
    }
    if (note)
        s += std::string(" (") + note + ")";
    return s;
}

std::string
KeyDesc::range_text() const
{
    if ((type == KeyType::Int || type == KeyType::Size) && range.bounded_below()
        && range.bounded_above())
        return format_number(range.lo) + ".." + format_number(range.hi);
    std::string t = range.text();
    if (t.compare(0, 3, "in ") == 0)
        t.erase(0, 3);
    return t;
}

const std::vector<KeyDesc>&
key_table()
{
    static const std::vector<KeyDesc> table = build_table();
    return table;
}

const KeyDesc*
find_key(std::string_view section, std::string_view name)
{
    for (const KeyDesc& k : key_table())
        if (section == k.section && name == k.name)
            return &k;
    return nullptr;
}

std::vector<std::string>
key_names(std::string_view section)
{
    std::vector<std::string> names;
    for (const KeyDesc& k : key_table())
        if (section == k.section)
            names.emplace_back(k.name);
    return names;
}

std::string
refusal_text(std::string_view value, const Refusal& r)
{
    std::string m(value);
    m += ' ';
    m += r.reason;
    m += "; expected ";
    m += r.expected;
    return m;
}

std::string
key_message(std::string_view key, std::string_view value, const Refusal& r)
{
    std::string quoted = "'";
    quoted += value;
    quoted += "'";
    return "key '" + std::string(key) + "': " + refusal_text(quoted, r);
}

std::string
bad_value_message(std::string_view key, std::string_view value,
                  std::string_view reason, std::string_view expected)
{
    return key_message(key, value,
                       { std::string(reason), std::string(expected) });
}

std::string
parse_number(std::string_view text, double& out)
{
    std::string_view t = trim(text);
    if (!t.empty() && t.front() == '+')
        t.remove_prefix(1);
    double v  = 0;
    auto r    = std::from_chars(t.data(), t.data() + t.size(), v);
    bool full = r.ec == std::errc() && r.ptr == t.data() + t.size();
    // from_chars reports overflow and underflow alike: say which one (a
    // value like 1e-400 is not "too large").
    if (r.ec == std::errc::result_out_of_range)
        return std::fabs(std::strtod(std::string(t).c_str(), nullptr)) < 1
                   ? "is too small (below the smallest double)"
                   : "is too large";
    if (t.empty() || !full)
        return "is not a number";
    if (!std::isfinite(v))
        return "is not a finite number";
    out = v;
    return {};
}

std::string
parse_integer(std::string_view text, int64_t& out)
{
    std::string_view t = trim(text);
    if (!t.empty() && t.front() == '+')
        t.remove_prefix(1);
    int64_t v = 0;
    auto r    = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec == std::errc::result_out_of_range)
        return "is too large";
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
        return "is not an integer";
    out = v;
    return {};
}

std::string
parse_numbers(std::string_view text, int n, double* out)
{
    int count             = 0;
    std::string_view rest = text;
    while (true) {
        size_t comma          = rest.find(',');
        std::string_view item = rest.substr(0, comma);
        if (count < n) {
            std::string why = parse_number(item, out[count]);
            if (!why.empty())
                return "has a component that " + why;
        }
        ++count;
        if (comma == std::string_view::npos)
            break;
        rest.remove_prefix(comma + 1);
    }
    if (count != n)
        return "has " + std::to_string(count) + " component"
               + (count == 1 ? "" : "s");
    return {};
}

Refusal
check_number(const KeyDesc& key, double v)
{
    if (!std::isfinite(v))
        return { "is not a finite number", key.expected_text() };
    if (!key.range.contains(v))
        return { "is out of range", key.expected_text() };
    return {};
}

Refusal
parse_number(const KeyDesc& key, std::string_view text, double& out)
{
    double v        = 0;
    std::string why = parse_number(text, v);
    if (!why.empty())
        return { why, key.expected_text() };
    Refusal r = check_number(key, v);
    if (!r.refused())
        out = v;
    return r;
}

std::string
set_number(const KeyDesc& key, std::string_view text, double& out)
{
    Refusal r = parse_number(key, text, out);
    return r.refused() ? key_message(key.name, text, r) : std::string();
}

}  // namespace gardner
