// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// The key table (keys.h): every bounded key is accepted at its closed
/// ends and refused just outside with the table's message, by the reader
/// that reads it (set_param().message(), the plug-in's names, the scene reader), and
/// a key read in two places is refused in the same words.

#include "gardner/scene/json_reader.h"
#include "gardner/scene/scene.h"
#include "gardner_name.h"

#include "gardner/keys.h"
#include "gardner/params.h"
#include "gardner/util/text.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace gardner;

namespace {

/// A scene whose `section` has key `name` = `value` (JSON text), with what
/// else that section needs to be read; the path the reader names.
std::string
scene_with(const KeyDesc& k, const std::string& value, std::string& path)
{
    const std::string s = k.section, n = k.name;
    std::string camera = R"("position": [0, 0, 0], "look_at": [0, 10, 0])";
    std::string layer  = R"({"name": "s", "type": "plane", "altitude": 100})";
    std::string extra;
    path = s + "." + n;
    if (s == "camera") {
        if (n == "heading" || n == "pitch" || n == "roll")
            camera = R"("position": [0, 0, 0], ")" + n + "\": " + value;
        else if (n == "view_height")
            camera += R"(, "orthographic": true, "view_height": )" + value;
        else
            camera += ", \"" + n + "\": " + value;
    } else if (s == "sun") {
        extra = R"(, "sun": {")" + n + "\": " + value + "}";
    } else if (s == "haze") {
        extra = R"(, "haze": {")" + n + "\": " + value + "}";
    } else if (s == "background.gradient") {
        extra = R"(, "background": {"gradient": {")" + n + "\": " + value
                + "}}";
    } else if (s == "layer") {
        layer
            = R"({"name": "e", "type": "ellipsoids", ")" + n + "\": " + value
              + R"(, "ellipsoids": [{"center": [0, 10, 0], "radii": [1, 1, 1]}]})";
        path = "layers[0]." + n;
    } else if (s == "cluster") {
        layer = R"({"name": "c", "type": "cluster", "position": [0, 3000],
            "altitude": 1000, ")"
                + n + "\": " + value + "}";
        path = "layers[0]." + n;
    } else if (s == "field") {
        layer = R"({"name": "f", "type": "field", "altitude": 1000,
            "region": [-3000, 3000, 3000, 9000])"
                + std::string(n == "cover" ? "" : R"(, "cover": 0.2)") + ", \""
                + n + "\": " + value + "}";
        path = "layers[0]." + n;
    } else if (s == "model") {
        layer = R"({"name": "s", "type": "plane", "altitude": 100, ")" + n
                + "\": " + value + "}";
        path = "layers[0]." + n;
    }
    return "{\"camera\": {" + camera + "}" + extra + ", \"layers\": [" + layer
           + "]}";
}

std::string
scene_error(const KeyDesc& k, double v, std::string& path, std::string& json)
{
    // The shortest text of v, and the JSON value it reads as, shown as the
    // scene reader shows it.
    std::string text = format_number(v);
    json             = scene::Json::parse(text).dump();
    scene::Scene scene;
    return scene::parse_scene(scene_with(k, text, path), "", scene).message();
}

std::string
name_error(const KeyDesc& k, const std::string& text)
{
    ImageRequest r;
    return apply_key(r, k.name, text).message();
}

bool
read_by_scene(const KeyDesc& k)
{
    const std::string s = k.section;
    return k.type == KeyType::Real
           && (s == "camera" || s == "sun" || s == "haze"
               || s == "background.gradient" || s == "layer" || s == "model")
           && std::string(k.name) != "altitude";
}

/// A number of a cluster or a field: its refusals are probed one by one,
/// its accepted ends by hand (an end accepted by the key may still make no
/// cloud: a cover of 1e-300).
bool
read_by_shape(const KeyDesc& k)
{
    const std::string s = k.section;
    return (s == "cluster" || s == "field")
           && (k.type == KeyType::Real || k.type == KeyType::Int)
           && std::string(k.name) != "shape_seed";
}

bool
read_by_name(const KeyDesc& k)
{
    const std::string s = k.section;
    return (s == "model" || s == "view")
           && (k.type == KeyType::Real || k.type == KeyType::Int);
}

/// The values just inside and just outside each bounded end of `k`.
struct Probe {
    double value;
    bool accepted;
};

