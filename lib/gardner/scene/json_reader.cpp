// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/scene/json_reader.h"

#include "gardner/scene/scene.h"

#include "gardner/params.h"
#include "gardner/util/suggest.h"

#include <algorithm>

#include <cmath>
#include <cstdint>
#include <vector>

namespace gardner::scene {

namespace {

    /// Builds the document as nlohmann-json's own DOM parser does, through its
    /// SAX interface, and on the way knows the path of every value: to name a
    /// repeated key (nlohmann-json keeps the last of two equal keys without a
    /// word), a number beyond a double, and a value nested deeper than
    /// kMaxJsonDepth.  Linear in the size of the text: nlohmann-json's parser
    /// with a callback scans the enclosing array for discarded values after
    /// every object, which made a scene of n ellipsoids O(n²) to read.
    class SceneSax : public nlohmann::json_sax<Json> {
    public:
        explicit SceneSax(Json& root)
            : m_root(root)
        {
        }

        /// The first refusal: its path and message (empty: none).
        std::string error_path, error_message;
        /// Path of the first repeated key; the parse goes on (a syntax error
        /// later in the text is reported first).
        std::string duplicate;

        bool null() override { return value(nullptr); }
        bool boolean(bool v) override { return value(v); }
        bool number_integer(number_integer_t v) override { return value(v); }
        bool number_unsigned(number_unsigned_t v) override { return value(v); }
        bool number_float(number_float_t v, const string_t&) override
        {
            return value(v);
        }
        bool string(string_t& v) override { return value(std::move(v)); }
        bool binary(binary_t& v) override { return value(Json::binary(v)); }

        bool start_object(std::size_t) override { return open(Json::object()); }
        bool start_array(std::size_t) override { return open(Json::array()); }
        bool end_object() override { return close(); }
        bool end_array() override { return close(); }

        bool key(string_t& k) override
        {
            Json& object = *m_stack.back();
            if (duplicate.empty() && object.contains(k))
                duplicate = child_path(path(), k);
            m_keys.back() = k;
            m_element     = &object[k];
            return true;
        }

        bool parse_error(std::size_t, const std::string&,
                         const nlohmann::detail::exception& e) override
        {
            // "[json.exception.parse_error.101] parse error at line 3, ..."
            std::string what = e.what();
            size_t pos       = what.find("] ");
            what = pos == std::string::npos ? what : what.substr(pos + 2);
            if (dynamic_cast<const Json::out_of_range*>(&e)) {
                // A number beyond a double (1e999), refused before it is
                // stored: name the place it would have taken.
                error_path    = next_path();
                error_message = what
                                + "; expected a finite number (within "
                                  "1.8e308)";
            } else {
                error_message = "invalid JSON: " + what;
            }
            return false;
        }

    private:
        /// The path of the innermost open container.
        std::string path() const
        {
            std::string p;
            for (size_t k = 0; k + 1 < m_stack.size(); ++k)
                p = m_stack[k]->is_object()
                        ? child_path(p, m_keys[k])
                        : child_path(p, m_stack[k]->size() - 1);
            return p;
        }
        /// The path the next value takes.
        std::string next_path() const
        {
            if (m_stack.empty())
                return {};
            const Json& top = *m_stack.back();
            return top.is_object() ? child_path(path(), m_keys.back())
                                   : child_path(path(), top.size());
        }

        /// Store `v` where the next value goes; returns where it went.
        Json* place(Json&& v)
        {
            if (m_stack.empty()) {
                m_root = std::move(v);
                return &m_root;
            }
            Json& top = *m_stack.back();
            if (top.is_array()) {
                top.push_back(std::move(v));
                return &top.back();
            }
            *m_element = std::move(v);
            return m_element;
        }
        template<class T> bool value(T&& v)
        {
            place(Json(std::forward<T>(v)));
            return true;
        }
        bool open(Json&& empty)
        {
            if (m_stack.size() >= kMaxJsonDepth) {
                error_path    = next_path();
                error_message = "nested deeper than "
                                + std::to_string(kMaxJsonDepth)
                                + " arrays and objects; a scene needs a few";
                return false;
            }
            m_stack.push_back(place(std::move(empty)));
            m_keys.emplace_back();
            return true;
        }
        bool close()
        {
            m_stack.pop_back();
            m_keys.pop_back();
            return true;
        }

