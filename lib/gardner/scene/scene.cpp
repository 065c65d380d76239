// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/scene/scene.h"

#include "gardner/scene/cloud_layers.h"
#include "gardner/scene/json_reader.h"
#include "gardner/scene/keyframes.h"

#include "gardner/presets.h"
#include "gardner/util/math.h"
#include "gardner/util/suggest.h"
#include "gardner/util/text.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <map>
#include <set>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace gardner::scene {

namespace {


    /// The largest colour a scene may give (background, sun light): the
    /// largest half float, the key table's range of the scene's colours.
    double max_scene_color()
    {
        return scene_key("background.gradient", "zenith").range.hi;
    }

    /// How many numbers model key `key` takes: 3 for a vector (`color`,
    /// `wind`, `offset`: the defaults print as `x,y,z`), else 1.
    size_t model_key_arity(const std::string& key)
    {
        static const std::map<std::string, size_t> arity = [] {
            std::map<std::string, size_t> m;
            for (const auto& [k, text] : param_strings(ModelParams()))
                m[k] = size_t(std::count(text.begin(), text.end(), ',')) + 1;
            return m;
        }();
        auto it = arity.find(key);
        return it == arity.end() ? 1 : it->second;
    }

    /// The model keys as one comma-separated list, for "expected one of".
    std::string model_key_list()
    {
        std::string s;
        for (const std::string& k : model_keys())
            s += (s.empty() ? "" : ", ") + k;
        return s;
    }

    /// `names` as a list for "expected one of", with the model keys after
    /// them where `model` is set.
    std::string accepted_text(const std::vector<std::string>& names, bool model)
    {
        std::string s;
        for (const std::string& k : names)
            s += (s.empty() ? "" : ", ") + k;
        return model ? s + ", or a model key (" + model_key_list() + ")" : s;
    }

    /// The keys of the scene's top level.
    const std::vector<std::string>& top_key_names()
    {
        static const std::vector<std::string> names
            = { "camera", "sun", "background", "haze", "color", "layers" };
        return names;
    }

    /// The keys of an ellipsoid of an `ellipsoids` layer, besides the model
    /// keys.
    const std::vector<std::string>& ellipsoid_key_names()
    {
        static const std::vector<std::string> names
            = { "q", "center", "radii", "rotation", "texture_rotation" };
        return names;
    }

    /// The keys a layer of `type` reads besides the model keys; for a type
    /// that is none of the five, every layer key.
    std::vector<std::string> layer_key_names(const std::string& type)
    {
        if (type == "ground")
            return { "name", "type", "preset", "texture_rotation",
                     "cloud_shadows" };
        if (type == "plane")
            return { "name", "type", "preset", "altitude", "texture_rotation" };
        if (type == "ellipsoids")
            return { "name",
                     "type",
                     "preset",
                     "ellipsoids",
                     "shadow_density",
                     "shadow_terms",
                     "shadow_sampling",
                     "texture_rotation" };
        std::vector<std::string> names = key_names(scene_key_table(), "layer");
        for (const char* section : { "cluster", "field" })
            if (type.empty() || type == section)
                for (const std::string& k :
                     key_names(scene_key_table(), section))
                    if (std::find(names.begin(), names.end(), k) == names.end())
                        names.push_back(k);
        if (type != "cluster" && type != "field")
            names.push_back("ellipsoids");
        return names;
    }

    /// The type a layer will be read as: its `type`, else its preset's;
    /// empty when neither says (the reader refuses it).
    std::string layer_type_of(const Json& layer)
    {
        auto type = layer.find("type");
        if (type != layer.end())
            return type->is_string() ? type->get<std::string>() : "";
        auto name                 = layer.find("preset");
        const CloudPreset* preset = name != layer.end() && name->is_string()
                                        ? find_cloud_preset(
                                            name->get<std::string>())
                                        : nullptr;
        if (!preset)
            return "";
        return preset->form == CloudForm::Sheet ? "plane" : "cluster";
    }

    /// The values of `object` that are objects but a section (`gradient`):
    /// keyframed values (animation.h), which resolve_keyframes() has
    /// replaced when they have their `keyframes`.  One that is left with a
    /// key close to `keyframes` or `interpolation` is that key misspelt;
    /// any other is left to its reader, which expects a value there.
    void check_keyframe_names(const Json& object, const std::string& path)
    {
        static const std::vector<std::string> names = { "keyframes",
                                                        "interpolation" };
        if (!object.is_object())
            return;
        for (auto it = object.begin(); it != object.end(); ++it) {
            if (!it->is_object() || it.key() == "gradient")
                continue;
            for (auto k = it->begin(); k != it->end(); ++k)
                if (!closest_name(k.key(), names).empty())
                    throw SceneError(child_path(child_path(path, it.key()),
                                                k.key()),
                                     unknown_key_text(k.key(), "", names,
                                                      "keyframes, "
                                                      "interpolation"));
        }
    }

