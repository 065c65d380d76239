// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// What a Gardner name asks for.  Two forms name a texture, with the same
/// keys:
///   - `gardner:key=value:key=value...` (separators as in key_values.h),
///     which names no file;
///   - a preset file on disk, `cumulus.gardner` (`key = value` lines, `#`
///     comments), reached through the `.gardner` extension, and extended
///     by OpenImageIO's REST form: `cumulus.gardner?seed=4`.  The part
///     before `?` always names the file, as any file name does; a missing
///     one is an error naming the path tried.
/// Model keys go to gardner::set_param(), the one parser of the model's
/// parameters; the keys that belong to the image (resolution, view,
/// channels, layout) are parsed here, once, for every form, and validated
/// against their entries in the key table (keys.h, section "view").
/// `preset=NAME` names a cloud type (presets.h): its keys are applied
/// first, wherever the key stands, so every other key of the name
/// overrides them.  A key given twice in a name, or twice in a preset
/// file, is refused (as in scene files); a REST key overrides the same key
/// of the preset file it extends.  A preset file may start with a UTF-8
/// byte-order mark.

#include "gardner/key_values.h"
#include "gardner/keys.h"
#include "gardner/params.h"
#include "gardner/plane_view.h"
#include "gardner/presets.h"
#include "gardner/sky_view.h"

#include <glm/vec3.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gardner {

/// The prefix that names a Gardner pseudo-file.
constexpr std::string_view kNamePrefix = "gardner:";
/// The extension of the REST form and of preset files.
constexpr std::string_view kExtension = ".gardner";
/// OpenImageIO's name of the format.  A host given this bare name gets the
/// plug-in's reader from ImageInput::create() without any valid_file() or
/// open() check (a name without an extension is taken for a format name),
/// and oiiotool then reads it as a procedural image; so it is a name too,
/// of the default texture, as `gardner:` is.
constexpr std::string_view kFormatName = "gardner";

/// The largest `res` side (the key table's range of `res`).  With at most 7
/// channels of 4 bytes this keeps every byte count of an image, a level or
/// a scanline far inside 64 bits.
constexpr int kMaxResolution = 1 << 20;
/// The largest `tile` side (the key table's range of `tile`).
constexpr int kMaxTileSide = 4096;

enum class View { Plane, Sky };
enum class Channel { T, TR, A, I, R, G, B };
enum class PixelType { Float, Half, UInt16, UInt8 };

/// The plug-in's image and view keys (plugin.md), registered with the key
/// table (keys.h): the `view` section, in the order the metadata lists them.
const KeyTable&
view_key_table();


struct ImageRequest {
    ModelParams model;
    int width  = 1024;  ///< `res=WxH`
    int height = 1024;
    /// Unset: 0,0,W/H,1 (model.md §8), or with a cloud type
    /// 0,0,extent·W/H,extent.
    std::optional<Window> window;
    View view = View::Plane;
    SkyCamera sky;
    std::vector<Channel> channels { Channel::T, Channel::TR };
    PixelType type  = PixelType::Float;
    int tile_width  = 0;  ///< 0: scanlines
    int tile_height = 0;
    bool mip        = false;
    bool tileable   = false;
    glm::dvec3 sun { 0.0, 0.0, 1.0 };  ///< unit, towards the sun
    glm::dvec3 sun_color { 1.0 };
    /// The cloud type, `preset=NAME` (presets.h); null for `preset=none`,
    /// the default.  It sets the model keys (heaped types' with their
    /// plane_keys), `sky.altitude` and the default window.
    const CloudPreset* preset = nullptr;
    std::string preset_file;  ///< the preset file read, if any

    /// The window in force: the one given, or the default (see `window`).
    Window resolved_window() const;
    /// Every key of the request, resolved, as (key, value) text in a fixed
    /// order: what the metadata shows and what the fingerprint hashes.
    std::vector<KeyValue> resolved() const;
    bool has_channel(Channel c) const;
};

/// True for names of the plug-in's forms: `gardner:...`, the bare
/// `gardner` (kFormatName), or a name whose part before any `?` ends with
/// `.gardner`.  Says nothing of their keys.
bool
is_gardner_name(std::string_view name);

/// Parse a name of any of the forms, reading the preset file when
/// there is one, then check the request as a whole: OK, or a message
/// naming the key (or the preset file and line), the value and what is
/// accepted.
Status
parse_gardner_name(std::string_view name, ImageRequest& request);

/// Set one key, image key or model key.  The one place a key's text is
/// read, for every name form and preset files.  `preset` sets the cloud
/// type's model keys and sky-view altitude over what is already set, so
/// callers give it first (parse_gardner_name() and read_preset_file() do).
Status
apply_key(ImageRequest& request, std::string_view key, std::string_view value);

/// Read `key = value` lines from a preset file into `request`, a `preset`
/// line first.
Status
read_preset_file(const std::string& path, ImageRequest& request);

/// The checks that span keys (R, G, B need A; tileable needs the plane
/// view), and the `tileable` rounding of frequencies.  parse_gardner_name()
/// calls it last.
Status
finish_request(ImageRequest& request);

const char*
channel_name(Channel c);

}  // namespace gardner
