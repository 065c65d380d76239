// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/params.h"

#include "gardner/util/text.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <functional>

namespace gardner {

namespace {

/// A numeric range; the expected-value text of messages is made from it.
struct Range {
    double lo      = -HUGE_VAL;
    double hi      = HUGE_VAL;
    bool lo_closed = true;
    bool hi_closed = true;

    bool contains(double v) const
    {
        return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
    }
    std::string expected(const char* what = "a number") const
    {
        bool has_lo = lo != -HUGE_VAL, has_hi = hi != HUGE_VAL;
        if (has_lo && has_hi)
            return std::string(what) + " in " + (lo_closed ? "[" : "(")
                   + format_number(lo) + ", " + format_number(hi)
                   + (hi_closed ? "]" : ")");
        if (has_lo)
            return std::string(what) + (lo_closed ? " >= " : " > ")
                   + format_number(lo);
        if (has_hi)
            return std::string(what) + (hi_closed ? " <= " : " < ")
                   + format_number(hi);
        return what;
    }
};

const Range kAny {};
const Range kPositive { 0, HUGE_VAL, false, true };
const Range kNonNegative { 0, HUGE_VAL, true, true };
const Range kUnit { 0, 1, true, true };
const Range kOpenUnit { 0, 1, false, false };
const Range kAboveOne { 1, HUGE_VAL, false, true };

using Setter = std::function<std::string(ModelParams&, std::string_view key,
                                         std::string_view value)>;
using Getter = std::function<std::string(const ModelParams&)>;

struct ParamDesc {
    const char* name;
    Setter set;
    Getter get;
};

std::string
number_into(std::string_view key, std::string_view value, const Range& range,
            double& out)
{
    double v;
    std::string why = parse_number(value, v);
    if (!why.empty())
        return bad_value_message(key, value, why, range.expected());
    if (!range.contains(v))
        return bad_value_message(key, value, "is out of range",
                                 range.expected());
    out = v;
    return {};
}

std::string
vec3_into(std::string_view key, std::string_view value, const Range& range,
          glm::dvec3& out)
{
    std::string expected = "three comma-separated numbers x,y,z";
    if (&range != &kAny)
        expected += ", each " + range.expected();
    double v[3];
    std::string why = parse_numbers(value, 3, v);
    if (!why.empty())
        return bad_value_message(key, value, why, expected);
    for (double c : v)
        if (!range.contains(c))
            return bad_value_message(key, value, "is out of range", expected);
    out = glm::dvec3(v[0], v[1], v[2]);
    return {};
}

/// A scalar parameter: `field` picks the double it sets.
template<typename Field>
ParamDesc
number_param(const char* name, const Range& range, Field field)
{
    return { name,
             [&range, field](ModelParams& p, std::string_view k,
                             std::string_view v) {
                 return number_into(k, v, range, field(p));
             },
             [field](const ModelParams& p) {
                 return format_number(field(const_cast<ModelParams&>(p)));
             } };
}

template<typename Field>
ParamDesc
vec3_param(const char* name, const Range& range, Field field)
{
    return { name,
             [&range, field](ModelParams& p, std::string_view k,
                             std::string_view v) {
                 return vec3_into(k, v, range, field(p));
             },
             [field](const ModelParams& p) {
                 return format_vec3(field(const_cast<ModelParams&>(p)));
             } };
}

const std::vector<ParamDesc>&
param_table()
{
    // The the model's order: texture (§3-5), shading (§6), translucency (§7).
    static const std::vector<ParamDesc> table = {
        { "terms",
          [](ModelParams& p, std::string_view k, std::string_view v) {
              const char* expected = "an integer from 1 to 16, or 'auto'";
              if (trim(v) == "auto") {
                  p.texture.terms = 0;
                  return std::string();
              }
              int64_t n;
              std::string why = parse_integer(v, n);
              if (!why.empty())
                  return bad_value_message(k, v, why, expected);
              if (n < 1 || n > kMaxTerms)
                  return bad_value_message(k, v, "is out of range", expected);
              p.texture.terms = int(n);
              return std::string();
          },
          [](const ModelParams& p) {
              return p.texture.terms == 0 ? std::string("auto")
                                          : std::to_string(p.texture.terms);
          } },
        number_param("fx", kPositive,
                     [](ModelParams& p) -> double& { return p.texture.fx; }),
        number_param("fy", kPositive,
                     [](ModelParams& p) -> double& { return p.texture.fy; }),
        number_param("lacunarity", kAboveOne, [](ModelParams& p) -> double& {
            return p.texture.lacunarity;
        }),
        number_param("c1", kPositive,
                     [](ModelParams& p) -> double& { return p.texture.c1; }),
        number_param("gain", kOpenUnit,
                     [](ModelParams& p) -> double& { return p.texture.gain; }),
        { "t0",
          [](ModelParams& p, std::string_view k, std::string_view v) {
              if (trim(v) == "auto") {
                  p.texture.t0.reset();
                  return std::string();
              }
              double t0;
              std::string why = parse_number(v, t0);
              const char* expected = "a number >= 0, or 'auto'";
              if (!why.empty())
                  return bad_value_message(k, v, why, expected);
              if (!(t0 >= 0))
                  return bad_value_message(k, v, "is out of range", expected);
              p.texture.t0 = t0;
              return std::string();
          },
          [](const ModelParams& p) {
              return p.texture.t0 ? format_number(*p.texture.t0)
                                  : std::string("auto");
          } },
        number_param("phase", kNonNegative,
                     [](ModelParams& p) -> double& { return p.texture.phase; }),
        number_param("zphase", kNonNegative, [](ModelParams& p) -> double& {
            return p.texture.zphase;
        }),
        { "seed",
          [](ModelParams& p, std::string_view k, std::string_view v) {
              // Any 64-bit integer: signed values keep their two's-complement
              // bits, so seed=-1 and seed=18446744073709551615 agree.
              std::string_view t = trim(v);
              uint64_t u;
              auto r = std::from_chars(t.data(), t.data() + t.size(), u);
              if (r.ec == std::errc() && r.ptr == t.data() + t.size()
                  && !t.empty()) {
                  p.texture.seed = u;
                  return std::string();
              }
              int64_t s;
              std::string why = parse_integer(v, s);
              if (!why.empty())
                  return bad_value_message(k, v, why, "a 64-bit integer");
              p.texture.seed = uint64_t(s);
              return std::string();
          },
          [](const ModelParams& p) { return std::to_string(p.texture.seed); } },
        vec3_param("offset", kAny, [](ModelParams& p) -> glm::dvec3& {
            return p.texture.offset;
        }),
        number_param("time", kAny,
                     [](ModelParams& p) -> double& { return p.texture.time; }),
        vec3_param("wind", kAny,
                   [](ModelParams& p) -> glm::dvec3& { return p.texture.wind; }),
        number_param("evolve", kAny, [](ModelParams& p) -> double& {
            return p.texture.evolve;
        }),
        { "aa",
          [](ModelParams& p, std::string_view k, std::string_view v) {
              std::string_view t = trim(v);
              static const std::pair<const char*, AAMode> modes[]
                  = { { "none", AAMode::None },
                      { "truncate", AAMode::Truncate },
                      { "fade", AAMode::Fade },
                      { "box", AAMode::Box } };
              for (auto& m : modes)
                  if (t == m.first) {
                      p.texture.aa = m.second;
                      return std::string();
                  }
              return bad_value_message(k, v, "is not a mode",
                                       "one of none, truncate, fade, box");
          },
          [](const ModelParams& p) {
              return std::string(aa_mode_name(p.texture.aa));
          } },
        number_param("aa_cutoff", kPositive, [](ModelParams& p) -> double& {
            return p.texture.aa_cutoff;
        }),
        { "aa_phase",
          [](ModelParams& p, std::string_view k, std::string_view v) {
              std::string_view t = trim(v);
              if (t == "carson")
                  p.texture.aa_phase = AAPhase::Carson;
              else if (t == "filter")
                  p.texture.aa_phase = AAPhase::Filter;
              else
                  return bad_value_message(k, v, "is not a mode",
                                           "filter or carson (model.md §5.2)");
              return std::string();
          },
          [](const ModelParams& p) {
              return std::string(aa_phase_name(p.texture.aa_phase));
          } },
        number_param("ambient", kUnit, [](ModelParams& p) -> double& {
            return p.shading.ambient;
        }),
        number_param("texmix", kUnit, [](ModelParams& p) -> double& {
            return p.shading.texmix;
        }),
        number_param("specmix", kUnit, [](ModelParams& p) -> double& {
            return p.shading.specmix;
        }),
        number_param("shininess", kNonNegative, [](ModelParams& p) -> double& {
            return p.shading.shininess;
        }),
        vec3_param("color", kNonNegative, [](ModelParams& p) -> glm::dvec3& {
            return p.shading.color;
        }),
        number_param("t1", kAny, [](ModelParams& p) -> double& {
            return p.translucency.t1;
        }),
        number_param("t2", kAny, [](ModelParams& p) -> double& {
            return p.translucency.t2;
        }),
        number_param("d", kPositive,
                     [](ModelParams& p) -> double& { return p.translucency.d; }),
        { "coverage",
          [](ModelParams& p, std::string_view k, std::string_view v) {
              if (trim(v) == "unset") {
                  p.translucency.coverage.reset();
                  return std::string();
              }
              double c = 0;
              std::string err = number_into(k, v, kUnit, c);
              if (err.empty())
                  p.translucency.coverage = c;
              return err;
          },
          [](const ModelParams& p) {
              return p.translucency.coverage
                         ? format_number(*p.translucency.coverage)
                         : std::string("unset");
          } },
        number_param("aa_widen", kNonNegative, [](ModelParams& p) -> double& {
            return p.translucency.aa_widen;
        }),
    };
    return table;
}

const ParamDesc*
find_param(std::string_view key)
{
    for (const ParamDesc& d : param_table())
        if (key == d.name)
            return &d;
    return nullptr;
}

}  // namespace



std::string
bad_value_message(std::string_view key, std::string_view value,
                  std::string_view reason, std::string_view expected)
{
    std::string m = "key '";
    m += key;
    m += "': '";
    m += value;
    m += "' ";
    m += reason;
    m += "; expected ";
    m += expected;
    return m;
}



std::string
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
        return std::fabs(std::strtod(std::string(t).c_str(), nullptr)) < 1
                   ? "is too small (below the smallest double)"
                   : "is too large";
    if (t.empty() || !full)
        return "is not a number";
    if (!std::isfinite(v))
        return "is not a finite number";
    out = v;
    return {};
}