    /// The key names of a layer and of its ellipsoids.
    void check_layer_keys(const Json& layer, const std::string& path)
    {
        if (!layer.is_object())
            return;
        std::string type = layer_type_of(layer);
        if (type != "plane" && type != "ellipsoids" && type != "cluster"
            && type != "field" && type != "ground")
            type.clear();
        std::vector<std::string> names = layer_key_names(type);
        const std::string accepted     = accepted_text(names, true);
        for (const std::string& k : model_keys())
            names.push_back(k);
        // Keys the reader refuses in words of its own for these types.
        std::vector<std::string> also;
        if (type == "ground")
            also = { "altitude", "shadow_density", "shadow_terms",
                     "shadow_sampling" };
        else if (type == "plane")
            also = { "shadow_density", "shadow_terms", "shadow_sampling" };
        check_key_names(layer, path, names, accepted, also);
        check_keyframe_names(layer, path);
        auto e = layer.find("ellipsoids");
        if (type != "ellipsoids" || e == layer.end() || !e->is_array())
            return;
        std::vector<std::string> enames = ellipsoid_key_names();
        const std::string eaccepted     = accepted_text(enames, true);
        for (const std::string& k : model_keys())
            enames.push_back(k);
        const std::string epath = child_path(path, "ellipsoids");
        for (size_t i = 0; i < e->size(); ++i) {
            check_key_names((*e)[i], child_path(epath, i), enames, eaccepted);
            check_keyframe_names((*e)[i], child_path(epath, i));
        }
    }

    /// Every key name of the scene, of every section and layer, before any
    /// value is read: a misspelt key anywhere is reported before a value of
    /// the same object is missed for it, and before any layer generates its
    /// ellipsoids (a field can take seconds).
    void check_scene_keys(const Json& root)
    {
        check_key_names(root, "", top_key_names(),
                        accepted_text(top_key_names(), false));
        for (const char* section :
             { "camera", "sun", "background", "haze", "color" }) {
            auto it = root.find(section);
            if (it == root.end())
                continue;
            check_key_names(*it, section, key_names(scene_key_table(), section),
                            scene_key_list(section));
            check_keyframe_names(*it, section);
        }
        auto bg = root.find("background");
        if (bg != root.end() && bg->is_object() && bg->contains("gradient")) {
            check_key_names((*bg)["gradient"], "background.gradient",
                            key_names(scene_key_table(), "background.gradient"),
                            scene_key_list("background.gradient"));
            check_keyframe_names((*bg)["gradient"], "background.gradient");
        }
        auto layers = root.find("layers");
        if (layers != root.end() && layers->is_array())
            for (size_t i = 0; i < layers->size(); ++i)
                check_layer_keys((*layers)[i], child_path("layers", i));
    }

    /// Apply every model key of `obj` to `params` through set_param(), the one
    /// parser and validator of the model's parameters.  Returns whether any was
    /// given.
    bool read_model_keys(ObjectReader& obj, const Json& value,
                         ModelParams& params)
    {
        bool any = false;
        for (const std::string& key : obj.keys()) {
            if (!is_model_key(key))
                continue;
            obj.accept(key);
            std::string path = obj.path_of(key);
            const Json& v    = value.at(key);
            // The JSON type first: set_param() reads text, where [1] and "1"
            // and "1,1,1" would pass for what they spell.
            size_t n = model_key_arity(key);
            if (n > 1 && !v.is_array())
                throw SceneError(path, "expected an array of "
                                           + std::to_string(n)
                                           + " numbers, got " + describe(v));
            if (n == 1 && v.is_array())
                throw SceneError(path, "expected a single value, not an array, "
                                       "got "
                                           + describe(v));
            // The path names the key, and the value is shown as JSON.
            Status r = set_param_checked(params, key,
                                         model_value_text(v, path));
            if (!r.ok())
                throw SceneError(path, refusal_text(describe(v), r));
            any = true;
        }
        return any;
    }

