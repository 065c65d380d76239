// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner_name.h"

#include "gardner/util/suggest.h"
#include "gardner/util/text.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/strutil.h>

#include <glm/geometric.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <utility>

namespace gardner {

namespace {

    using namespace key_ranges;

    /// `n` as the table's default text, kept for the program's life.
    const char* default_text(double n)
    {
        static std::deque<std::string> texts;
        return texts.emplace_back(format_number(n)).c_str();
    }

    KeyTable view_keys()
    {
        using T       = KeyType;
        const char* v = "view";
        const SkyCamera sky;  // view=sky's defaults (sky_view.h)
        return {
            // The plug-in's image and view keys (plugin.md), in the order the
            // metadata lists them.
            choice_key(v, "preset", "none", nullptr,
                       "a cloud type (presets.h), or `none`"),
            typed_key(v, "res", T::Size,
                      { 1, double(kMaxResolution), true, true }, "1024x1024",
                      nullptr, "W × H"),
            typed_key(
                v, "window", T::List, kAny, "0,0,W/H,1",
                "four numbers x0,y0,x1,y1 with x0 != x1, y0 != y1 and finite "
                "sides x1-x0, y1-y0",
                "plane view: the part of the plane"),
            choice_key(v, "view", "plane", "plane, sky", "what the image shows"),
            real_key(v, "camera_height", kAny, default_text(sky.camera_height),
                     nullptr, "sky view: the camera's Z"),
            real_key(v, "heading", kAny, default_text(sky.heading), kDegrees,
                     "sky view: 0 looks along +Y, 90 along +X"),
            real_key(v, "pitch", kPitch, default_text(sky.pitch), kDegrees,
                     "sky view: degrees above the horizon"),
            real_key(v, "roll", kAny, default_text(sky.roll), kDegrees,
                     "sky view: > 0 banks right"),
            real_key(v, "fov", kFov, default_text(sky.fov), kDegrees,
                     "sky view: vertical field of view"),
            real_key(v, "altitude", kAny, default_text(sky.altitude), nullptr,
                     "sky view: the plane Z = A"),
            typed_key(
                v, "channels", T::List, kAny, "T,TR",
                "a comma-separated list of distinct channels from T, TR, A, "
                "I, R, G, B, or 'rgba'",
                "the channels, in order"),
            choice_key(v, "type", "float", "float, half, uint16, uint8",
                       "the pixel type"),
            typed_key(v, "tile", T::Size,
                      { 1, double(kMaxTileSide), true, true }, "none", nullptr,
                      "`none` (scanlines) or the tile size"),
            typed_key(v, "mip", T::Bool, kAny, "0", nullptr,
                      "serve every MIP level"),
            typed_key(v, "tileable", T::Bool, kAny, "0", nullptr,
                      "wrap across the window"),
            typed_key(
                v, "sun", T::Vec3, kAny, "0,0,1",
                "three numbers x,y,z, not all 0: the direction towards the sun",
                "towards the light"),
            typed_key(v, "sun_color", T::Vec3, kNonNegative, "1,1,1",
                      "three numbers r,g,b, each >= 0", "the light's colour"),
        };
    }

    /// `WxH` with both sides in the key's range.
    Status parse_size(const KeyDesc& key, std::string_view value, int& w,
                      int& h)
    {
        const std::string expected = key.expected_text();
        size_t x                   = value.find('x');
        if (x == std::string_view::npos)
            return bad_value(key.name, value, "is not of the form WxH",
                             expected);
        int64_t iw = 0, ih = 0;
        Status why = parse_integer(value.substr(0, x), iw);
        if (why.ok())
            why = parse_integer(value.substr(x + 1), ih);
        if (!why.ok())
            return bad_value(key.name, value,
                             "has a side that " + why.message(), expected);
        if (!key.range.contains(double(iw)) || !key.range.contains(double(ih)))
            return bad_value(key.name, value, "is out of range", expected);
        w = int(iw);
        h = int(ih);
        return {};
    }

    Status parse_flag(const KeyDesc& key, std::string_view value, bool& out)
    {
        std::string_view t = trim(value);
        if (t == "0" || t == "1") {
            out = t == "1";
            return {};
        }
        return bad_value(key.name, value, "is not 0 or 1", key.expected_text());
    }