std::string
parse_integer(std::string_view text, int64_t& out)
{
    std::string_view t = trim(text);
    if (!t.empty() && t.front() == '+')
        t.remove_prefix(1);
    int64_t v = 0;
    auto r    = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec == std::errc::result_out_of_range)
        return "is too large";
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
        return "is not an integer";
    out = v;
    return {};
}



std::string
parse_numbers(std::string_view text, int n, double* out)
{
    int count = 0;
    std::string_view rest = text;
    while (true) {
        size_t comma = rest.find(',');
        std::string_view item = rest.substr(0, comma);
        if (count < n) {
            std::string why = parse_number(item, out[count]);
            if (!why.empty())
                return "has a component that " + why;
        }
        ++count;
        if (comma == std::string_view::npos)
            break;
        rest.remove_prefix(comma + 1);
    }
    if (count != n)
        return "has " + std::to_string(count) + " component"
               + (count == 1 ? "" : "s");
    return {};
}



const char*
aa_phase_name(AAPhase mode)
{
    return mode == AAPhase::Filter ? "filter" : "carson";
}



const char*
aa_mode_name(AAMode mode)
{
    switch (mode) {
    case AAMode::None: return "none";
    case AAMode::Truncate: return "truncate";
    case AAMode::Fade: return "fade";
    case AAMode::Box: return "box";
    }
    return "fade";
}