    void read_camera(const Json& value, CameraDesc& cam)
    {
        ObjectReader obj(value, "camera");
        cam.position    = read_vec3(obj.require("position"),
                                    obj.path_of("position"));
        bool has_angles = obj.has("heading") || obj.has("pitch")
                          || obj.has("roll");
        if (const Json* v = obj.get("look_at")) {
            if (has_angles)
                throw SceneError("camera",
                                 "give look_at or heading/pitch/roll, "
                                 "not both");
            cam.look_at = read_vec3(*v, obj.path_of("look_at"));
            if (const Json* u = obj.get("up"))
                cam.up = read_vec3(*u, obj.path_of("up"));
        } else if (has_angles) {
            if (obj.has("up"))
                throw SceneError(
                    obj.path_of("up"),
                    "'up' goes with look_at; with heading/pitch/roll "
                    "use roll");
            if (const Json* v = obj.get("heading"))
                cam.heading = read_key_number(*v, obj.path_of("heading"),
                                              scene_key("camera", "heading"));
            if (const Json* v = obj.get("pitch"))
                cam.pitch = read_key_number(*v, obj.path_of("pitch"),
                                            scene_key("camera", "pitch"));
            if (const Json* v = obj.get("roll"))
                cam.roll = read_key_number(*v, obj.path_of("roll"),
                                           scene_key("camera", "roll"));
        } else {
            throw SceneError("camera",
                             "missing key 'look_at' (or heading, pitch "
                             "and roll)");
        }
        if (const Json* v = obj.get("orthographic"))
            cam.orthographic = read_bool(*v, obj.path_of("orthographic"));
        if (cam.orthographic) {
            if (obj.has("vfov"))
                throw SceneError(obj.path_of("vfov"),
                                 "an orthographic camera has no field of view; "
                                 "give view_height");
            cam.view_height
                = read_key_number(obj.require("view_height"),
                                  obj.path_of("view_height"),
                                  scene_key("camera", "view_height"));
        } else {
            if (obj.has("view_height"))
                throw SceneError(
                    obj.path_of("view_height"),
                    "only an orthographic camera has a view height");
            if (const Json* v = obj.get("vfov"))
                cam.vfov = read_key_number(*v, obj.path_of("vfov"),
                                           scene_key("camera", "vfov"));
        }
        if (const Json* v = obj.get("resolution")) {
            const KeyDesc& key = scene_key("camera", "resolution");
            bool ok            = v->is_array() && v->size() == 2;
            for (size_t i = 0; ok && i < 2; ++i)
                ok = (*v)[i].is_number_integer()
                     && key.range.contains(double((*v)[i].get<int64_t>()));
            if (!ok)
                throw SceneError(obj.path_of("resolution"),
                                 "expected two integers [width, height] in "
                                     + key.range_text() + ", got "
                                     + describe(*v));
            cam.width  = (*v)[0].get<int>();
            cam.height = (*v)[1].get<int>();
        }
        obj.finish(scene_key_list("camera"));
        if (Expected<Camera> camera = make_camera(cam); !camera)
            throw SceneError("camera", camera.status().message());
    }

    void read_sun(const Json& value, SunDesc& sun)
    {
        ObjectReader obj(value, "sun");
        bool has_angles = obj.has("azimuth") || obj.has("elevation");
        if (const Json* v = obj.get("direction")) {
            if (has_angles)
                throw SceneError("sun", "give direction or azimuth/elevation, "
                                        "not both");
            glm::dvec3 d = read_vec3(*v, obj.path_of("direction"));
            double m     = std::max(
                    { std::fabs(d.x), std::fabs(d.y), std::fabs(d.z) });
            if (!(m > 0))
                throw SceneError(obj.path_of("direction"),
                                 "expected a non-zero vector [x, y, z] towards "
                                 "the sun");
            // Where the squares would overflow (1e200) or underflow (1e-200),
            // scaled by the largest component first.
            double len = glm::length(d);
            if (!(std::isfinite(len) && len >= 1e-150)) {
                d /= m;
                len = glm::length(d);
            }
            sun.direction = d / len;
        } else if (has_angles) {
            // Azimuth as the camera's heading: 0 is +Y (north), 90 is +X (east);
            // each defaults to the default direction's (azimuth 0, elevation 45).
            double az = 0, el = 45;
            if (const Json* a = obj.get("azimuth"))
                az = read_key_number(*a, obj.path_of("azimuth"),
                                     scene_key("sun", "azimuth"));
            if (const Json* e = obj.get("elevation"))
                el = read_key_number(*e, obj.path_of("elevation"),
                                     scene_key("sun", "elevation"));
            az *= kPi / 180;
            el *= kPi / 180;
            sun.direction = { std::sin(az) * std::cos(el),
                              std::cos(az) * std::cos(el), std::sin(el) };
        }
        if (const Json* v = obj.get("color")) {
            sun.color = read_vec3(*v, obj.path_of("color"),
                                  "three numbers [r, g, b] >= 0");
            if (sun.color.r < 0 || sun.color.g < 0 || sun.color.b < 0)
                throw SceneError(obj.path_of("color"),
                                 "expected three numbers [r, g, b] >= 0, got "
                                     + describe(*v));
        }
        if (const Json* v = obj.get("intensity"))
            sun.intensity = read_key_number(*v, obj.path_of("intensity"),
                                            scene_key("sun", "intensity"));
        // The light the clouds receive is color × intensity: bounded so that
        // it stays finite through shading and an EXR can hold it.
        double light = std::max({ sun.color.r, sun.color.g, sun.color.b })
                       * sun.intensity;
        if (!(light <= max_scene_color()))
            throw SceneError(obj.has("intensity") ? obj.path_of("intensity")
                                                  : obj.path_of("color"),
                             "the sun's color × intensity is more than "
                                 + format_number(max_scene_color())
                                 + " (the largest half float); lower one of "
                                   "them");
        obj.finish(scene_key_list("sun"));
    }

