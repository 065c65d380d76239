// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/scene/keyframes.h"

#include "gardner/params.h"
#include "gardner/util/math.h"
#include "gardner/util/text.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>

namespace gardner::scene {

namespace {

    /// A keyframe's value: one number or a fixed-length array of numbers.
    std::vector<double> key_value(const Json& v, const std::string& path)
    {
        std::vector<double> out;
        auto number = [&](const Json& x) {
            if (!x.is_number() || !std::isfinite(x.get<double>()))
                throw SceneError(path,
                                 "expected a number or an array of numbers, "
                                 "got "
                                     + describe(v));
            out.push_back(x.get<double>());
        };
        if (v.is_array() && !v.empty())
            for (const Json& x : v)
                number(x);
        else
            number(v);
        return out;
    }

    /// The value of one keyframed object at `time`.
    Json evaluate_keyframes(const Json& object, const std::string& path,
                            double time)
    {
        ObjectReader obj(object, path);
        const Json& keys   = obj.require("keyframes");
        std::string kpath  = obj.path_of("keyframes");
        std::string interp = "linear";
        if (const Json* v = obj.get("interpolation")) {
            interp = read_string(*v, obj.path_of("interpolation"));
            if (interp != "linear" && interp != "smooth" && interp != "step")
                throw SceneError(obj.path_of("interpolation"),
                                 "expected \"linear\", \"smooth\" or \"step\", "
                                 "got "
                                     + describe(*v));
        }
        obj.finish("keyframes, interpolation");
        if (!keys.is_array() || keys.empty())
            throw SceneError(kpath,
                             "expected a non-empty array of [time, value] "
                             "pairs, got "
                                 + describe(keys));
        std::vector<double> times;
        std::vector<std::vector<double>> values;
        bool array = false;
        for (size_t k = 0; k < keys.size(); ++k) {
            std::string p   = child_path(kpath, k);
            const Json& key = keys[k];
            if (!key.is_array() || key.size() != 2 || !key[0].is_number()
                || !std::isfinite(key[0].get<double>()))
                throw SceneError(p, "expected [time in seconds, value], got "
                                        + describe(key));
            double t = key[0].get<double>();
            if (!times.empty() && !(t > times.back()))
                throw SceneError(p, "keyframe times must increase; "
                                        + format_number(t) + " follows "
                                        + format_number(times.back()));
            std::vector<double> v = key_value(key[1], child_path(p, 1));
            if (k == 0)
                array = key[1].is_array();
            else if (array != key[1].is_array() || v.size() != values[0].size())
                throw SceneError(child_path(p, 1),
                                 "every keyframe needs a value of the first's "
                                 "shape ("
                                     + describe(keys[0][1]) + "), got "
                                     + describe(key[1]));
            times.push_back(t);
            values.push_back(std::move(v));
        }
        // The segment [times[k], times[k+1]] holding `time`, held at the ends.
        std::vector<double> v;
        if (time <= times.front()) {
            v = values.front();
        } else if (time >= times.back()) {
            v = values.back();
        } else {
            size_t k = 0;
            while (time >= times[k + 1])
                ++k;
            double u = (time - times[k]) / (times[k + 1] - times[k]);
            if (interp == "step")
                u = 0;
            else if (interp == "smooth")
                u = smoothstep(0.0, 1.0, u);
            v.resize(values[k].size());
            for (size_t c = 0; c < v.size(); ++c) {
                double a = values[k][c], b = values[k + 1][c];
                v[c] = a + (b - a) * u;
                // b - a overflows for keys of opposite sign near the largest
                // double; the weighted mean cannot (|v| <= max(|a|, |b|)).
                if (!std::isfinite(v[c]))
                    v[c] = a * (1 - u) + b * u;
            }
        }
        if (!array)
            return Json(v[0]);
        Json out = Json::array();
        for (double x : v)
            out.push_back(x);
        return out;
    }

    /// Where a value sits in the document: its parent's place and its key (or
    /// index), so that the path is spelled only for a keyframed value, not for
    /// each of the millions of numbers of a large scene.
    struct Place {
        const Place* parent    = nullptr;
        const std::string* key = nullptr;  ///< else `index` in an array
        size_t index           = 0;
        size_t depth           = 0;

        std::string path() const
        {
            if (!parent)
                return {};
            std::string p = parent->path();
            return key ? child_path(p, *key) : child_path(p, index);
        }
    };

    void resolve(Json& value, const Place& at, double time)
    {
        // parse_json() bounds the nesting; a document built otherwise is
        // refused here rather than recursed into without end.
        if (at.depth > kMaxJsonDepth)
            throw SceneError(at.path(), "nested deeper than "
                                            + std::to_string(kMaxJsonDepth)
                                            + " arrays and objects");
        if (value.is_object()) {
            if (value.contains("keyframes")) {
                value = evaluate_keyframes(value, at.path(), time);
                return;
            }
            for (auto it = value.begin(); it != value.end(); ++it) {
                // A comment is ignored wherever it is (ObjectReader::finish),
                // keyframes-like or not.
                if (it.key() == "comment")
                    continue;
                Place child { &at, &it.key(), 0, at.depth + 1 };
                resolve(*it, child, time);
            }
        } else if (value.is_array()) {
            for (size_t k = 0; k < value.size(); ++k)
                resolve(value[k], Place { &at, nullptr, k, at.depth + 1 },
                        time);
        }
    }

    void key_time_span(const Json& value, size_t depth, double& first,
                       double& last)
    {
        if (depth > kMaxJsonDepth)
            return;  // resolve() refuses it
        if (value.is_object()) {
            auto keys = value.find("keyframes");
            if (keys != value.end()) {
                if (keys->is_array())
                    for (const Json& key : *keys)
                        if (key.is_array() && !key.empty()
                            && key[0].is_number()) {
                            double t = key[0].get<double>();
                            first    = std::min(first, t);
                            last     = std::max(last, t);
                        }
                return;
            }
            for (auto it = value.begin(); it != value.end(); ++it)
                if (it.key() != "comment")
                    key_time_span(*it, depth + 1, first, last);
        } else if (value.is_array()) {
            for (const Json& v : value)
                key_time_span(v, depth + 1, first, last);
        }
    }
}  // namespace

void
resolve_keyframes(Json& root, double time)
{
    resolve(root, Place(), time);
}

bool
keyframe_time_span(const Json& root, double& first, double& last)
{
    first = HUGE_VAL;
    last  = -HUGE_VAL;
    key_time_span(root, 0, first, last);
    return first <= last;
}

std::vector<int>
frames_to_check(const Json& root, const std::vector<int>& frames, double fps)
{
    double first, last;
    const bool keyed = keyframe_time_span(root, first, last);
    // Every frame inside the keys' span; below and above it the keyframed
    // values are held, so the earliest and latest frame of each side.
    int lo_min = INT_MAX, lo_max = INT_MIN, hi_min = INT_MAX, hi_max = INT_MIN;
    std::vector<int> out;
    for (int f : frames) {
        double t = f / fps;
        if (keyed && t >= first && t <= last) {
            out.push_back(f);
        } else if (!keyed || t < first) {
            lo_min = std::min(lo_min, f);
            lo_max = std::max(lo_max, f);
        } else {
            hi_min = std::min(hi_min, f);
            hi_max = std::max(hi_max, f);
        }
    }
    for (int f : { lo_min, lo_max, hi_min, hi_max })
        if (f != INT_MAX && f != INT_MIN)
            out.push_back(f);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

}  // namespace gardner::scene