    Status parse_channels(const KeyDesc& key, std::string_view value,
                          std::vector<Channel>& out)
    {
        const std::string expected = key.expected_text();
        std::string_view t         = trim(value);
        if (t == "rgba") {
            out = { Channel::R, Channel::G, Channel::B, Channel::A };
            return {};
        }
        static const std::pair<const char*, Channel> names[]
            = { { "T", Channel::T }, { "TR", Channel::TR }, { "A", Channel::A },
                { "I", Channel::I }, { "R", Channel::R },   { "G", Channel::G },
                { "B", Channel::B } };
        std::vector<Channel> list;
        size_t start = 0;
        while (start <= t.size()) {
            size_t comma          = t.find(',', start);
            std::string_view item = trim(t.substr(start, comma - start));
            if (item.empty())
                return bad_value(key.name, value,
                                 t.empty() ? "is empty"
                                           : "has an empty channel name",
                                 expected);
            bool found = false;
            for (auto& n : names)
                if (item == n.first) {
                    for (Channel c : list)
                        if (c == n.second)
                            return bad_value(key.name, value,
                                             "repeats '" + std::string(item)
                                                 + "'",
                                             expected);
                    list.push_back(n.second);
                    found = true;
                }
            if (!found)
                return bad_value(key.name, value,
                                 "has the unknown channel '" + std::string(item)
                                     + "'",
                                 expected);
            if (comma == std::string_view::npos)
                break;
            start = comma + 1;
        }
        out = list;
        return {};
    }

    std::string unknown_key_message(std::string_view key,
                                    std::string_view value)
    {
        std::vector<std::string> names = key_names(view_key_table(), "view");
        for (const std::string& k : model_keys())
            names.push_back(k);
        std::string accepted;
        for (const std::string& k : names)
            accepted += (accepted.empty() ? "" : ", ") + k;
        return unknown_key_text(key,
                                " (in '" + std::string(key) + "="
                                    + std::string(value) + "')",
                                names, accepted);
    }

    /// Split the REST form: base, then `&`-separated pairs after the first `?`.
    /// Not OpenImageIO's Strutil::get_rest_arguments(), whose std::map keeps
    /// the last of a key given twice and sorts the pairs, and which refuses
    /// an empty pair without saying which: here pairs stay in order (so
    /// apply_keys() refuses a repeated key and reports the first bad pair as
    /// written), empty pairs are skipped as `::` is in the colon form, and
    /// keys and values are trimmed.  Neither decodes %-escapes.
    Status split_rest(std::string_view name, std::string& base,
                      std::vector<KeyValue>& pairs)
    {
        size_t q = name.find('?');
        base     = std::string(name.substr(0, q));
        if (q == std::string_view::npos)
            return {};
        for (std::string_view p :
             OIIO::Strutil::splitsv(name.substr(q + 1), "&")) {
            if (Status s = append_key_value(p, pairs); !s.ok())
                return s;
        }
        return {};
    }

    /// A pair of a name and where it was read: "FILE:LINE: " for a preset
    /// file's line, "" for the name itself; messages start with it.
    struct SourcedKey {
        KeyValue pair;
        std::string at;
        std::string file;  ///< the preset file's path; "" for the name's keys
    };

    std::vector<SourcedKey> from_name(const std::vector<KeyValue>& pairs)
    {
        std::vector<SourcedKey> keys;
        for (const KeyValue& kv : pairs)
            keys.push_back({ kv, std::string(), std::string() });
        return keys;
    }

    /// The UTF-8 byte-order mark, U+FEFF.
    constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

    /// The `key = value` lines of a preset file, appended to `out`.
    Status read_preset_lines(const std::string& path,
                             std::vector<SourcedKey>& out)
    {
        std::ifstream in(path);
        if (!in) {
            std::string why = errno ? std::strerror(errno) : "cannot be opened";
            return Status::error("cannot read preset file '" + path
                                 + "': " + why);
        }
        std::string line;
        int number = 0;
        while (std::getline(in, line)) {
            ++number;
            std::string_view l = line;
            // A UTF-8 byte-order mark, as some editors write, is not part of
            // the first key.
            if (number == 1 && l.substr(0, kUtf8Bom.size()) == kUtf8Bom)
                l.remove_prefix(kUtf8Bom.size());
            l = trim(l.substr(0, l.find('#')));
            if (l.empty())
                continue;
            size_t eq      = l.find('=');
            std::string at = path + ":" + std::to_string(number) + ": ";
            if (eq == std::string_view::npos || trim(l.substr(0, eq)).empty())
                return Status::error(at + "'" + std::string(l)
                                     + "' is not of the form key = value");
            out.push_back({ { std::string(trim(l.substr(0, eq))),
                              std::string(trim(l.substr(eq + 1))) },
                            at,
                            path });
        }
        if (in.bad())
            return Status::error("cannot read preset file '" + path + "'");
        return {};
    }

