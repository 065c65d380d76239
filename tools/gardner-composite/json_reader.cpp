// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "json_reader.h"

#include "gardner/params.h"

#include <cmath>
#include <vector>

namespace gardner::composite {

namespace {

/// Tracks where the parser is, to name a repeated key by its path
/// (nlohmann's parser keeps the last of two equal keys without a word).
struct PathTracker {
    struct Frame {
        bool object = false;
        std::set<std::string> keys;
        std::string key;
        long index = -1;
    };
    std::vector<Frame> stack;
    std::string duplicate; ///< path of the first repeated key

    std::string path() const
    {
        std::string p;
        for (const Frame& f : stack) {
            if (f.object && !f.key.empty())
                p = child_path(p, f.key);
            else if (!f.object && f.index >= 0)
                p = child_path(p, size_t(f.index));
        }
        return p;
    }
    void element() ///< a value starts inside the current frame
    {
        if (!stack.empty() && !stack.back().object)
            ++stack.back().index;
    }
};

} // namespace

std::string
child_path(const std::string& path, const std::string& key)
{
    return path.empty() ? key : path + "." + key;
}

std::string
child_path(const std::string& path, size_t index)
{
    return path + "[" + std::to_string(index) + "]";
}

Json
parse_json(const std::string& text)
{
    PathTracker tracker;
    auto callback = [&tracker](int /*depth*/, Json::parse_event_t event,
                               Json& parsed) {
        using E = Json::parse_event_t;
        switch (event) {
        case E::object_start:
            tracker.element();
            tracker.stack.push_back({true, {}, {}, -1});
            break;
        case E::array_start:
            tracker.element();
            tracker.stack.push_back({false, {}, {}, -1});
            break;
        case E::object_end:
        case E::array_end:
            if (!tracker.stack.empty())
                tracker.stack.pop_back();
            break;
        case E::key:
            if (!tracker.stack.empty()) {
                PathTracker::Frame& f = tracker.stack.back();
                f.key                 = parsed.get<std::string>();
                if (!f.keys.insert(f.key).second && tracker.duplicate.empty())
                    tracker.duplicate = tracker.path();
            }
            break;
        case E::value:
            tracker.element();
            break;
        }
        return true;
    };
    Json j;
    try {
        j = Json::parse(text, callback);
    } catch (const Json::parse_error& e) {
        // "[json.exception.parse_error.101] parse error at line 3, ..."
        std::string what = e.what();
        size_t pos       = what.find("] ");
        throw SceneError(
            "", "invalid JSON: "
                    + (pos == std::string::npos ? what : what.substr(pos + 2)));
    } catch (const Json::out_of_range& e) {
        // A number beyond a double (1e999): nlohmann-json refuses it while
        // reading the value, before the callback has counted it in its
        // array, so count it here to name it.
        PathTracker at = tracker;
        at.element();
        std::string what = e.what();
        size_t pos       = what.find("] ");
        throw SceneError(
            at.path(), (pos == std::string::npos ? what : what.substr(pos + 2))
                           + "; expected a finite number (within 1.8e308)");
    }
    if (!tracker.duplicate.empty())
        throw SceneError(tracker.duplicate,
                         "key given twice; each key may appear once");
    return j;
}

std::string
describe(const Json& value)
{
    std::string s = value.dump();
    if (s.size() > 48)
        s = s.substr(0, 45) + "...";
    return s;
}

ObjectReader::ObjectReader(const Json& value, std::string path)
    : m_value(value)
    , m_path(std::move(path))
{
    if (!value.is_object())
        throw SceneError(m_path.empty() ? "scene" : m_path,
                         "expected an object {...}, got " + describe(value));
}

const Json*
ObjectReader::get(const std::string& key)
{
    auto it = m_value.find(key);
    if (it == m_value.end())
        return nullptr;
    m_read.insert(key);
    return &*it;
}

const Json&
ObjectReader::require(const std::string& key)
{
    const Json* v = get(key);
    if (!v)
        throw SceneError(m_path.empty() ? "scene" : m_path,
                         "missing key '" + key + "'");
    return *v;
}

std::vector<std::string>
ObjectReader::keys() const
{
    std::vector<std::string> out;
    for (auto it = m_value.begin(); it != m_value.end(); ++it)
        out.push_back(it.key());
    return out;
}

void
ObjectReader::finish(const std::string& accepted) const
{
    for (auto it = m_value.begin(); it != m_value.end(); ++it)
        if (!m_read.count(it.key()) && it.key() != "comment")
            throw SceneError(path_of(it.key()),
                             "unknown key; expected one of " + accepted);
}

double
read_number(const Json& v, const std::string& path)
{
    if (!v.is_number())
        throw SceneError(path, "expected a number, got " + describe(v));
    double d = v.get<double>();
    if (!std::isfinite(d))
        throw SceneError(path, "expected a finite number");
    return d;
}

double
read_number_in(const Json& v, const std::string& path, double lo, double hi,
               bool lo_open, bool hi_open, const std::string& expected)
{
    if (!v.is_number())
        throw SceneError(path, "expected " + expected + ", got " + describe(v));
    double d = v.get<double>();
    bool ok  = std::isfinite(d) && (lo_open ? d > lo : d >= lo)
              && (hi_open ? d < hi : d <= hi);
    if (!ok)
        throw SceneError(path, "expected " + expected + ", got " + describe(v));
    return d;
}

bool
read_bool(const Json& v, const std::string& path)
{
    if (!v.is_boolean())
        throw SceneError(path, "expected true or false, got " + describe(v));
    return v.get<bool>();
}

std::string
read_string(const Json& v, const std::string& path)
{
    if (!v.is_string() || v.get<std::string>().empty())
        throw SceneError(path,
                         "expected a non-empty string, got " + describe(v));
    return v.get<std::string>();
}

glm::dvec3
read_vec3(const Json& v, const std::string& path, const std::string& expected)
{
    bool ok = v.is_array() && v.size() == 3;
    for (size_t i = 0; ok && i < 3; ++i)
        ok = v[i].is_number() && std::isfinite(v[i].get<double>());
    if (!ok)
        throw SceneError(path, "expected " + expected + ", got " + describe(v));
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

std::string
model_value_text(const Json& v, const std::string& path)
{
    if (v.is_number())
        return v.dump(); // shortest text that reads back to the same value
    if (v.is_array()) {
        std::string s;
        for (size_t i = 0; i < v.size(); ++i)
            s += (i ? "," : "") + v[i].dump();
        return s;
    }
    if (v.is_string()) {
        std::string s = v.get<std::string>();
        double ignored;
        if (gardner::parse_number(s, ignored).empty())
            throw SceneError(path, "expected a JSON number, not the string "
                                       + describe(v));
        return s;
    }
    return v.dump(); // true, null, {...}: set_param() says what it expects
}

} // namespace gardner::composite
