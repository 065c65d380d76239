// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/params.h"

#include "gardner/util/suggest.h"
#include "gardner/util/text.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <functional>

namespace gardner {

namespace {

    using Setter = std::function<Status(ModelParams&, const KeyDesc& key,
                                        std::string_view value)>;
    using Getter = std::function<std::string(const ModelParams&)>;

    /// A model key: its entry in the key table, and how it is set and printed.
    struct ParamDesc {
        const KeyDesc* key;
        Setter set;
        Getter get;
    };

    const KeyDesc& model_key(const char* name)
    {
        // Every name below is in the key table; test_key_tables.cpp checks
        // that the two list the same keys.
        return *find_key(model_key_table(), "model", name);
    }

    Status vec3_into(const KeyDesc& key, std::string_view value,
                     glm::dvec3& out)
    {
        double v[3];
        if (Status s = parse_numbers(value, 3, v); !s.ok())
            return refusal(s.message(), key.expected_text());
        for (double c : v)
            if (!key.range.contains(c))
                return refusal("is out of range", key.expected_text());
        out = glm::dvec3(v[0], v[1], v[2]);
        return {};
    }

    /// A scalar parameter: `field` picks the double it sets.
    template<typename Field>
    ParamDesc number_param(const char* name, Field field)
    {
        return { &model_key(name),
                 [field](ModelParams& p, const KeyDesc& k, std::string_view v) {
                     return parse_number(k, v, field(p));
                 },
                 [field](const ModelParams& p) {
                     return format_number(field(const_cast<ModelParams&>(p)));
                 } };
    }

    template<typename Field> ParamDesc vec3_param(const char* name, Field field)
    {
        return { &model_key(name),
                 [field](ModelParams& p, const KeyDesc& k, std::string_view v) {
                     return vec3_into(k, v, field(p));
                 },
                 [field](const ModelParams& p) {
                     return format_vec3(field(const_cast<ModelParams&>(p)));
                 } };
    }

    const std::vector<ParamDesc>& param_table()
    {
        // The model's order: texture (§3-5), shading (§6), translucency (§7).
        static const std::vector<ParamDesc> table = {
            { &model_key("terms"),
              [](ModelParams& p, const KeyDesc& k, std::string_view v) {
                  if (trim(v) == "auto") {
                      p.texture.terms = 0;
                      return Status();
                  }
                  int64_t n;
                  if (Status s = parse_integer(v, n); !s.ok())
                      return refusal(s.message(), k.expected_text());
                  if (!k.range.contains(double(n)))
                      return refusal("is out of range", k.expected_text());
                  p.texture.terms = int(n);
                  return Status();
              },
              [](const ModelParams& p) {
                  return p.texture.terms == 0 ? std::string("auto")
                                              : std::to_string(p.texture.terms);
              } },
            number_param("fx",
                         [](ModelParams& p) -> double& { return p.texture.fx; }),
            number_param("fy",
                         [](ModelParams& p) -> double& { return p.texture.fy; }),
            number_param("lacunarity",
                         [](ModelParams& p) -> double& {
                             return p.texture.lacunarity;
                         }),
            number_param("c1",
                         [](ModelParams& p) -> double& { return p.texture.c1; }),
            number_param("gain",
                         [](ModelParams& p) -> double& {
                             return p.texture.gain;
                         }),
            { &model_key("t0"),
              [](ModelParams& p, const KeyDesc& k, std::string_view v) {
                  if (trim(v) == "auto") {
                      p.texture.t0.reset();
                      return Status();
                  }
                  double t0 = 0;
                  Status r  = parse_number(k, v, t0);
                  if (r.ok())
                      p.texture.t0 = t0;
                  return r;
              },
              [](const ModelParams& p) {
                  return p.texture.t0 ? format_number(*p.texture.t0)
                                      : std::string("auto");
              } },
            number_param("phase",
                         [](ModelParams& p) -> double& {
                             return p.texture.phase;
                         }),
            number_param("zphase",
                         [](ModelParams& p) -> double& {
                             return p.texture.zphase;
                         }),
            { &model_key("seed"),
              [](ModelParams& p, const KeyDesc& k, std::string_view v) {
                  // Any 64-bit integer: signed values keep their two's-complement
                  // bits, so seed=-1 and seed=18446744073709551615 agree.
                  std::string_view t = trim(v);
                  uint64_t u;
                  auto r = std::from_chars(t.data(), t.data() + t.size(), u);
                  if (r.ec == std::errc() && r.ptr == t.data() + t.size()
                      && !t.empty()) {
                      p.texture.seed = u;
                      return Status();
                  }
                  int64_t n;
                  if (Status s = parse_integer(v, n); !s.ok())
                      return refusal(s.message(), k.expected_text());
                  p.texture.seed = uint64_t(n);
                  return Status();
              },
              [](const ModelParams& p) {
                  return std::to_string(p.texture.seed);
              } },
            vec3_param("offset",
                       [](ModelParams& p) -> glm::dvec3& {
                           return p.texture.offset;
                       }),
            number_param("time",
                         [](ModelParams& p) -> double& {
                             return p.texture.time;
                         }),
            vec3_param("wind",
                       [](ModelParams& p) -> glm::dvec3& {
                           return p.texture.wind;
                       }),
            number_param("evolve",
                         [](ModelParams& p) -> double& {
                             return p.texture.evolve;
                         }),
            { &model_key("aa"),
              [](ModelParams& p, const KeyDesc& k, std::string_view v) {
                  std::string_view t = trim(v);
                  static const std::pair<const char*, AAMode> modes[]
                      = { { "none", AAMode::None },
                          { "truncate", AAMode::Truncate },
                          { "fade", AAMode::Fade },
                          { "box", AAMode::Box } };
                  for (auto& m : modes)
                      if (t == m.first) {
                          p.texture.aa = m.second;
                          return Status();
                      }
                  return refusal("is not a mode", k.expected_text());
              },
              [](const ModelParams& p) {
                  return std::string(aa_mode_name(p.texture.aa));
              } },
            number_param("aa_cutoff",
                         [](ModelParams& p) -> double& {
                             return p.texture.aa_cutoff;
                         }),
            { &model_key("aa_phase"),
              [](ModelParams& p, const KeyDesc& k, std::string_view v) {
                  std::string_view t = trim(v);
                  if (t == "carson")
                      p.texture.aa_phase = AAPhase::Carson;
                  else if (t == "filter")
                      p.texture.aa_phase = AAPhase::Filter;
                  else if (t == "sidebands")
                      p.texture.aa_phase = AAPhase::Sidebands;
                  else
                      return refusal("is not a mode", k.expected_text());
                  return Status();
              },
              [](const ModelParams& p) {
                  return std::string(aa_phase_name(p.texture.aa_phase));
              } },
            number_param("ambient",
                         [](ModelParams& p) -> double& {
                             return p.shading.ambient;
                         }),
            number_param("texmix",
                         [](ModelParams& p) -> double& {
                             return p.shading.texmix;
                         }),
            number_param("specmix",
                         [](ModelParams& p) -> double& {
                             return p.shading.specmix;
                         }),
            number_param("shininess",
                         [](ModelParams& p) -> double& {
                             return p.shading.shininess;
                         }),
            vec3_param("color",
                       [](ModelParams& p) -> glm::dvec3& {
                           return p.shading.color;
                       }),
            number_param("t1",
                         [](ModelParams& p) -> double& {
                             return p.translucency.t1;
                         }),
            number_param("t2",
                         [](ModelParams& p) -> double& {
                             return p.translucency.t2;
                         }),
            number_param("d",
                         [](ModelParams& p) -> double& {
                             return p.translucency.d;
                         }),
            { &model_key("coverage"),
              [](ModelParams& p, const KeyDesc& k, std::string_view v) {
                  if (trim(v) == "unset") {
                      p.translucency.coverage.reset();
                      return Status();
                  }
                  double c = 0;
                  Status r = parse_number(k, v, c);
                  if (r.ok())
                      p.translucency.coverage = c;
                  return r;
              },
              [](const ModelParams& p) {
                  return p.translucency.coverage
                             ? format_number(*p.translucency.coverage)
                             : std::string("unset");
              } },
            number_param("aa_widen",
                         [](ModelParams& p) -> double& {
                             return p.translucency.aa_widen;
                         }),
            { &model_key("aa_ramp"),
              [](ModelParams& p, const KeyDesc& k, std::string_view v) {
                  std::string_view t = trim(v);
                  static const std::pair<const char*, AARamp> modes[]
                      = { { "expect", AARamp::Expect },
                          { "widen", AARamp::Widen },
                          { "none", AARamp::None } };
                  for (auto& m : modes)
                      if (t == m.first) {
                          p.translucency.aa_ramp = m.second;
                          return Status();
                      }
                  return refusal("is not a mode", k.expected_text());
              },
              [](const ModelParams& p) {
                  return std::string(aa_ramp_name(p.translucency.aa_ramp));
              } },
        };
        return table;
    }