    /// The preset file a `.gardner` name names, with the absolute path it
    /// was looked for at when that is not the name itself (a relative name
    /// means a file in the working directory).
    Status read_named_preset(const std::string& base,
                             std::vector<SourcedKey>& out)
    {
        auto at = [&base]() {
            if (OIIO::Filesystem::path_is_absolute(base))
                return "'" + base + "'";
            return "'" + base + "' (" + OIIO::Filesystem::current_path() + "/"
                   + base + ")";
        };
        if (!OIIO::Filesystem::exists(base))
            return Status::error(
                "cannot read preset file " + at()
                + ": no such file (a name ending in .gardner, with or "
                  "without ?key=value pairs, names a preset file; a "
                  "texture without a file is gardner:key=value:...)");
        if (!OIIO::Filesystem::is_regular(base))
            return Status::error("cannot read preset file " + at()
                                 + ": not a regular file");
        return read_preset_lines(base, out);
    }

    /// Apply `keys` in order, except the cloud type: `preset` goes first,
    /// wherever it stands, so that every other key overrides its keys.
    Status apply_keys(ImageRequest& r, const std::vector<SourcedKey>& keys)
    {
        // One rule for names, preset files and scenes: a key given twice in
        // one place is refused, as it would silently keep one of two values.
        // A name's key over a preset file's (`p.gardner?seed=4`) overrides it:
        // the two come from different places.
        for (size_t i = 0; i < keys.size(); ++i)
            for (size_t j = 0; j < i; ++j)
                if (keys[j].pair.key == keys[i].pair.key
                    && keys[j].file == keys[i].file
                    && keys[i].pair.key != "preset")
                    return Status::error(
                        keys[i].at + "key '" + keys[i].pair.key
                        + "' is given twice ('" + keys[j].pair.value + "' and '"
                        + keys[i].pair.value
                        + "'); each key may appear once in "
                        + (keys[i].file.empty() ? "a name" : "a preset file"));
        const SourcedKey* preset = nullptr;
        for (const SourcedKey& k : keys) {
            if (k.pair.key != "preset")
                continue;
            if (preset)
                return bad_value("preset", k.pair.value,
                                 "is a second cloud type (the name "
                                 "already gives '"
                                     + preset->pair.value + "')",
                                 "one preset per name")
                    .prefixed(k.at);
            preset = &k;
        }
        if (preset) {
            Status err = apply_key(r, "preset", preset->pair.value);
            if (!err.ok())
                return err.prefixed(preset->at);
        }
        for (const SourcedKey& k : keys) {
            if (&k == preset)
                continue;
            Status err = apply_key(r, k.pair.key, k.pair.value);
            if (!err.ok())
                return err.prefixed(k.at);
        }
        return {};
    }

    /// How each view key (the key table's section "view") is set; its range
    /// and what it accepts are its entry's.
    struct ViewKeyReader {
        const char* name;
        Status (*set)(ImageRequest& r, const KeyDesc& key,
                      std::string_view value);
    };

    Status set_preset(ImageRequest& r, const KeyDesc& key,
                      std::string_view value)
    {
        std::string_view t = trim(value);
        if (t == "none") {
            r.preset = nullptr;
            return {};
        }
        const CloudPreset* p = find_cloud_preset(t);
        if (!p)
            return bad_value(key.name, value, "is not a cloud type",
                             "one of " + cloud_preset_names() + ", or 'none'");
        Status err = apply_cloud_preset(*p, true, r.model);
        if (!err.ok())  // a table entry that does not parse: a bug
            return err.prefixed("key 'preset': cloud type '"
                                + std::string(p->name) + "': ");
        r.preset       = p;
        r.sky.altitude = p->altitude;
        return {};
    }