    glm::dvec3 read_rgb(const Json& v, const std::string& path)
    {
        const std::string expected = "three numbers [r, g, b] in [0, "
                                     + format_number(max_scene_color()) + "]";
        glm::dvec3 c = read_vec3(v, path, expected);
        for (int k = 0; k < 3; ++k)
            if (!(c[k] >= 0 && c[k] <= max_scene_color()))
                throw SceneError(path, "expected " + expected + ", got "
                                           + describe(v));
        return c;
    }

    void read_background(const Json& value, const std::string& base_dir,
                         BackgroundDesc& bg)
    {
        ObjectReader obj(value, "background");
        int kinds = int(obj.has("color")) + int(obj.has("gradient"))
                    + int(obj.has("image"));
        if (kinds != 1)
            throw SceneError("background", "expected exactly one of color, "
                                           "gradient, image");
        if (const Json* v = obj.get("color")) {
            std::string path = obj.path_of("color");
            bool ok = v->is_array() && (v->size() == 3 || v->size() == 4);
            for (size_t i = 0; ok && i < v->size(); ++i)
                ok = (*v)[i].is_number() && (*v)[i].get<double>() >= 0
                     && (*v)[i].get<double>()
                            <= (i < 3 ? max_scene_color() : 1.0);
            if (!ok)
                throw SceneError(path,
                                 "expected [r, g, b] or [r, g, b, a] with "
                                 "r, g, b in [0, "
                                     + format_number(max_scene_color())
                                     + "] and a in [0, 1], got "
                                     + describe(*v));
            bg.kind  = BackgroundDesc::Kind::Color;
            bg.color = { (*v)[0].get<double>(), (*v)[1].get<double>(),
                         (*v)[2].get<double>(),
                         v->size() == 4 ? (*v)[3].get<double>() : 1.0 };
        } else if (const Json* v = obj.get("gradient")) {
            ObjectReader g(*v, obj.path_of("gradient"));
            bg.kind = BackgroundDesc::Kind::Gradient;
            if (const Json* z = g.get("zenith"))
                bg.zenith = read_rgb(*z, g.path_of("zenith"));
            if (const Json* h = g.get("horizon"))
                bg.horizon = read_rgb(*h, g.path_of("horizon"));
            if (const Json* e = g.get("exponent"))
                bg.exponent = read_key_number(*e, g.path_of("exponent"),
                                              scene_key("background.gradient",
                                                        "exponent"));
            g.finish(scene_key_list("background.gradient"));
        } else {
            bg.kind  = BackgroundDesc::Kind::Image;
            bg.image = read_string(obj.require("image"), obj.path_of("image"));
            // File names are relative to the scene file; `gardner:` names and
            // absolute paths are used as they are.
            if (bg.image.compare(0, 8, "gardner:") != 0 && bg.image[0] != '/'
                && !base_dir.empty())
                bg.image = base_dir + "/" + bg.image;
        }
        if (const Json* v = obj.get("colorspace")) {
            if (bg.kind != BackgroundDesc::Kind::Image)
                throw SceneError(obj.path_of("colorspace"),
                                 "only a background image has a colour space "
                                 "(colours are in the working space)");
            bg.colorspace = read_string(*v, obj.path_of("colorspace"));
        }
        obj.finish(scene_key_list("background"));
    }

    void read_color(const Json& value, ColorDesc& color)
    {
        ObjectReader obj(value, "color");
        if (const Json* v = obj.get("working_space"))
            color.working_space = read_string(*v, obj.path_of("working_space"));
        if (const Json* v = obj.get("display"))
            color.display = read_string(*v, obj.path_of("display"));
        if (const Json* v = obj.get("view"))
            color.view = read_string(*v, obj.path_of("view"));
        if (const Json* v = obj.get("look"))
            color.look = read_string(*v, obj.path_of("look"));
        obj.finish(scene_key_list("color"));
    }