        Json& m_root;
        std::vector<Json*> m_stack;       ///< the open arrays and objects
        std::vector<std::string> m_keys;  ///< each open object's current key
        Json* m_element = nullptr;        ///< where an object's next value goes
    };

}  // namespace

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
    if (text.size() > kMaxSceneBytes)
        throw SceneError("", "the scene is " + std::to_string(text.size())
                                 + " bytes, more than the limit of "
                                 + std::to_string(kMaxSceneBytes >> 20)
                                 + " MiB");
    Json j;
    SceneSax sax(j);
    if (!Json::sax_parse(text, &sax)) {
        if (sax.error_message.empty())  // cannot happen: every refusal says why
            throw SceneError("", "invalid JSON");
        throw SceneError(sax.error_path, sax.error_message);
    }
    if (!sax.duplicate.empty())
        throw SceneError(sax.duplicate,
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
                             unknown_key_text(it.key(), "",
                                              accepted_key_names(accepted),
                                              accepted));
}

std::vector<std::string>
accepted_key_names(const std::string& accepted)
{
    static const char* const prose[] = { "or", "a", "model", "key" };
    std::vector<std::string> names;
    std::string word;
    auto flush = [&] {
        if (!word.empty()
            && std::find(std::begin(prose), std::end(prose), word)
                   == std::end(prose))
            names.push_back(word);
        word.clear();
    };
    for (char c : accepted) {
        if (std::isalnum(static_cast<unsigned char>(c)) || c == '_')
            word += c;
        else
            flush();
    }
    flush();
    return names;
}

void
check_key_names(const Json& value, const std::string& path,
                const std::vector<std::string>& names,
                const std::string& accepted,
                const std::vector<std::string>& also)
{
    if (!value.is_object())
        return;
    auto known = [](const std::vector<std::string>& list,
                    const std::string& k) {
        return std::find(list.begin(), list.end(), k) != list.end();
    };
    for (auto it = value.begin(); it != value.end(); ++it)
        if (it.key() != "comment" && !known(names, it.key())
            && !known(also, it.key()))
            throw SceneError(child_path(path, it.key()),
                             unknown_key_text(it.key(), "", names, accepted));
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
read_key_number(const Json& v, const std::string& path, const KeyDesc& key)
{
    if (!v.is_number())
        throw SceneError(path, refusal_text(describe(v),
                                            refusal("is not a number",
                                                    key.expected_text())));
    double d = v.get<double>();
    if (Status s = check_number(key, d); !s.ok())
        throw SceneError(path, refusal_text(describe(v), s));
    return d;
}

const KeyDesc&
scene_key(const char* section, const char* name)
{
    const KeyDesc* k = find_key(scene_key_table(), section, name);
    if (!k)
        throw std::logic_error(std::string("no key '") + name + "' in section '"
                               + section + "' of the key table");
    return *k;
}

std::string
scene_key_list(const char* section)
{
    std::string s;
    for (const std::string& k : key_names(scene_key_table(), section))
        s += (s.empty() ? "" : ", ") + k;
    return s;
}

int64_t
read_key_integer(const Json& v, const std::string& path, const KeyDesc& key)
{
    // An integer beyond int64 (a large unsigned) is out of every range of
    // the table's integers.
    if (!v.is_number_integer())
        throw SceneError(path, refusal_text(describe(v),
                                            refusal("is not an integer",
                                                    key.expected_text())));
    if (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT64_MAX))
        throw SceneError(path, refusal_text(describe(v),
                                            refusal("is out of range",
                                                    key.expected_text())));
    int64_t i = v.get<int64_t>();
    if (Status s = check_number(key, double(i)); !s.ok())
        throw SceneError(path, refusal_text(describe(v), s));
    return i;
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
    // Names go on as C strings (file names, OpenColorIO's), which would
    // end silently at a \u0000.
    if (v.get<std::string>().find('\0') != std::string::npos)
        throw SceneError(path, "expected a string without \\u0000, got "
                                   + describe(v));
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
    return { v[0].get<double>(), v[1].get<double>(), v[2].get<double>() };
}

std::string
model_value_text(const Json& v, const std::string& path)
{
    if (v.is_number())
        return v.dump();  // shortest text that reads back to the same value
    if (v.is_array()) {
        std::string s;
        for (size_t i = 0; i < v.size(); ++i)
            s += (i ? "," : "") + v[i].dump();
        return s;
    }
    if (v.is_string()) {
        std::string s = v.get<std::string>();
        double ignored;
        if (gardner::parse_number(s, ignored).ok())
            throw SceneError(path, "expected a JSON number, not the string "
                                       + describe(v));
        return s;
    }
    return v.dump();  // true, null, {...}: set_param() says what it expects
}

}  // namespace gardner::scene