    Status set_window(ImageRequest& r, const KeyDesc& key,
                      std::string_view value)
    {
        const std::string expected = key.expected_text();
        double v[4];
        if (Status why = parse_numbers(value, 4, v); !why.ok())
            return bad_value(key.name, value, why.message(), expected);
        if (v[0] == v[2] || v[1] == v[3])
            return bad_value(key.name, value, "is empty", expected);
        // Each corner is finite, but a side like 1e308 - -1e308 is not: the
        // footprint |x1-x0|/W would be inf and every pixel NaN.
        if (!std::isfinite(v[2] - v[0]) || !std::isfinite(v[3] - v[1]))
            return bad_value(key.name, value, "is too large", expected);
        r.window = Window { v[0], v[1], v[2], v[3] };
        return {};
    }

    Status set_view(ImageRequest& r, const KeyDesc& key, std::string_view value)
    {
        std::string_view t = trim(value);
        if (t == "plane" || t == "sky") {
            r.view = t == "sky" ? View::Sky : View::Plane;
            return {};
        }
        return bad_value(key.name, value, "is not a view", key.expected_text());
    }

    Status set_type(ImageRequest& r, const KeyDesc& key, std::string_view value)
    {
        static const std::pair<const char*, PixelType> types[]
            = { { "float", PixelType::Float },
                { "half", PixelType::Half },
                { "uint16", PixelType::UInt16 },
                { "uint8", PixelType::UInt8 } };
        for (auto& t : types)
            if (trim(value) == t.first) {
                r.type = t.second;
                return {};
            }
        return bad_value(key.name, value, "is not a supported type",
                         key.expected_text());
    }

    Status set_tile(ImageRequest& r, const KeyDesc& key, std::string_view value)
    {
        // `none`, as resolved() writes scanlines, so its keys read back.
        if (trim(value) == "none") {
            r.tile_width = r.tile_height = 0;
            return {};
        }
        return parse_size(key, value, r.tile_width, r.tile_height);
    }

    Status set_sun(ImageRequest& r, const KeyDesc& key, std::string_view value)
    {
        const std::string expected = key.expected_text();
        double v[3];
        if (Status why = parse_numbers(value, 3, v); !why.ok())
            return bad_value(key.name, value, why.message(), expected);
        glm::dvec3 s(v[0], v[1], v[2]);
        if (!(glm::length(s) > 0))
            return bad_value(key.name, value, "is zero", expected);
        r.sun = glm::normalize(s);
        return {};
    }

    Status set_sun_color(ImageRequest& r, const KeyDesc& key,
                         std::string_view value)
    {
        const std::string expected = key.expected_text();
        double v[3];
        if (Status why = parse_numbers(value, 3, v); !why.ok())
            return bad_value(key.name, value, why.message(), expected);
        for (double c : v)
            if (!key.range.contains(c))
                return bad_value(key.name, value, "is out of range", expected);
        r.sun_color = glm::dvec3(v[0], v[1], v[2]);
        return {};
    }