std::vector<Probe>
probes(const KeyDesc& k)
{
    std::vector<Probe> p;
    const Range& r = k.range;
    bool whole     = k.type == KeyType::Int;
    if (r.bounded_below()) {
        double out = whole ? r.lo - 1 : std::nextafter(r.lo, -HUGE_VAL);
        double in  = whole ? r.lo : std::nextafter(r.lo, HUGE_VAL);
        p.push_back({ r.lo, r.lo_closed });
        p.push_back({ r.lo_closed ? out : in, !r.lo_closed });
    }
    if (r.bounded_above()) {
        double out = whole ? r.hi + 1 : std::nextafter(r.hi, HUGE_VAL);
        double in  = whole ? r.hi : std::nextafter(r.hi, -HUGE_VAL);
        p.push_back({ r.hi, r.hi_closed });
        p.push_back({ r.hi_closed ? out : in, !r.hi_closed });
    }
    return p;
}

}  // namespace

TEST_CASE("Keys: every key has a unique name in its section and a default",
          "[keys]")
{
    const auto& table = key_table();
    for (size_t i = 0; i < table.size(); ++i) {
        INFO(table[i].section << "." << table[i].name);
        CHECK(std::string(table[i].description) != "");
        CHECK(!table[i].expected_text().empty());
        for (size_t j = 0; j < i; ++j)
            CHECK_FALSE((std::string(table[i].section) == table[j].section
                         && std::string(table[i].name) == table[j].name));
    }
}

TEST_CASE("Keys: the model keys are the table's model section", "[keys]")
{
    CHECK(key_names("model") == model_keys());
    // Each default the table states is the one the model starts from.
    for (auto& [name, text] : param_strings(ModelParams())) {
        INFO(name);
        const KeyDesc* k = find_key("model", name);
        REQUIRE(k);
        std::string def = k->default_value;
        double want;
        if (def == "π/2")
            CHECK(text == format_number(1.57079632679489661923));
        else if (def == "π")
            CHECK(text == format_number(3.14159265358979323846));
        else if (k->type == KeyType::Real
                 && parse_number(def, want).message().empty())
            CHECK(text == format_number(want));
        else
            CHECK(text == def);
    }
}

TEST_CASE("Keys: the plug-in's keys and limits are the table's", "[keys]")
{
    ImageRequest r;
    std::vector<std::string> names;
    for (const KeyValue& kv : r.resolved())
        if (!is_model_key(kv.key))
            names.push_back(kv.key);
    // resolved() lists the sky camera only for view=sky.
    ImageRequest sky;
    REQUIRE(apply_key(sky, "view", "sky").message() == "");
    std::vector<std::string> sky_names;
    for (const KeyValue& kv : sky.resolved())
        if (!is_model_key(kv.key))
            sky_names.push_back(kv.key);
    CHECK(sky_names == key_names("view"));
    CHECK(find_key("view", "res")->range.hi == kMaxResolution);
    CHECK(find_key("view", "tile")->range.hi == kMaxTileSide);
    // Each default the table states is the request's own.
    for (const KeyValue& kv : sky.resolved()) {
        // `view` is sky here, and `window` follows from `res`.
        if (is_model_key(kv.key) || kv.key == "window" || kv.key == "view")
            continue;
        INFO(kv.key);
        std::string def = find_key("view", kv.key)->default_value;
        CHECK(kv.value == def);
    }
}

TEST_CASE("Keys: every bounded key is accepted at its ends and refused "
          "just outside, in the table's words",
          "[keys]")
{
    int checked = 0;
    for (const KeyDesc& k : key_table()) {
        if (read_by_name(k)) {
            for (const Probe& p : probes(k)) {
                std::string text = k.type == KeyType::Int
                                       ? std::to_string(int64_t(p.value))
                                       : format_number(p.value);
                INFO(k.section << "." << k.name << "=" << text);
                std::string err = name_error(k, text);
                if (p.accepted)
                    CHECK(err == "");
                else
                    CHECK(err
                          == "key '" + std::string(k.name) + "': '" + text
                                 + "' is out of range; expected "
                                 + k.expected_text());
                ++checked;
            }
        }
        if (read_by_scene(k)) {
            for (const Probe& p : probes(k)) {
                std::string path, json;
                std::string err = scene_error(k, p.value, path, json);
                INFO(k.section << "." << k.name << " = " << json);
                if (p.accepted)
                    CHECK(err == "");
                else
                    CHECK(err
                          == path + ": " + json + " is out of range; expected "
                                 + k.expected_text());
                ++checked;
            }
        }
        if (read_by_shape(k)) {
            for (const Probe& p : probes(k)) {
                if (p.accepted)
                    continue;
                std::string path, json;
                std::string err = scene_error(k, p.value, path, json);
                INFO(k.section << "." << k.name << " = " << json);
                CHECK(err
                      == path + ": " + json + " is out of range; expected "
                             + k.expected_text());
                ++checked;
            }
        }
    }
    CHECK(checked > 100);
}

