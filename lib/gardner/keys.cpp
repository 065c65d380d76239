// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/keys.h"

#include "gardner/util/text.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace gardner {

namespace {

    using namespace key_ranges;

    KeyTable model_keys()
    {
        using T       = KeyType;
        const char* m = "model";
        return {
            // model.md §3-5: the texture function, its animation and filtering.
            typed_key(m, "terms", T::Int, { 1, 16, true, true }, "6",
                      "an integer from 1 to 16, or 'auto'",
                      "n, sine terms per series; `auto` (§5.4)"),
            real_key(m, "fx", kPositive, "1", nullptr,
                     "base frequency of term 1, cycles per unit"),
            real_key(m, "fy", kPositive, "1", nullptr,
                     "base frequency of term 1, cycles per unit"),
            real_key(m, "lacunarity", kAboveOne, "2", nullptr,
                     "frequency ratio of consecutive terms (eq. 4)"),
            real_key(m, "c1", kPositive, "1", nullptr,
                     "amplitude C1 of term 1 (eq. 5)"),
            real_key(m, "gain", kOpenUnit, "0.707", nullptr,
                     "amplitude ratio C(i+1)/C(i) (eq. 5)"),
            with_expected(real_key(m, "t0", kNonNegative, "auto", nullptr,
                                   "contrast offset T0; `auto` = ΣC_i"),
                          "a number >= 0, or 'auto'"),
            real_key(m, "phase", kNonNegative, "π/2", nullptr,
                     "phase-shift amplitude (eq. 6)"),
            real_key(m, "zphase", kNonNegative, "π", nullptr,
                     "3-D phase-shift amplitude (eq. 7)"),
            typed_key(m, "seed", T::Int, kAny, "0", "a 64-bit integer",
                      "random phases; 0 is the paper's texture exactly"),
            typed_key(m, "offset", T::Vec3, kAny, "0,0,0", nullptr,
                      "translation of texture space"),
            real_key(m, "time", kAny, "0", nullptr, "seconds (§4)"),
            typed_key(m, "wind", T::Vec3, kAny, "0,0,0", nullptr,
                      "units per second (§4)"),
            real_key(m, "evolve", kAny, "0", nullptr, "radians per second (§4)"),
            choice_key(m, "aa", "box", "none, truncate, fade, box",
                       "weighting mode (§5.3)"),
            real_key(m, "aa_cutoff", kPositive, "1", nullptr,
                     "q, scales the cut-off (§5.3)"),
            with_expected(choice_key(m, "aa_phase", "sidebands",
                                     "filter, carson, sidebands",
                                     "filtering of the phase modulation (§5.2)"),
                          "filter, carson or sidebands (model.md §5.2)"),
            // model.md §6: shading, eq. 8.
            real_key(m, "ambient", kUnit, "0.5", nullptr, "ambient reflection"),
            real_key(m, "texmix", kUnit, "0.4", nullptr,
                     "fraction of texture shading"),
            real_key(m, "specmix", kUnit, "0.25", nullptr,
                     "fraction of specular reflection"),
            real_key(m, "shininess", kNonNegative, "8", nullptr,
                     "Phong exponent of Is"),
            typed_key(m, "color", T::Vec3, kNonNegative, "1,1,1", nullptr,
                      "linear RGB in the working colour space"),
            // model.md §7: translucency, eq. 9 and 11.
            real_key(m, "t1", kAny, "0.25", nullptr, "threshold T1"),
            real_key(m, "t2", kAny, "0.45", nullptr, "threshold T2 at the limb"),
            real_key(m, "d", kPositive, "0.25", nullptr,
                     "range D of T over which TR goes from 1 to 0"),
            real_key(m, "coverage", kUnit, "unset", nullptr,
                     "fraction of the plane not fully transparent; `unset`"),
            real_key(m, "aa_widen", kNonNegative, "12", nullptr,
                     "widening of the translucency ramp (§5.5)"),
            with_expected(choice_key(m, "aa_ramp", "expect",
                                     "expect, widen, none",
                                     "translucency of the filtered T (§5.5)"),
                          "expect, widen or none (model.md §5.5)"),

        };
    }

}  // namespace