bool
is_model_key(std::string_view key)
{
    return find_param(key) != nullptr;
}



std::string
set_param(ModelParams& params, std::string_view key, std::string_view value)
{
    const ParamDesc* d = find_param(key);
    if (!d)
        return "unknown key '" + std::string(key) + "'";
    return d->set(params, key, value);
}



std::vector<std::pair<std::string, std::string>>
param_strings(const ModelParams& params)
{
    std::vector<std::pair<std::string, std::string>> out;
    for (const ParamDesc& d : param_table())
        out.emplace_back(d.name, d.get(params));
    return out;
}



std::vector<std::string>
model_keys()
{
    std::vector<std::string> keys;
    for (const ParamDesc& d : param_table())
        keys.emplace_back(d.name);
    return keys;
}



std::string
to_string(const ModelParams& params)
{
    std::string s;
    for (auto& kv : param_strings(params)) {
        if (!s.empty())
            s += ' ';
        s += kv.first + '=' + kv.second;
    }
    return s;
}

}  // namespace gardner

namespace gardner {

std::string
validate(const ModelParams& params)
{
    ModelParams scratch;
    for (auto& kv : param_strings(params)) {
        std::string err = set_param(scratch, kv.first, kv.second);
        if (!err.empty())
            return err;
    }
    return {};
}

}  // namespace gardner