    void read_haze(const Json& value, const BackgroundDesc& bg, HazeDesc& haze)
    {
        ObjectReader obj(value, "haze");
        haze.enabled    = true;
        haze.visibility = read_key_number(obj.require("visibility"),
                                          obj.path_of("visibility"),
                                          scene_key("haze", "visibility"));
        if (const Json* v = obj.get("color"))
            haze.color = read_rgb(*v, obj.path_of("color"));
        else if (bg.kind == BackgroundDesc::Kind::Gradient)
            haze.color = bg.horizon;
        else if (bg.kind == BackgroundDesc::Kind::Color)
            haze.color = glm::dvec3(bg.color);
        else
            throw SceneError(obj.path(), "missing key 'color': a background "
                                         "image has no horizon colour to "
                                         "default to");
        obj.finish(scene_key_list("haze"));
    }

    /// The word of the layer key `name` that `v` is, as its index in
    /// `words`; anything else refused in the key table's words.
    size_t read_layer_word(const Json& v, const std::string& path,
                           const char* name,
                           std::initializer_list<const char*> words)
    {
        if (v.is_string()) {
            const std::string word = v.get<std::string>();
            size_t k               = 0;
            for (const char* w : words) {
                if (word == w)
                    return k;
                ++k;
            }
        }
        throw SceneError(
            path,
            refusal_text(describe(v),
                         refusal(v.is_string() ? "is not a choice"
                                               : "is not a word",
                                 scene_key("layer", name).expected_text())));
    }

    /// `texture_rotation`: a number of degrees about Z, or (when `three`) three
    /// angles [x, y, z]; "random" where `random` is allowed.
    glm::dvec3 read_texture_rotation(const Json& v, const std::string& path,
                                     bool three, bool random_ok, bool* random)
    {
        if (random_ok && v.is_string() && v.get<std::string>() == "random") {
            *random = true;
            return glm::dvec3(0.0);
        }
        if (v.is_number()) {
            double z = read_number(v, path);
            return { 0.0, 0.0, z };
        }
        std::string expected = three ? "a number of degrees about Z or three "
                                       "angles [x, y, z]"
                                     : "a number of degrees about Z";
        if (random_ok)
            expected += " or \"random\"";
        if (!three || !v.is_array())
            throw SceneError(path,
                             "expected " + expected + ", got " + describe(v));
        return read_vec3(v, path, expected);
    }

    void read_ellipsoid(const Json& value, const std::string& path,
                        const LayerDesc& layer, double time, EllipsoidDesc& out)
    {
        const ModelParams& layer_params = layer.params;
        ObjectReader obj(value, path);
        out.path             = path;
        out.params           = layer_params;
        out.texture_rotation = layer.texture_rotation;
        if (const Json* v = obj.get("texture_rotation"))
            out.texture_rotation
                = read_texture_rotation(*v, obj.path_of("texture_rotation"),
                                        true, false, nullptr);
        out.has_overrides = read_model_keys(obj, value, out.params);
        out.params.texture.time += time;
        std::optional<Ellipsoid> e;
        if (const Json* v = obj.get("q")) {
            if (obj.has("center") || obj.has("radii") || obj.has("rotation"))
                throw SceneError(path, "give q or center/radii/rotation, not "
                                       "both");
            std::string qpath = obj.path_of("q");
            bool ok           = v->is_array() && v->size() == 10;
            for (size_t i = 0; ok && i < 10; ++i)
                ok = (*v)[i].is_number()
                     && std::isfinite((*v)[i].get<double>());
            if (!ok)
                throw SceneError(qpath,
                                 "expected ten numbers [Q1, ..., Q9, Q0] "
                                 "(eq. 2), got "
                                     + describe(*v));
            std::array<double, 10> q;
            for (size_t i = 0; i < 10; ++i)
                q[i] = (*v)[i].get<double>();
            Expected<Ellipsoid> made = Ellipsoid::from_coefficients(q);
            if (!made)
                throw SceneError(qpath, "not an ellipsoid: "
                                            + made.status().message());
            e = *made;
        } else {
            if (!obj.has("center") && !obj.has("radii"))
                throw SceneError(path,
                                 "expected q (ten coefficients) or center "
                                 "and radii");
            glm::dvec3 center      = read_vec3(obj.require("center"),
                                               obj.path_of("center"));
            const Json& r          = obj.require("radii");
            const char* expected_r = "three numbers > 0";
            glm::dvec3 radii = read_vec3(r, obj.path_of("radii"), expected_r);
            if (!(radii.x > 0 && radii.y > 0 && radii.z > 0))
                throw SceneError(obj.path_of("radii"),
                                 std::string("expected ") + expected_r
                                     + ", got " + describe(r));
            glm::dvec3 rotation(0.0);
            if (const Json* v = obj.get("rotation"))
                rotation = read_vec3(*v, obj.path_of("rotation"),
                                     "three angles [x, y, z] in degrees");
            Expected<Ellipsoid> made
                = Ellipsoid::from_center_radii(center, radii, rotation);
            if (!made)
                throw SceneError(path, "not an ellipsoid: "
                                           + made.status().message());
            e = *made;
        }
        out.ellipsoid = *e;
        obj.finish(accepted_text(ellipsoid_key_names(), true));
        drift_with_wind(path, out);
    }

