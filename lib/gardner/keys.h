// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The key tables' machinery, and the model's keys (model.md §3-7).  Each
/// key is a KeyDesc that states its type, range, default and what is
/// accepted, once; its reader validates through it, so a value is refused
/// with the same words wherever it is read.  Each reader owns the table of
/// the keys it reads, beside its code, and registers it here:
///   model       model_key_table() (params.cpp reads it);
///   view        the plug-in's image and view keys (plugin/gardner.imageio,
///               view_key_table() in gardner_name.h);
///   camera, sun, haze, background, color, layer, cluster, field
///               a scene's (lib/gardner/scene, scene::scene_key_table());
///   aa          gardner-aa's setup keys (aa::aa_key_table()).
/// key_table() is every registered key, which the documents' tables are
/// checked against (tests/unit/test_key_tables.cpp, docs/keys.md).
///
/// One message format, whoever reads the key:
///   WHERE: VALUE REASON; expected EXPECTED
/// WHERE is `key 'pitch'` in a name, a preset file or a command line, and
/// the JSON path (`camera.pitch`) in a scene; VALUE is the value as
/// written there (`'95'` in text, `95` or `"wide"` in JSON).

#include "gardner/status.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gardner {

enum class KeyType {
    Int,     ///< an integer
    Real,    ///< a number
    Enum,    ///< one word of a list
    Vec3,    ///< three numbers
    Bool,    ///< 0 or 1 (true or false in a scene)
    String,  ///< a name
    Size,    ///< WxH, or [width, height] in a scene
    List,    ///< anything else that has a syntax of its own
};

/// A numeric range with open or closed ends; infinite ends are unbounded.
struct Range {
    double lo      = -HUGE_VAL;
    double hi      = HUGE_VAL;
    bool lo_closed = true;
    bool hi_closed = true;

    bool contains(double v) const
    {
        return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
    }
    bool bounded_below() const { return lo != -HUGE_VAL; }
    bool bounded_above() const { return hi != HUGE_VAL; }
    /// "in [-90, 90]", "> 0", ">= 0", or "" when unbounded.
    std::string text() const;
};

/// One key: where it is read, its type, range, default and what is accepted.
struct KeyDesc {
    const char* section;  ///< "model", "view" (the plug-in), "camera", "sun", ...
    const char* name;     ///< as written: `pitch`, `aa_cutoff`
    KeyType type;
    Range range;                 ///< of the number, or of each component
    const char* default_value;   ///< as the documents write it; "" if none
    const char* noun = nullptr;  ///< "a number of degrees"; null: "a number"
    /// What is accepted, when the noun and range do not say it all
    /// (`terms`: "an integer from 1 to 16, or 'auto'"); null: built.
    const char* expected    = nullptr;
    const char* choices     = nullptr;  ///< Enum: "plane, sky"
    const char* note        = nullptr;  ///< appended in parentheses
    const char* description = "";

    /// What the messages say is accepted, e.g. "a number of degrees in
    /// [-90, 90]".
    std::string expected_text() const;
    /// The range as the documents write it: "[-90, 90]", "> 0", "1..16",
    /// or "" for an unbounded number.
    std::string range_text() const;
};

/// One reader's keys, grouped by section in reading order.
using KeyTable = std::vector<KeyDesc>;

/// The ranges that several readers share, stated once.
namespace key_ranges {
    inline const Range kAny {};
    inline const Range kPositive { 0, HUGE_VAL, false, true };
    inline const Range kNonNegative { 0, HUGE_VAL, true, true };
    inline const Range kUnit { 0, 1, true, true };
    inline const Range kOpenUnit { 0, 1, false, false };
    inline const Range kAboveOne { 1, HUGE_VAL, false, true };
    /// A camera's pitch (and the sun's elevation): straight down to up.
    inline const Range kPitch { -90, 90, true, true };
    /// A pinhole camera's vertical field of view.
    inline const Range kFov { 0, 180, false, false };
    inline constexpr const char* kDegrees = "a number of degrees";
}  // namespace key_ranges