    const std::vector<ViewKeyReader>& view_key_readers()
    {
        using K                                         = const KeyDesc&;
        using V                                         = std::string_view;
        static const std::vector<ViewKeyReader> readers = {
            { "preset", set_preset },
            { "res", [](ImageRequest& r, K k,
                        V v) { return parse_size(k, v, r.width, r.height); } },
            { "window", set_window },
            { "view", set_view },
            { "camera_height",
              [](ImageRequest& r, K k, V v) {
                  return set_number(k, v, r.sky.camera_height);
              } },
            { "heading", [](ImageRequest& r, K k,
                            V v) { return set_number(k, v, r.sky.heading); } },
            { "pitch", [](ImageRequest& r, K k,
                          V v) { return set_number(k, v, r.sky.pitch); } },
            { "roll", [](ImageRequest& r, K k,
                         V v) { return set_number(k, v, r.sky.roll); } },
            { "fov", [](ImageRequest& r, K k,
                        V v) { return set_number(k, v, r.sky.fov); } },
            { "altitude", [](ImageRequest& r, K k,
                             V v) { return set_number(k, v, r.sky.altitude); } },
            { "channels", [](ImageRequest& r, K k,
                             V v) { return parse_channels(k, v, r.channels); } },
            { "type", set_type },
            { "tile", set_tile },
            { "mip", [](ImageRequest& r, K k,
                        V v) { return parse_flag(k, v, r.mip); } },
            { "tileable", [](ImageRequest& r, K k,
                             V v) { return parse_flag(k, v, r.tileable); } },
            { "sun", set_sun },
            { "sun_color", set_sun_color },
        };
        return readers;
    }

}  // namespace



const char*
channel_name(Channel c)
{
    switch (c) {
    case Channel::T: return "T";
    case Channel::TR: return "TR";
    case Channel::A: return "A";
    case Channel::I: return "I";
    case Channel::R: return "R";
    case Channel::G: return "G";
    case Channel::B: return "B";
    }
    return "T";
}



Window
ImageRequest::resolved_window() const
{
    if (window)
        return *window;
    // A cloud type's window is `extent` high, with model.md §8's square pixels.
    double side = preset ? preset->extent : 1.0;
    return { 0, 0, side * double(width) / double(height), side };
}



bool
ImageRequest::has_channel(Channel c) const
{
    for (Channel k : channels)
        if (k == c)
            return true;
    return false;
}



std::vector<KeyValue>
ImageRequest::resolved() const
{
    static const char* const type_names[] = { "float", "half", "uint16",
                                              "uint8" };
    Window w                              = resolved_window();
    std::vector<KeyValue> kv;
    // First, as it is applied first: every key after it overrides it, and
    // every model key is listed, so reading these keys back as a name
    // gives the same image.
    kv.push_back({ "preset", preset ? std::string(preset->name) : "none" });
    kv.push_back(
        { "res", std::to_string(width) + "x" + std::to_string(height) });
    kv.push_back({ "window", format_number(w.x0) + "," + format_number(w.y0)
                                 + "," + format_number(w.x1) + ","
                                 + format_number(w.y1) });
    kv.push_back({ "view", view == View::Sky ? "sky" : "plane" });
    if (view == View::Sky) {
        kv.push_back({ "camera_height", format_number(sky.camera_height) });
        kv.push_back({ "heading", format_number(sky.heading) });
        kv.push_back({ "pitch", format_number(sky.pitch) });
        kv.push_back({ "roll", format_number(sky.roll) });
        kv.push_back({ "fov", format_number(sky.fov) });
        kv.push_back({ "altitude", format_number(sky.altitude) });
    }
    std::string ch;
    for (Channel c : channels)
        ch += (ch.empty() ? "" : ",") + std::string(channel_name(c));
    kv.push_back({ "channels", ch });
    kv.push_back({ "type", type_names[int(type)] });
    kv.push_back({ "tile", tile_width ? std::to_string(tile_width) + "x"
                                            + std::to_string(tile_height)
                                      : std::string("none") });
    kv.push_back({ "mip", mip ? "1" : "0" });
    kv.push_back({ "tileable", tileable ? "1" : "0" });
    kv.push_back({ "sun", format_vec3(sun) });
    kv.push_back({ "sun_color", format_vec3(sun_color) });
    for (auto& p : param_strings(model))
        kv.push_back({ p.first, p.second });
    return kv;
}



bool
is_gardner_name(std::string_view name)
{
    if (name.substr(0, kNamePrefix.size()) == kNamePrefix
        || name == kFormatName)
        return true;
    return OIIO::Strutil::ends_with(name.substr(0, name.find('?')), kExtension);
}



const KeyTable&
view_key_table()
{
    return registered_key_table(kViewKeys, view_keys);
}

Status
apply_key(ImageRequest& r, std::string_view key, std::string_view value)
{
    if (is_model_key(key))
        return set_param(r.model, key, value);
    const KeyDesc* desc = find_key(view_key_table(), "view", key);
    for (const ViewKeyReader& reader : view_key_readers())
        if (desc && key == reader.name)
            return reader.set(r, *desc, value);
    return Status::error(unknown_key_message(key, value));
}



Status
read_preset_file(const std::string& path, ImageRequest& request)
{
    std::vector<SourcedKey> keys;
    Status err = read_preset_lines(path, keys);
    if (err.ok())
        err = apply_keys(request, keys);
    if (err.ok())
        request.preset_file = path;
    return err;
}



Status
finish_request(ImageRequest& r)
{
    bool colour = r.has_channel(Channel::R) || r.has_channel(Channel::G)
                  || r.has_channel(Channel::B);
    if (colour && !r.has_channel(Channel::A)) {
        std::string list;
        for (Channel c : r.channels)
            list += (list.empty() ? "" : ",") + std::string(channel_name(c));
        return bad_value("channels", list, "has colour without 'A'",
                         "'A' in the list too: R, G and B are "
                         "premultiplied by opacity");
    }
    if (r.view == View::Sky && r.sky.camera_height == r.sky.altitude)
        return Status::error(
            "key 'camera_height': the camera lies in the sky plane "
            "(camera_height = altitude); expected a height other than "
            + format_number(r.sky.altitude));
    // The ray parameter to the plane is (altitude - camera_height) / d.z: a
    // difference that overflows would make every hit inf.
    if (r.view == View::Sky
        && !std::isfinite(r.sky.altitude - r.sky.camera_height))
        return Status::error(
            "key 'camera_height': the distance to the sky plane "
            "(altitude - camera_height) is not finite; expected heights "
            "closer than 1.7e308");
    // An accepted value never yields a non-finite pixel: the plane view's
    // texture coordinates (the window's corners, offset and wind·time
    // added) times the highest frequency fx·lacunarity^(n-1) must stay
    // finite, or eq. 4's sines are of inf.
    if (r.view == View::Plane) {
        const TextureParams& tp = r.model.texture;
        const int n             = tp.terms == 0 ? kAutoMaxTerms : tp.terms;
        double f_max            = std::max(tp.fx, tp.fy)
                       * std::pow(tp.lacunarity, double(n - 1));
        Window w     = r.resolved_window();
        double reach = std::max(std::max(std::fabs(w.x0), std::fabs(w.x1)),
                                std::max(std::fabs(w.y0), std::fabs(w.y1)));
        glm::dvec3 s = tp.offset + tp.wind * tp.time;
        reach += std::max(std::fabs(s.x), std::fabs(s.y));
        if (std::isfinite(f_max) && std::isfinite(reach)
            && !std::isfinite(reach * f_max))
            return Status::error(
                "key 'window': the texture coordinates (window, offset "
                "and wind·time, up to "
                + format_number(reach)
                + ") times the highest frequency fx·lacunarity^(n-1) ("
                + format_number(f_max)
                + ") are not finite; expected a product below 1.8e308");
    }
    if (r.tileable) {
        if (r.view != View::Plane)
            return Status::error(
                "key 'tileable': a tileable texture needs view=plane");
        // Every sinusoid of eq. 3-6 must complete whole cycles across the
        // window, the half-frequency phase terms PX_i, PY_i included:
        // fx·|x1-x0|/2 a whole number >= 1, and a whole lacunarity.
        Window w          = r.resolved_window();
        TextureParams& tp = r.model.texture;
        auto round_base   = [](double f, double span) {
            double n = std::max(1.0, std::round(f * span / 2));
            return 2 * n / span;
        };
        double fx = round_base(tp.fx, std::fabs(w.x1 - w.x0));
        double fy = round_base(tp.fy, std::fabs(w.y1 - w.y0));
        // A window far narrower than a cycle rounds the base frequency up
        // to 2/span, which overflows for spans below about 1e-308.
        if (!std::isfinite(fx) || !std::isfinite(fy))
            return Status::error(
                "key 'tileable': the window is too small to tile (a "
                "whole cycle across it needs an infinite frequency); "
                "expected a wider window");
        tp.fx         = fx;
        tp.fy         = fy;
        tp.lacunarity = std::max(2.0, std::round(tp.lacunarity));
    }
    return {};
}



Status
parse_gardner_name(std::string_view name, ImageRequest& request)
{
    Status err;
    if (name == kFormatName) {
        // The default texture, as `gardner:` (gardner_name.h, kFormatName).
    } else if (name.substr(0, kNamePrefix.size()) == kNamePrefix) {
        std::vector<KeyValue> pairs;
        err = split_key_values(name.substr(kNamePrefix.size()), pairs);
        if (err.ok())
            err = apply_keys(request, from_name(pairs));
    } else if (is_gardner_name(name)) {
        std::string base;
        std::vector<KeyValue> pairs;
        err = split_rest(name, base, pairs);
        // The part before `?` names a preset file, as any file name names a
        // file, whose lines the REST pairs then override.  A missing one is
        // an error naming the path tried, never the default texture: the
        // same name must not mean two things in two folders.  A texture
        // that no file holds is named `gardner:...`.
        std::vector<SourcedKey> keys;
        if (err.ok())
            err = read_named_preset(base, keys);
        if (err.ok()) {
            for (SourcedKey& k : from_name(pairs))
                keys.push_back(std::move(k));
            err = apply_keys(request, keys);
        }
        if (err.ok())
            request.preset_file = base;
    } else {
        return Status::error(
            "'" + std::string(name)
            + "' is not a Gardner name (gardner, gardner:... or "
              "*.gardner)");
    }
    if (err.ok())
        err = finish_request(request);
    return err;
}

}  // namespace gardner
