// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The scene file's keys (compositor.md), beside the reader that reads them
// (scene.cpp, cloud_layers.cpp through json_reader.h's scene_key()).

#include "gardner/scene/scene.h"

namespace gardner::scene {

namespace {

    using namespace key_ranges;

    /// The largest colour a scene may give: the largest half float, so that
    /// the composite stays finite in a half EXR and through the display
    /// transform.
    const Range kSceneColor { 0, 65504, true, true };

    KeyTable scene_keys()
    {
        using T       = KeyType;
        const char* c = "camera";
        return {
            // A scene's `camera` (compositor.md).
            typed_key(c, "position", T::Vec3, kAny, "required", nullptr,
                      "[x, y, z]"),
            typed_key(c, "look_at", T::Vec3, kAny, "", nullptr,
                      "the point looked at"),
            typed_key(c, "up", T::Vec3, kAny, "[0, 0, 1]", nullptr,
                      "with look_at: fixes the roll"),
            real_key(c, "heading", kAny, "0", kDegrees,
                     "0 looks along +Y (north)"),
            real_key(c, "pitch", kPitch, "0", kDegrees, "> 0 looks up"),
            real_key(c, "roll", kAny, "0", kDegrees, "> 0 banks right"),
            real_key(c, "vfov", kFov, "50", kDegrees, "vertical field of view"),
            typed_key(c, "orthographic", T::Bool, kAny, "false", nullptr,
                      "true for parallel rays"),
            with_note(real_key(c, "view_height", kPositive, "", nullptr,
                               "orthographic only: the image's height"),
                      "world units"),
            typed_key(c, "resolution", T::Size, { 1, 65536, true, true },
                      "[1280, 720]", nullptr, "[width, height]"),

            // A scene's `sun`.
            typed_key("sun", "direction", T::Vec3, kAny, "—", nullptr,
                      "towards the sun, normalised"),
            real_key("sun", "azimuth", kAny, "0", kDegrees,
                     "as the camera's heading: 0 north = +Y, 90 east = +X"),
            real_key("sun", "elevation", kPitch, "45", kDegrees,
                     "above the horizon"),
            typed_key("sun", "color", T::Vec3, kNonNegative, "[1, 1, 1]",
                      nullptr, "[r, g, b], working space"),
            real_key("sun", "intensity", kNonNegative, "1", nullptr,
                     "multiplies color"),

            // A scene's `haze`, `background` and `background.gradient`.
            with_note(real_key("haze", "visibility", kPositive, "required",
                               "a distance", "the e-folding distance of haze"),
                      "world units; transmittance exp(-distance / visibility)"),
            typed_key("haze", "color", T::Vec3, kSceneColor, "the horizon's",
                      nullptr, "[r, g, b], working space"),
            typed_key("background", "color", T::List, kSceneColor, "", nullptr,
                      "[r, g, b] or [r, g, b, a]"),
            typed_key(
                "background", "gradient", T::List, kAny, "the default", nullptr,
                "{\"zenith\": [r,g,b], \"horizon\": [r,g,b], \"exponent\": e}"),
            typed_key("background", "image", T::String, kAny, "", nullptr,
                      "a plate: a file or a `gardner:` name"),
            typed_key("background", "colorspace", T::String, kAny, "", nullptr,
                      "the plate's colour space"),
            typed_key("background.gradient", "zenith", T::Vec3, kSceneColor,
                      "[0.045, 0.12, 0.40]", nullptr,
                      "[r, g, b], working space"),
            typed_key("background.gradient", "horizon", T::Vec3, kSceneColor,
                      "[0.42, 0.55, 0.75]", nullptr,
                      "[r, g, b], working space"),
            real_key("background.gradient", "exponent", kPositive, "0.5",
                     nullptr, "mix by max(0, dz)^exponent"),

            // A scene's `color`: the OpenColorIO names.
            typed_key("color", "working_space", T::String, kAny,
                      "Linear Rec.709 (sRGB)", nullptr,
                      "the scene-linear space"),
            typed_key("color", "display", T::String, kAny, "", nullptr,
                      "for display-referred outputs"),
            typed_key("color", "view", T::String, kAny, "", nullptr,
                      "for display-referred outputs"),
            typed_key("color", "look", T::String, kAny, "none", nullptr,
                      "an OCIO look applied before the view"),

            // A scene's layers (their model keys are the model's above).
            typed_key("layer", "name", T::String, kAny, "required", nullptr,
                      "letters, digits, _ and -: prefixes the EXR channels"),
            choice_key("layer", "type", "",
                       "plane, ellipsoids, cluster, field, ground",
                       "what the layer is (a preset implies one)"),
            typed_key("layer", "preset", T::String, kAny, "", nullptr,
                      "a cloud type"),
            real_key("layer", "altitude", kAny, "", nullptr,
                     "plane: A of eq. 1; cluster, field: the cloud base"),
            real_key("layer", "shadow_density", kNonNegative,
                     "0; clusters, fields: 0.006 or the preset's",
                     "an optical depth per world unit",
                     "sun-ray optical depth"),
            choice_key("layer", "shadow_terms", "all", "all, direct",
                       "what the sun's transmittance dims: all of eq. 8's "
                       "sun share, or Id and Is only"),
            choice_key("layer", "shadow_sampling", "surface", "surface, depth",
                       "where the sun's path starts: over the mean free path "
                       "behind the surface, or at it"),
            typed_key("layer", "texture_rotation", T::List, kAny, "0", nullptr,
                      "degrees about Z, [x, y, z], or \"random\""),

            // A `ground` layer (model.md §10.11).
            typed_key("ground", "cloud_shadows", T::Bool, kAny, "true", nullptr,
                      "the clouds' shadows: the sunlight times the "
                      "translucency of each cloud the sun ray crosses"),

            // A `cluster` layer's shape (model.md §10.3); a heaped preset's
            // shape replaces the defaults.
            typed_key("cluster", "position", T::List, kAny, "required",
                      "[x, y], the centre of the cloud's footprint",
                      "the centre of the footprint"),
            typed_key("cluster", "footprint", T::List, kPositive, "1000",
                      "a diameter > 0 or two, [x, y] (world units)",
                      "a diameter, or [x, y]"),
            real_key("cluster", "height", kPositive, "800", nullptr,
                     "from the base to the top"),
            typed_key("cluster", "count", T::Int, { 1, 4096, true, true }, "12",
                      nullptr, "ellipsoids"),
            real_key("cluster", "heading", kAny, "0", kDegrees,
                     "turns the footprint"),
            typed_key("cluster", "anvil", T::Bool, kAny, "false", nullptr,
                      "a flattened top, as a cumulonimbus has"),
            typed_key("cluster", "shape_seed", T::Int, kNonNegative, "the seed",
                      nullptr,
                      "the layout's seed; default the texture's `seed`"),

            // A `field` layer: clusters scattered over a region (model.md
            // §10.4).
            typed_key("field", "region", T::List, kAny, "required",
                      "[x0, y0, x1, y1] with x0 < x1, y0 < y1 and coordinates "
                      "within +-1e9",
                      "the region the clusters cover"),
            real_key("field", "cover", kOpenUnit, "required",
                     "a fraction of the region",
                     "the fraction of the region under footprints"),
            typed_key("field", "sizes", T::List, kPositive, "[300, 3000]",
                      "[min, max] footprint diameters", "footprint diameters"),
            real_key("field", "size_exponent", kAny, "2", nullptr,
                     "footprint density ∝ D^-size_exponent"),
            real_key("field", "aspect", kPositive, "0.8", nullptr,
                     "height / footprint diameter"),
            real_key("field", "density", kPositive, "12", nullptr,
                     "ellipsoids per 1000 m of footprint"),
            typed_key("field", "anvil", T::Bool, kAny, "false", nullptr,
                      "a flattened top on every cluster"),
            typed_key("field", "shape_seed", T::Int, kNonNegative, "the seed",
                      nullptr,
                      "the layout's seed; default the texture's `seed`"),
        };
    }

}  // namespace

const KeyTable&
scene_key_table()
{
    return registered_key_table(kSceneKeys, scene_keys);
}

}  // namespace gardner::scene