TEST_CASE("Keys: a cluster's count and a field's cover at and beyond their "
          "ends",
          "[keys]")
{
    std::string path, json;
    const KeyDesc& count = *find_key("cluster", "count");
    CHECK(count.expected_text() == "an integer in [1, 4096]");
    CHECK(scene_error(count, 1, path, json) == "");
    CHECK(scene_error(count, 4096, path, json) == "");
    CHECK(scene_error(count, 0, path, json)
          == "layers[0].count: 0 is out of range; expected an integer in "
             "[1, 4096]");
    CHECK(scene_error(count, 4097, path, json)
          == "layers[0].count: 4097 is out of range; expected an integer in "
             "[1, 4096]");
    CHECK(scene_error(count, 2.5, path, json)
          == "layers[0].count: 2.5 is not an integer; expected an integer in "
             "[1, 4096]");

    const KeyDesc& cover = *find_key("field", "cover");
    CHECK(cover.expected_text() == "a fraction of the region in (0, 1)");
    CHECK(scene_error(cover, 0.01, path, json) == "");
    CHECK(scene_error(cover, 0.6, path, json) == "");
    CHECK(scene_error(cover, 0, path, json)
          == "layers[0].cover: 0 is out of range; expected a fraction of the "
             "region in (0, 1)");
    CHECK(scene_error(cover, 1, path, json)
          == "layers[0].cover: 1 is out of range; expected a fraction of the "
             "region in (0, 1)");
    CHECK(scene_error(cover, -0.5, path, json)
          == "layers[0].cover: -0.5 is out of range; expected a fraction of "
             "the region in (0, 1)");
    CHECK(scene_error(*find_key("field", "aspect"), 0, path, json)
          == "layers[0].aspect: 0 is out of range; expected a number > 0");

    // A seed is any unsigned 64-bit integer.
    const KeyDesc& seed = *find_key("cluster", "shape_seed");
    CHECK(scene_error(seed, 0, path, json) == "");
    scene::Scene scene;
    CHECK(scene::parse_scene(scene_with(seed, "18446744073709551615", path), "",
                             scene)
              .message()
          == "");
    CHECK(scene_error(seed, -1, path, json)
          == "layers[0].shape_seed: -1 is out of range; expected an integer "
             ">= 0");
}

TEST_CASE("Keys: sizes are accepted at their ends and refused outside",
          "[keys]")
{
    for (const char* name : { "res", "tile" }) {
        const KeyDesc& k = *find_key("view", name);
        std::string lo   = format_number(k.range.lo),
                    hi   = format_number(k.range.hi);
        std::string over = format_number(k.range.hi + 1);
        INFO(name);
        CHECK(name_error(k, lo + "x" + hi) == "");
        CHECK(name_error(k, hi + "x" + lo) == "");
        CHECK(
            name_error(k, "0x" + lo)
            == bad_value(name, "0x" + lo, "is out of range", k.expected_text())
                   .message());
        CHECK(name_error(k, lo + "x" + over)
              == bad_value(name, lo + "x" + over, "is out of range",
                           k.expected_text())
                     .message());
    }
    CHECK(find_key("view", "res")->expected_text()
          == "WxH with W and H integers from 1 to 1048576");
}