std::string
Range::text() const
{
    if (bounded_below() && bounded_above())
        return std::string("in ") + (lo_closed ? "[" : "(") + format_number(lo)
               + ", " + format_number(hi) + (hi_closed ? "]" : ")");
    if (bounded_below())
        return (lo_closed ? ">= " : "> ") + format_number(lo);
    if (bounded_above())
        return (hi_closed ? "<= " : "< ") + format_number(hi);
    return {};
}

std::string
KeyDesc::expected_text() const
{
    if (expected)
        return expected;
    std::string range_part = range.text();
    std::string s;
    switch (type) {
    case KeyType::Int:
        s = "an integer";
        if (!range_part.empty())
            s += " " + range_part;
        break;
    case KeyType::Real:
        s = noun ? noun : "a number";
        if (!range_part.empty())
            s += " " + range_part;
        break;
    case KeyType::Vec3:
        s = "three comma-separated numbers x,y,z";
        if (!range_part.empty())
            s += ", each a number " + range_part;
        break;
    case KeyType::Enum:
        s = std::string("one of ") + (choices ? choices : "");
        break;
    case KeyType::Bool: s = "0 or 1"; break;
    case KeyType::Size:
        s = "WxH with W and H integers from " + format_number(range.lo) + " to "
            + format_number(range.hi);
        break;
    case KeyType::String: s = "a non-empty string"; break;
    case KeyType::List: s = description; break;
    }
    if (note)
        s += std::string(" (") + note + ")";
    return s;
}

std::string
KeyDesc::range_text() const
{
    if ((type == KeyType::Int || type == KeyType::Size) && range.bounded_below()
        && range.bounded_above())
        return format_number(range.lo) + ".." + format_number(range.hi);
    std::string t = range.text();
    if (t.compare(0, 3, "in ") == 0)
        t.erase(0, 3);
    return t;
}

KeyDesc
real_key(const char* section, const char* name, Range range, const char* def,
         const char* noun, const char* description)
{
    KeyDesc k { section, name, KeyType::Real, range, def };
    k.noun        = noun;
    k.description = description;
    return k;
}

KeyDesc
typed_key(const char* section, const char* name, KeyType type, Range range,
          const char* def, const char* expected, const char* description)
{
    KeyDesc k { section, name, type, range, def };
    k.expected    = expected;
    k.description = description;
    return k;
}

KeyDesc
choice_key(const char* section, const char* name, const char* def,
           const char* choices, const char* description)
{
    KeyDesc k { section, name, KeyType::Enum, key_ranges::kAny, def };
    k.choices     = choices;
    k.description = description;
    return k;
}

KeyDesc
with_expected(KeyDesc k, const char* expected)
{
    k.expected = expected;
    return k;
}

KeyDesc
with_note(KeyDesc k, const char* note)
{
    k.note = note;
    return k;
}

namespace {
    /// The tables registered so far, by order: the model's first.
    struct Registry {
        std::mutex mutex;
        std::map<int, std::unique_ptr<const KeyTable>> tables;
    };
    Registry& registry()
    {
        static Registry r;
        return r;
    }
}  // namespace

const KeyTable&
registered_key_table(KeyTableOrder order, KeyTable (*make)())
{
    Registry& r = registry();
    {
        std::lock_guard<std::mutex> lock(r.mutex);
        auto it = r.tables.find(order);
        if (it != r.tables.end())
            return *it->second;
    }
    // Built outside the lock, which `make` may need (key_default()).
    auto table = std::make_unique<const KeyTable>(make());
    std::lock_guard<std::mutex> lock(r.mutex);
    return *r.tables.emplace(order, std::move(table)).first->second;
}

const KeyTable&
model_key_table()
{
    return registered_key_table(kModelKeys, model_keys);
}

KeyTable
key_table()
{
    model_key_table();
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    KeyTable all;
    for (const auto& [order, table] : r.tables)
        all.insert(all.end(), table->begin(), table->end());
    return all;
}

const KeyDesc*
find_key(std::string_view section, std::string_view name)
{
    model_key_table();
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& [order, t] : r.tables)
        if (const KeyDesc* k = find_key(*t, section, name))
            return k;
    return nullptr;
}

