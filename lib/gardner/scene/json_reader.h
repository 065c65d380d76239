// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Reading a JSON document with the JSON path of every value at hand, so
/// that each error names where it is (`layers[2].ellipsoids[5].radii`) and
/// what is expected.  Errors are thrown as SceneError and caught where the
/// scene is parsed; nothing here prints.
///
/// SceneError is the one exception of the libraries, and it stays inside
/// the scene reader: the reader is recursive (a layer's ellipsoid's
/// keyframed key is several calls deep), and each of its many typed reads
/// would otherwise carry a Status up by hand.  This header is not
/// installed; SceneDocument::parse() and parse_scene() (scene.h) catch it
/// and return its message as a Status (status.h), so no public function
/// throws.

#include "gardner/keys.h"

#include <nlohmann/json.hpp>

#include <glm/vec3.hpp>

#include <set>
#include <stdexcept>
#include <string>

namespace gardner::scene {

using Json = nlohmann::json;

/// "<path>: <message>".
class SceneError : public std::runtime_error {
public:
    SceneError(const std::string& path, const std::string& message)
        : std::runtime_error(path.empty() ? message : path + ": " + message)
    {
    }
};

/// The deepest nesting of arrays and objects a scene may have.  A scene
/// needs six (a keyframed colour of an ellipsoid); the bound keeps every
/// walk over the document (animation.h) short and its paths small.
constexpr size_t kMaxJsonDepth = 64;

/// The largest scene text: 256 MiB, some 2.5 million ellipsoids written
/// out one by one, beyond what a render can hold.  A larger file (or an
/// endless one, /dev/zero) is refused before it is read.
constexpr size_t kMaxSceneBytes = size_t(256) << 20;

/// Parse JSON text in time linear in its size; syntax errors, duplicate
/// keys, numbers beyond a double and nesting deeper than kMaxJsonDepth
/// become SceneError naming the line and column, or the path of the value.
Json
parse_json(const std::string& text);

/// Short description of a value for messages: `"wide"`, `[1,2]`, `true`.
std::string
describe(const Json& value);

/// `path` joined with `key` or `[index]`.
std::string
child_path(const std::string& path, const std::string& key);
std::string
child_path(const std::string& path, size_t index);

/// One JSON object being read: each key read is marked, and finish()
/// refuses the keys nobody read, listing what is accepted.
class ObjectReader {
public:
    /// Throws unless `value` is an object.
    ObjectReader(const Json& value, std::string path);

    const std::string& path() const { return m_path; }
    std::string path_of(const std::string& key) const
    {
        return child_path(m_path, key);
    }

    bool has(const std::string& key) const { return m_value.contains(key); }
    /// The value of `key`, marking it read; nullptr when absent.
    const Json* get(const std::string& key);
    /// The value of `key`; throws "<path>: missing key 'key'" when absent.
    const Json& require(const std::string& key);

    /// Mark a key read that is handled elsewhere (e.g. model keys).
    void accept(const std::string& key) { m_read.insert(key); }
    /// Every key of the object, in document order of nlohmann (sorted).
    std::vector<std::string> keys() const;

    /// Throws for the first key not read: "<path>.<key>: unknown key
    /// '<key>'; did you mean '<name>'? Expected one of <accepted>" (the
    /// suggestion from the names in `accepted`, when one is close; see
    /// gardner/util/suggest.h).
    void finish(const std::string& accepted) const;

private:
    const Json& m_value;
    std::string m_path;
    std::set<std::string> m_read;
};

/// Check the key names of `value` alone (nothing when it is not an
/// object): each key but `comment` is one of `names` or of `also` (keys
/// whose reader refuses them in words of its own, e.g. a plane's
/// `shadow_density`), else throws finish()'s message for the first other
/// one, suggesting from `names`.
void
check_key_names(const Json& value, const std::string& path,
                const std::vector<std::string>& names,
                const std::string& accepted,
                const std::vector<std::string>& also = {});

/// The key names in a list of what is accepted ("q, center, or a model key
/// (terms, fx)"): its words but the list's own (or, a, model, key).
std::vector<std::string>
accepted_key_names(const std::string& accepted);

/// \name Typed reads; each throws SceneError("<path>: expected ...").
/// @{
double
read_number(const Json& v, const std::string& path);
/// A number of a key of the key table (keys.h), in the key's range, refused
/// in the table's words: "camera.pitch: 95 is out of range; expected a
/// number of degrees in [-90, 90]".
double
read_key_number(const Json& v, const std::string& path, const KeyDesc& key);
/// An integer of a key of the key table, in the key's range:
/// "layers[0].count: 0 is out of range; expected an integer in [1, 4096]".
int64_t
read_key_integer(const Json& v, const std::string& path, const KeyDesc& key);
bool
read_bool(const Json& v, const std::string& path);
std::string
read_string(const Json& v, const std::string& path);
/// Three numbers [x, y, z].
glm::dvec3
read_vec3(const Json& v, const std::string& path,
          const std::string& expected = "three numbers [x, y, z]");
/// @}

/// The entry of key `name` in `section` of the key table; a name missing
/// from the table is a bug, and throws std::logic_error.
const KeyDesc&
scene_key(const char* section, const char* name);

/// The names of `section`'s keys, comma-separated, for finish().
std::string
scene_key_list(const char* section);

/// A model value as the text set_param() reads: a number as its shortest
/// round-trip text, an array of numbers as `x,y,z`, a string as itself.
/// A string that spells a number is refused (wrong type): model values in
/// a scene are JSON numbers, strings are for words (`auto`, `fade`).
std::string
model_value_text(const Json& v, const std::string& path);

}  // namespace gardner::scene