    void read_layer(const Json& value, const std::string& path, double time,
                    LayerDesc& layer)
    {
        ObjectReader obj(value, path);
        layer.path = path;
        layer.name = read_string(obj.require("name"), obj.path_of("name"));
        if (!is_valid_layer_name(layer.name))
            throw SceneError(obj.path_of("name"),
                             "expected a name of letters, digits, '_' and '-' "
                             "that starts with a letter or '_' (it prefixes "
                             "OpenEXR channels), got "
                                 + describe(value["name"]));
        // A preset's keys first, then the layer's own: every key overrides.
        const CloudPreset* preset = nullptr;
        if (const Json* v = obj.get("preset")) {
            layer.preset = read_string(*v, obj.path_of("preset"));
            preset       = find_cloud_preset(layer.preset);
            if (!preset)
                throw SceneError(obj.path_of("preset"),
                                 "unknown cloud type " + describe(*v)
                                     + "; expected one of "
                                     + cloud_preset_names());
        }
        if (const Json* v = obj.get("type"))
            layer.type = read_string(*v, obj.path_of("type"));
        else if (preset)
            layer.type = preset->form == CloudForm::Sheet ? "plane" : "cluster";
        else
            throw SceneError(path, "missing key 'type' (plane, ellipsoids, "
                                   "cluster or field; a preset implies one)");
        const std::string& type = layer.type;
        if (type != "plane" && type != "ellipsoids" && type != "cluster"
            && type != "field" && type != "ground")
            throw SceneError(obj.path_of("type"),
                             "expected \"plane\", \"ellipsoids\", \"cluster\", "
                             "\"field\" or \"ground\", got "
                                 + describe(value["type"]));
        if (preset) {
            Status s = apply_cloud_preset(*preset,
                                          type == "plane" || type == "ground",
                                          layer.params);
            if (!s.ok())
                throw SceneError(obj.path_of("preset"), s.message());
        }
        read_model_keys(obj, value, layer.params);
        const bool sheet = type == "plane" || type == "ground";
        if (const Json* v = obj.get("texture_rotation"))
            layer.texture_rotation
                = read_texture_rotation(*v, obj.path_of("texture_rotation"),
                                        !sheet,
                                        type == "cluster" || type == "field",
                                        &layer.random_texture_rotation);
        // Clusters and fields shadow, at their preset's density or the
        // heaped default, and so does a preset's listed-ellipsoids layer
        // where the preset has a density, unless the layer says otherwise
        // (model.md §10.2).
        const double preset_density = preset && !sheet ? preset->shadow_density
                                                       : 0.0;
        if (type == "cluster" || type == "field")
            layer.shadow_density = preset_density > 0 ? preset_density
                                                      : kHeapedShadowDensity;
        else
            layer.shadow_density = preset_density;
        // The shadow keys are the ellipsoids': a sheet refuses each.
        auto shadow_key = [&](const char* key) -> const Json* {
            const Json* v = obj.get(key);
            if (v && sheet)
                throw SceneError(obj.path_of(key),
                                 "only ellipsoids shadow each other; a " + type
                                     + " layer has no " + key);
            return v;
        };
        if (const Json* v = shadow_key("shadow_density"))
            layer.shadow_density
                = read_key_number(*v, obj.path_of("shadow_density"),
                                  scene_key("layer", "shadow_density"));
        // SPEC §6.1: `all` (revision 2) or `direct` (revision 1).
        if (const Json* v = shadow_key("shadow_terms"))
            layer.shadow_terms
                = read_layer_word(*v, obj.path_of("shadow_terms"),
                                  "shadow_terms", { "all", "direct" })
                          == 0
                      ? ShadowTerms::DirectTexture
                      : ShadowTerms::Direct;
        // model.md §10.9: `surface` (the SPEC's) or `depth`.
        if (const Json* v = shadow_key("shadow_sampling"))
            layer.shadow_at_depth
                = read_layer_word(*v, obj.path_of("shadow_sampling"),
                                  "shadow_sampling", { "surface", "depth" })
                  == 1;
        if (type == "ground") {
            // model.md §10: the plane Z = 0, opaque, seen from above.
            layer.kind = LayerDesc::Kind::Ground;
            if (obj.has("altitude"))
                throw SceneError(obj.path_of("altitude"),
                                 "the ground is the plane Z = 0; it has no "
                                 "altitude");
            if (const Json* v = obj.get("cloud_shadows"))
                layer.cloud_shadows = read_bool(*v,
                                                obj.path_of("cloud_shadows"));
            obj.finish(accepted_text(layer_key_names(type), true));
            layer.params.texture.time += time;
        } else if (type == "plane") {
            layer.kind = LayerDesc::Kind::Plane;
            if (const Json* v = obj.get("altitude"))
                layer.altitude = read_number(*v, obj.path_of("altitude"));
            else if (preset)
                layer.altitude = preset->altitude;
            else
                throw SceneError(path, "missing key 'altitude'");
            obj.finish(accepted_text(layer_key_names(type), true));
            layer.params.texture.time += time;
        } else if (type == "ellipsoids") {
            layer.kind        = LayerDesc::Kind::Ellipsoids;
            const Json& e     = obj.require("ellipsoids");
            std::string epath = obj.path_of("ellipsoids");
            if (!e.is_array() || e.empty())
                throw SceneError(epath, "expected a non-empty array of "
                                        "ellipsoids, got "
                                            + describe(e));
            layer.ellipsoids.resize(e.size());
            for (size_t i = 0; i < e.size(); ++i)
                read_ellipsoid(e[i], child_path(epath, i), layer, time,
                               layer.ellipsoids[i]);
            obj.finish(accepted_text(layer_key_names(type), true));
            layer.params.texture.time += time;
        } else {
            // Generated ellipsoids share the layer's keys, time included.
            layer.kind = LayerDesc::Kind::Ellipsoids;
            layer.params.texture.time += time;
            if (type == "cluster")
                read_cluster(obj, preset, layer);
            else
                read_field(obj, preset, layer);
            obj.finish(accepted_text(layer_key_names(type), true));
        }
    }

}  // namespace