TEST_CASE("Keys: pitch is closed [-90, 90] in the scene as in the plug-in",
          "[keys]")
{
    const KeyDesc& scene_pitch = *find_key("camera", "pitch");
    const KeyDesc& name_pitch  = *find_key("view", "pitch");
    std::string path, json;
    CHECK(scene_error(scene_pitch, 90, path, json) == "");
    CHECK(scene_error(scene_pitch, -90, path, json) == "");
    CHECK(name_error(name_pitch, "90") == "");
    CHECK(name_error(name_pitch, "-90") == "");
    CHECK(scene_error(scene_pitch, 95, path, json)
          == "camera.pitch: 95 is out of range; expected a number of degrees "
             "in [-90, 90]");
    CHECK(name_error(name_pitch, "95")
          == "key 'pitch': '95' is out of range; expected a number of "
             "degrees in [-90, 90]");
}

TEST_CASE("Keys: a key read by the plug-in and the scene reader is refused "
          "in the same words",
          "[keys]")
{
    // After WHERE and VALUE (`key 'pitch': '95'`, `camera.pitch: 95`), the
    // two messages are one text.
    auto tail = [](const std::string& m, const std::string& head) {
        REQUIRE(m.compare(0, head.size(), head) == 0);
        return m.substr(head.size());
    };
    std::string path, json;
    CHECK(tail(scene_error(*find_key("camera", "pitch"), 95, path, json),
               "camera.pitch: 95")
          == tail(name_error(*find_key("view", "pitch"), "95"),
                  "key 'pitch': '95'"));
    CHECK(tail(scene_error(*find_key("camera", "vfov"), 180, path, json),
               "camera.vfov: 180")
          == tail(name_error(*find_key("view", "fov"), "180"),
                  "key 'fov': '180'"));
    CHECK(tail(scene_error(*find_key("model", "gain"), 1.5, path, json),
               "layers[0].gain: 1.5")
          == tail(name_error(*find_key("model", "gain"), "1.5"),
                  "key 'gain': '1.5'"));
    // A word where a number belongs, and a mode that does not exist.
    scene::Scene scene;
    std::string word = scene_with(*find_key("camera", "pitch"), "\"up\"", path);
    CHECK(tail(scene::parse_scene(word, "", scene).message(),
               "camera.pitch: \"up\"")
          == tail(name_error(*find_key("view", "pitch"), "up"),
                  "key 'pitch': 'up'"));
    std::string mode = scene_with(*find_key("model", "aa"), "\"blur\"", path);
    CHECK(tail(scene::parse_scene(mode, "", scene).message(),
               "layers[0].aa: \"blur\"")
          == tail(name_error(*find_key("model", "aa"), "blur"),
                  "key 'aa': 'blur'"));
}

TEST_CASE("Keys: the scene's sections accept the table's keys", "[keys]")
{
    // An unknown key lists the section's keys of the table.
    scene::Scene scene;
    std::string err
        = scene::parse_scene(
              std::string(
                  R"({"camera": {"position": [0, 0, 0], "look_at": [0, 1, 0],
            "fov": 40}, "layers": [{"name": "s", "type": "plane",
            "altitude": 5}]})"),
              "", scene)
              .message();
    CHECK(err
          == "camera.fov: unknown key 'fov'; did you mean 'vfov'? Expected "
             "one of "
                 + scene::scene_key_list("camera"));
    CHECK(scene::scene_key_list("sun")
          == "direction, azimuth, elevation, color, intensity");
    // A cluster's and a field's: the layer's, then the type's own.
    std::string model;
    for (const std::string& name : model_keys())
        model += (model.empty() ? "" : ", ") + name;
    for (const char* type : { "cluster", "field" }) {
        INFO(type);
        const KeyDesc& k = *find_key(type, "anvil");
        std::string path;
        std::string text = scene_with(k, "false", path);
        text.replace(text.find("\"anvil\""), 7, "\"anvl\"");
        CHECK(scene::parse_scene(text, "", scene).message()
              == "layers[0].anvl: unknown key 'anvl'; did you mean 'anvil'? "
                 "Expected one of "
                     + scene::scene_key_list("layer") + ", "
                     + scene::scene_key_list(type) + ", or a model key ("
                     + model + ")");
    }
    CHECK(scene::scene_key_list("cluster")
          == "position, footprint, height, count, heading, anvil, "
             "shape_seed");
    CHECK(scene::scene_key_list("field")
          == "region, cover, sizes, size_exponent, aspect, density, anvil, "
             "shape_seed");
}