/// \name Building a table's entries.
/// @{
KeyDesc
real_key(const char* section, const char* name, Range range, const char* def,
         const char* noun, const char* description);
KeyDesc
typed_key(const char* section, const char* name, KeyType type, Range range,
          const char* def, const char* expected, const char* description);
KeyDesc
choice_key(const char* section, const char* name, const char* def,
           const char* choices, const char* description);
KeyDesc
with_expected(KeyDesc k, const char* expected);
KeyDesc
with_note(KeyDesc k, const char* note);
/// @}

/// Where each reader's table comes in key_table() and the documents,
/// whichever registers first.
enum KeyTableOrder {
    kModelKeys = 0,
    kViewKeys  = 1,
    kSceneKeys = 2,
    kAAKeys    = 3
};

/// The table of the reader at `order`: built by `make` when first asked
/// for, kept for the program's life and part of key_table() from then on.
const KeyTable&
registered_key_table(KeyTableOrder order, KeyTable (*make)());

/// The model's keys (model.md §3-7), registered.
const KeyTable&
model_key_table();

/// Every registered key: the model's, then each reader's whose table was
/// made (a reader makes and registers its table the first time it is
/// asked for it).
KeyTable
key_table();

/// The key `name` of `section` in any registered table, or null (for
/// tests and documents; a reader looks in its own table).
const KeyDesc*
find_key(std::string_view section, std::string_view name);

/// The names of the keys of `section` in the registered tables.
std::vector<std::string>
key_names(std::string_view section);

/// The key `name` of `section` in `table`, or null.
const KeyDesc*
find_key(const KeyTable& table, std::string_view section,
         std::string_view name);

/// The names of the keys of `section` in `table`, in the table's order.
std::vector<std::string>
key_names(const KeyTable& table, std::string_view section);

/// A key's default as a number (the struct defaults of its reader come
/// from here); throws std::logic_error for a default that is not one.
double
key_default(const KeyDesc& key);

/// A refused value: the part of its message that is the same wherever the
/// key is read, "REASON; expected EXPECTED" (REASON: "is out of range",
/// "is not a number", ...).  Its reader puts WHERE: VALUE in front of it
/// with prefixed() (status.h), or with refusal_text() or key_message().
Status
refusal(std::string_view reason, std::string_view expected);

/// "VALUE REASON; expected EXPECTED": a refusal() after the value as its
/// reader shows it (JSON in a scene).
std::string
refusal_text(std::string_view value, const Status& refused);

/// "key 'KEY': 'VALUE' REASON; expected EXPECTED": the failure of a key
/// read from text (a name, a preset file, a command line); OK stays OK.
Status
key_message(std::string_view key, std::string_view value,
            const Status& refused);
/// The same from the reason and what is expected.
Status
bad_value(std::string_view key, std::string_view value, std::string_view reason,
          std::string_view expected);

/// \name Value parsers shared by every key.  Each is OK or fails with the
/// reason alone ("is not a number"), for refusal() or bad_value() to
/// complete.  Numbers are read in the C locale, and NaN and infinities are
/// refused; `out` is unchanged on failure.
/// @{
Status
parse_number(std::string_view text, double& out);
Status
parse_integer(std::string_view text, int64_t& out);
/// Exactly `n` comma-separated numbers.
Status
parse_numbers(std::string_view text, int n, double* out);
/// @}

/// \name Numbers checked against a key's range.
/// @{
/// `v` inside the range of `key`, or its refusal().
Status
check_number(const KeyDesc& key, double v);
/// `text` read as a number of `key` into `out` (unchanged on refusal), or
/// its refusal().
Status
parse_number(const KeyDesc& key, std::string_view text, double& out);
/// The same with the message of a key read from text:
/// "key 'pitch': '95' is out of range; expected a number of degrees in
/// [-90, 90]".
Status
set_number(const KeyDesc& key, std::string_view text, double& out);
/// @}

}  // namespace gardner