bool
is_valid_layer_name(const std::string& name)
{
    if (name.empty() || name.size() > 64)
        return false;
    auto alpha = [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    };
    if (!alpha(name[0]))
        return false;
    for (char c : name)
        if (!alpha(c) && !(c >= '0' && c <= '9') && c != '-')
            return false;
    return true;
}

Expected<Camera>
make_camera(const CameraDesc& d)
{
    glm::dvec3 forward, up = d.up;
    if (d.look_at) {
        forward = *d.look_at - d.position;
        if (!(glm::length(forward) > 0))
            return Status::error(
                "look_at equals position: the camera looks nowhere");
    } else {
        Camera::orientation(d.heading, d.pitch, d.roll, forward, up);
    }
    if (d.orthographic)
        return Camera::orthographic(d.position, forward, up, d.view_height,
                                    d.width, d.height);
    return Camera::pinhole(d.position, forward, up, d.vfov, d.width, d.height);
}

struct SceneDocument::Impl {
    Json json;
};

namespace {
    /// parse_scene() of a document's JSON.
    Status parse_scene_json(const Json& document, const std::string& base_dir,
                            Scene& scene, double time);
}  // namespace

Status
SceneDocument::parse(const std::string& text)
{
    auto impl = std::make_shared<Impl>();
    // The reader's SceneError ends here (json_reader.h).
    try {
        impl->json = parse_json(text);
    } catch (const SceneError& e) {
        return Status::error(e.what());
    }
    m_impl = std::move(impl);
    return {};
}

bool
SceneDocument::keyframe_time_span(double& first, double& last) const
{
    return scene::keyframe_time_span(m_impl->json, first, last);
}

std::vector<int>
SceneDocument::frames_to_check(const std::vector<int>& frames, double fps) const
{
    return scene::frames_to_check(m_impl->json, frames, fps);
}

Status
parse_scene(const std::string& text, const std::string& base_dir, Scene& scene,
            double time)
{
    SceneDocument document;
    if (Status s = document.parse(text); !s.ok()) {
        scene.time = time;
        return s;
    }
    return parse_scene(document, base_dir, scene, time);
}

Status
parse_scene(const SceneDocument& doc, const std::string& base_dir, Scene& scene,
            double time)
{
    return parse_scene_json(doc.impl().json, base_dir, scene, time);
}