    const ParamDesc* find_param(std::string_view key)
    {
        for (const ParamDesc& d : param_table())
            if (key == d.key->name)
                return &d;
        return nullptr;
    }

}  // namespace



const char*
aa_phase_name(AAPhase mode)
{
    switch (mode) {
    case AAPhase::Carson: return "carson";
    case AAPhase::Filter: return "filter";
    case AAPhase::Sidebands: return "sidebands";
    }
    return "filter";
}



const char*
aa_ramp_name(AARamp mode)
{
    switch (mode) {
    case AARamp::Expect: return "expect";
    case AARamp::Widen: return "widen";
    case AARamp::None: return "none";
    }
    return "widen";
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



Status
set_param(ModelParams& params, std::string_view key, std::string_view value)
{
    const ParamDesc* d = find_param(key);
    if (!d) {
        std::vector<std::string> names = model_keys();
        std::string accepted;
        for (const std::string& k : names)
            accepted += (accepted.empty() ? "" : ", ") + k;
        return Status::error(unknown_key_text(key, "", names, accepted));
    }
    return key_message(key, value, d->set(params, *d->key, value));
}



Status
set_param_checked(ModelParams& params, std::string_view key,
                  std::string_view value)
{
    const ParamDesc* d = find_param(key);
    if (!d) {
        std::string names;
        for (const ParamDesc& p : param_table())
            names += (names.empty() ? "" : ", ") + std::string(p.key->name);
        return refusal("is not a model key", "one of " + names);
    }
    return d->set(params, *d->key, value);
}



std::vector<std::pair<std::string, std::string>>
param_strings(const ModelParams& params)
{
    std::vector<std::pair<std::string, std::string>> out;
    for (const ParamDesc& d : param_table())
        out.emplace_back(d.key->name, d.get(params));
    return out;
}



std::vector<std::string>
model_keys()
{
    std::vector<std::string> keys;
    for (const ParamDesc& d : param_table())
        keys.emplace_back(d.key->name);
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

Status
validate(const ModelParams& params)
{
    ModelParams scratch;
    for (auto& kv : param_strings(params))
        if (Status s = set_param(scratch, kv.first, kv.second); !s.ok())
            return s;
    return {};
}

}  // namespace gardner