std::vector<std::string>
key_names(std::string_view section)
{
    std::vector<std::string> names;
    for (const KeyDesc& k : key_table())
        if (section == k.section)
            names.emplace_back(k.name);
    return names;
}

const KeyDesc*
find_key(const KeyTable& table, std::string_view section, std::string_view name)
{
    for (const KeyDesc& k : table)
        if (section == k.section && name == k.name)
            return &k;
    return nullptr;
}

std::vector<std::string>
key_names(const KeyTable& table, std::string_view section)
{
    std::vector<std::string> names;
    for (const KeyDesc& k : table)
        if (section == k.section)
            names.emplace_back(k.name);
    return names;
}

double
key_default(const KeyDesc& key)
{
    double v = 0;
    if (!parse_number(key.default_value, v).ok())
        throw std::logic_error(std::string("key '") + key.name
                               + "': its default '" + key.default_value
                               + "' is not a number");
    return v;
}

Status
refusal(std::string_view reason, std::string_view expected)
{
    return Status::error(std::string(reason) + "; expected "
                         + std::string(expected));
}

std::string
refusal_text(std::string_view value, const Status& refused)
{
    return std::string(value) + ' ' + refused.message();
}

Status
key_message(std::string_view key, std::string_view value, const Status& refused)
{
    return refused.prefixed("key '" + std::string(key) + "': '"
                            + std::string(value) + "' ");
}

Status
bad_value(std::string_view key, std::string_view value, std::string_view reason,
          std::string_view expected)
{
    return key_message(key, value, refusal(reason, expected));
}

Status
parse_number(std::string_view text, double& out)
{
    std::string_view t = trim(text);
    if (!t.empty() && t.front() == '+')
        t.remove_prefix(1);
    double v  = 0;
    auto r    = std::from_chars(t.data(), t.data() + t.size(), v);
    bool full = r.ec == std::errc() && r.ptr == t.data() + t.size();
    // from_chars reports overflow and underflow alike: say which one (a
    // value like 1e-400 is not "too large").
    if (r.ec == std::errc::result_out_of_range)
        return Status::error(
            std::fabs(std::strtod(std::string(t).c_str(), nullptr)) < 1
                ? "is too small (below the smallest double)"
                : "is too large");
    if (t.empty() || !full)
        return Status::error("is not a number");
    if (!std::isfinite(v))
        return Status::error("is not a finite number");
    out = v;
    return {};
}

Status
parse_integer(std::string_view text, int64_t& out)
{
    std::string_view t = trim(text);
    if (!t.empty() && t.front() == '+')
        t.remove_prefix(1);
    int64_t v = 0;
    auto r    = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec == std::errc::result_out_of_range)
        return Status::error("is too large");
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
        return Status::error("is not an integer");
    out = v;
    return {};
}

Status
parse_numbers(std::string_view text, int n, double* out)
{
    int count             = 0;
    std::string_view rest = text;
    while (true) {
        size_t comma          = rest.find(',');
        std::string_view item = rest.substr(0, comma);
        if (count < n) {
            Status s = parse_number(item, out[count]);
            if (!s.ok())
                return s.prefixed("has a component that ");
        }
        ++count;
        if (comma == std::string_view::npos)
            break;
        rest.remove_prefix(comma + 1);
    }
    if (count != n)
        return Status::error("has " + std::to_string(count) + " component"
                             + (count == 1 ? "" : "s"));
    return {};
}

Status
check_number(const KeyDesc& key, double v)
{
    if (!std::isfinite(v))
        return refusal("is not a finite number", key.expected_text());
    if (!key.range.contains(v))
        return refusal("is out of range", key.expected_text());
    return {};
}

Status
parse_number(const KeyDesc& key, std::string_view text, double& out)
{
    double v = 0;
    if (Status s = parse_number(text, v); !s.ok())
        return refusal(s.message(), key.expected_text());
    Status s = check_number(key, v);
    if (s.ok())
        out = v;
    return s;
}

Status
set_number(const KeyDesc& key, std::string_view text, double& out)
{
    return key_message(key.name, text, parse_number(key, text, out));
}

}  // namespace gardner