namespace {
    Status parse_scene_json(const Json& document, const std::string& base_dir,
                            Scene& scene, double time)
    {
        scene.time = time;
        // The reader's SceneError ends here (json_reader.h).
        try {
            // A copy with the keyframed values resolved, only when there are
            // any: a large scene is read in place.
            double first, last;
            Json resolved;
            const bool keyed = keyframe_time_span(document, first, last);
            if (keyed) {
                resolved = document;
                resolve_keyframes(resolved, time);
            }
            const Json& root = keyed ? resolved : document;
            ObjectReader obj(root, "");
            check_scene_keys(root);
            read_camera(obj.require("camera"), scene.camera);
            if (const Json* v = obj.get("sun"))
                read_sun(*v, scene.sun);
            if (const Json* v = obj.get("background"))
                read_background(*v, base_dir, scene.background);
            if (const Json* v = obj.get("haze"))
                read_haze(*v, scene.background, scene.haze);
            if (const Json* v = obj.get("color"))
                read_color(*v, scene.color);
            const Json& layers = obj.require("layers");
            if (!layers.is_array() || layers.empty())
                throw SceneError("layers", "expected a non-empty array of "
                                           "layers, got "
                                               + describe(layers));
            scene.layers.resize(layers.size());
            std::set<std::string> names;
            for (size_t i = 0; i < layers.size(); ++i) {
                std::string path = child_path("layers", i);
                read_layer(layers[i], path, time, scene.layers[i]);
                if (!names.insert(scene.layers[i].name).second)
                    throw SceneError(child_path(path, "name"),
                                     "layer name \"" + scene.layers[i].name
                                         + "\" is used twice; names must be "
                                           "unique (they prefix the EXR "
                                           "channels)");
            }
            obj.finish(accepted_text(top_key_names(), false));
            for (LayerDesc& layer : scene.layers)
                generate_cloud_layer(layer);
        } catch (const SceneError& e) {
            return Status::error(e.what());
        }
        return {};
    }
}  // namespace

Status
read_scene_file(const std::string& path, std::string& text,
                std::string& base_dir)
{
    // A regular file, a FIFO or `-` (standard input): never a folder or a
    // device, which would read as "invalid JSON" or forever (/dev/zero).
    auto kind_error = [](const struct stat& st) -> std::string {
        if (S_ISDIR(st.st_mode))
            return "is a folder; expected a JSON scene file";
        if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode))
            return "is not a regular file (a device or socket); expected a "
                   "JSON scene file, a FIFO or - for standard input";
        if (S_ISREG(st.st_mode) && uint64_t(st.st_size) > kMaxSceneBytes)
            return "the scene file is " + std::to_string(st.st_size)
                   + " bytes, more than the limit of "
                   + std::to_string(kMaxSceneBytes >> 20) + " MiB";
        return {};
    };
    const bool stdin_scene = path == "-";
    struct stat st;
    if (!stdin_scene) {
        if (stat(path.c_str(), &st) != 0)
            return Status::error(std::string("cannot read the scene file: ")
                                 + std::strerror(errno));
        std::string why = kind_error(st);
        if (!why.empty())
            return Status::error(why);
    }
    int fd = stdin_scene ? 0 : open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return Status::error(std::string("cannot read the scene file: ")
                             + std::strerror(errno));
    std::string why;
    if (fstat(fd, &st) != 0)
        why = std::string("cannot read the scene file: ")
              + std::strerror(errno);
    else
        why = kind_error(st);
    // Read at most one byte past the limit, whatever the file claims
    // (a FIFO, standard input, a file that grows while it is read).
    std::string data;
    char buf[65536];
    while (why.empty()) {
        ssize_t n = read(fd, buf, sizeof(buf));
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            why = std::string("cannot read the scene file: ")
                  + std::strerror(errno);
        else if (n == 0)
            break;
        else if (data.size() + size_t(n) > kMaxSceneBytes)
            why = "the scene is more than the limit of "
                  + std::to_string(kMaxSceneBytes >> 20) + " MiB";
        else
            data.append(buf, size_t(n));
    }
    if (!stdin_scene)
        close(fd);
    if (!why.empty())
        return Status::error(why);
    text         = std::move(data);
    size_t slash = stdin_scene ? std::string::npos : path.find_last_of('/');
    base_dir     = slash == std::string::npos ? "" : path.substr(0, slash);
    return {};
}

Status
load_scene_file(const std::string& path, Scene& scene, double time)
{
    std::string text, base;
    if (Status s = read_scene_file(path, text, base); !s.ok())
        return s;
    scene.source = path;
    return parse_scene(text, base, scene, time);
}

}  // namespace gardner::scene
