// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The one parser and validator of parameters (params.h), the key=value
// splitter (key_values.h) and the plug-in's `gardner:` names (gardner_name.h).

#include "gardner/key_values.h"
#include "gardner/params.h"

#include "gardner_name.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace gardner;
using Catch::Matchers::Contains;

namespace {

const double kTestPi = 3.14159265358979323846;

/// Bitwise equality of doubles (so -0 != 0 and NaN == NaN of same bits).
bool
same_bits(double a, double b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool
same_bits(const glm::dvec3& a, const glm::dvec3& b)
{
    return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

bool
same_bits(const std::optional<double>& a, const std::optional<double>& b)
{
    return a.has_value() == b.has_value() && (!a || same_bits(*a, *b));
}

/// The name of the first field that differs, or "".
std::string
first_difference(const ModelParams& a, const ModelParams& b)
{
    const TextureParams &s = a.texture, &t = b.texture;
#define GARDNER_CMP(name, x, y) \
    if (!same_bits(x, y))       \
        return name;
    if (s.terms != t.terms)
        return "terms";
    GARDNER_CMP("fx", s.fx, t.fx)
    GARDNER_CMP("fy", s.fy, t.fy)
    GARDNER_CMP("lacunarity", s.lacunarity, t.lacunarity)
    GARDNER_CMP("c1", s.c1, t.c1)
    GARDNER_CMP("gain", s.gain, t.gain)
    GARDNER_CMP("t0", s.t0, t.t0)
    GARDNER_CMP("phase", s.phase, t.phase)
    GARDNER_CMP("zphase", s.zphase, t.zphase)
    if (s.seed != t.seed)
        return "seed";
    GARDNER_CMP("offset", s.offset, t.offset)
    GARDNER_CMP("time", s.time, t.time)
    GARDNER_CMP("wind", s.wind, t.wind)
    GARDNER_CMP("evolve", s.evolve, t.evolve)
    if (s.aa != t.aa)
        return "aa";
    GARDNER_CMP("aa_cutoff", s.aa_cutoff, t.aa_cutoff)
    if (s.aa_phase != t.aa_phase)
        return "aa_phase";
    GARDNER_CMP("ambient", a.shading.ambient, b.shading.ambient)
    GARDNER_CMP("texmix", a.shading.texmix, b.shading.texmix)
    GARDNER_CMP("specmix", a.shading.specmix, b.shading.specmix)
    GARDNER_CMP("shininess", a.shading.shininess, b.shading.shininess)
    GARDNER_CMP("color", a.shading.color, b.shading.color)
    GARDNER_CMP("t1", a.translucency.t1, b.translucency.t1)
    GARDNER_CMP("t2", a.translucency.t2, b.translucency.t2)
    GARDNER_CMP("d", a.translucency.d, b.translucency.d)
    GARDNER_CMP("coverage", a.translucency.coverage, b.translucency.coverage)
    GARDNER_CMP("aa_widen", a.translucency.aa_widen, b.translucency.aa_widen)
    if (a.translucency.aa_ramp != b.translucency.aa_ramp)
        return "aa_ramp";
#undef GARDNER_CMP
    return "";
}

/// The the model's names, in the model's order (§3, §4, §5, §6, §7), with the two
/// keys beyond it, aa_phase (by the other §5 keys) and aa_widen and aa_ramp
/// (last).
const std::vector<std::string> kSpecNames
    = { "terms",  "fx",       "fy",        "lacunarity", "c1",       "gain",
        "t0",     "phase",    "zphase",    "seed",       "offset",   "time",
        "wind",   "evolve",   "aa",        "aa_cutoff",  "aa_phase", "ambient",
        "texmix", "specmix",  "shininess", "color",      "t1",       "t2",
        "d",      "coverage", "aa_widen",  "aa_ramp" };

/// A value that differs from every default, to see set_param().message() store.
ModelParams
unusual_params()
{
    ModelParams p;
    TextureParams& t        = p.texture;
    t.terms                 = 11;
    t.fx                    = 0.37;
    t.fy                    = 2.0 / 3.0;
    t.lacunarity            = 2.6180339887;
    t.c1                    = 0.1 + 0.2;  // not a short decimal
    t.gain                  = 0.55;
    t.t0                    = 1.25;
    t.phase                 = 0.1;
    t.zphase                = 1e-300;
    t.seed                  = 0xdeadbeefcafef00dull;
    t.offset                = { -1e5, 1.0 / 3.0, 7.5e-8 };
    t.time                  = -2.5;
    t.wind                  = { 3, -4, 1e10 };
    t.evolve                = 0.3;
    t.aa                    = AAMode::Truncate;  // not the default box
    t.aa_cutoff             = 0.8;
    t.aa_phase              = AAPhase::Carson;  // not the default sidebands
    p.shading.ambient       = 0.125;
    p.shading.texmix        = 1;
    p.shading.specmix       = 0;
    p.shading.shininess     = 31.5;
    p.shading.color         = { 0.2, 0.7, 1.9 };
    p.translucency.t1       = -0.1;
    p.translucency.t2       = 0.9;
    p.translucency.d        = 0.05;
    p.translucency.coverage = 0.6;
    p.translucency.aa_widen = 12.5;
    p.translucency.aa_ramp  = AARamp::Widen;  // not the default expect
    return p;
}

std::string
value_of(const ModelParams& p, const std::string& key)
{
    for (auto& kv : param_strings(p))
        if (kv.first == key)
            return kv.second;
    return "<missing>";
}

std::vector<double>
numbers(const std::string& text)
{
    std::vector<double> out;
    size_t start = 0;
    while (true) {
        size_t comma = text.find(',', start);
        out.push_back(std::stod(text.substr(start, comma - start)));
        if (comma == std::string::npos)
            break;
        start = comma + 1;
    }
    return out;
}

}  // namespace



TEST_CASE("Params: the model keys are the model's names in its order",
          "[params]")
{
    CHECK(model_keys() == kSpecNames);
    for (const std::string& k : kSpecNames) {
        CAPTURE(k);
        CHECK(is_model_key(k));
    }
    CHECK_FALSE(is_model_key("res"));
    CHECK_FALSE(is_model_key("window"));
    CHECK_FALSE(is_model_key("Gain"));
    CHECK_FALSE(is_model_key(""));
    auto strings = param_strings(ModelParams());
    REQUIRE(strings.size() == kSpecNames.size());
    for (size_t i = 0; i < strings.size(); ++i)
        CHECK(strings[i].first == kSpecNames[i]);
}



TEST_CASE("Params: param_strings of the defaults lists the model defaults",
          "[params]")
{
    ModelParams p;
    struct Num {
        const char* key;
        double value;
    };
    const Num scalars[]
        = { { "fx", 1 },           { "fy", 1 },        { "lacunarity", 2 },
            { "c1", 1 },           { "gain", 0.707 },  { "phase", kTestPi / 2 },
            { "zphase", kTestPi }, { "time", 0 },      { "evolve", 0 },
            { "aa_cutoff", 1 },    { "ambient", 0.5 }, { "texmix", 0.4 },
            { "specmix", 0.25 },   { "shininess", 8 }, { "t1", 0.25 },
            { "t2", 0.45 },        { "d", 0.25 },      { "aa_widen", 12 } };
    for (const Num& n : scalars) {
        CAPTURE(n.key, value_of(p, n.key));
        CHECK(std::stod(value_of(p, n.key)) == n.value);
    }
    CHECK(value_of(p, "terms") == "6");
    CHECK(value_of(p, "t0") == "auto");
    CHECK(value_of(p, "seed") == "0");
    CHECK(value_of(p, "aa") == "box");              // model.md §5.6
    CHECK(value_of(p, "aa_phase") == "sidebands");  // SPEC 5.7: revision 3
    CHECK(value_of(p, "aa_ramp") == "expect");
    CHECK(numbers(value_of(p, "offset")) == std::vector<double> { 0, 0, 0 });
    CHECK(numbers(value_of(p, "wind")) == std::vector<double> { 0, 0, 0 });
    CHECK(numbers(value_of(p, "color")) == std::vector<double> { 1, 1, 1 });
    CHECK_FALSE(p.translucency.coverage.has_value());
}



TEST_CASE("Params: every model name accepts its default", "[params]")
{
    const std::pair<const char*, const char*> defaults[]
        = { { "terms", "6" },
            { "fx", "1" },
            { "fy", "1" },
            { "lacunarity", "2" },
            { "c1", "1" },
            { "gain", "0.707" },
            { "t0", "auto" },
            { "phase", "1.5707963267948966" },
            { "zphase", "3.141592653589793" },
            { "seed", "0" },
            { "offset", "0,0,0" },
            { "time", "0" },
            { "wind", "0,0,0" },
            { "evolve", "0" },
            { "aa", "box" },
            { "aa_cutoff", "1" },
            { "aa_phase", "sidebands" },
            { "ambient", "0.5" },
            { "texmix", "0.4" },
            { "specmix", "0.25" },
            { "shininess", "8" },
            { "color", "1,1,1" },
            { "t1", "0.25" },
            { "t2", "0.45" },
            { "d", "0.25" },
            { "aa_widen", "12" },
            { "aa_ramp", "expect" } };
    ModelParams p = unusual_params();
    for (auto& kv : defaults) {
        CAPTURE(kv.first, kv.second);
        CHECK(set_param(p, kv.first, kv.second).message() == "");
    }
    ModelParams want;
    want.translucency.coverage = p.translucency.coverage;  // no default
    CHECK(first_difference(p, want) == "");
    CHECK(set_param(p, "coverage", "0.5").message() == "");
    REQUIRE(p.translucency.coverage);
    CHECK(*p.translucency.coverage == 0.5);
}



TEST_CASE("Params: out-of-range values are refused with key, value, range",
          "[params]")
{
    struct Bad {
        const char* key;
        const char* value;
        const char* expected;
    };
    const Bad cases[] = {
        { "terms", "0", "an integer from 1 to 16, or 'auto'" },
        { "terms", "17", "an integer from 1 to 16, or 'auto'" },
        { "terms", "-3", "an integer from 1 to 16, or 'auto'" },
        { "fx", "0", "a number > 0" },
        { "fy", "-2", "a number > 0" },
        { "lacunarity", "1", "a number > 1" },
        { "lacunarity", "0.5", "a number > 1" },
        { "c1", "0", "a number > 0" },
        { "gain", "1.5", "a number in (0, 1)" },
        { "gain", "1", "a number in (0, 1)" },
        { "gain", "0", "a number in (0, 1)" },
        { "t0", "-1", "a number >= 0, or 'auto'" },
        { "phase", "-0.5", "a number >= 0" },
        { "zphase", "-1e-9", "a number >= 0" },
        { "aa_cutoff", "0", "a number > 0" },
        { "d", "0", "a number > 0" },
        { "coverage", "1.5", "a number in [0, 1]" },
        { "coverage", "-0.1", "a number in [0, 1]" },
        { "aa_widen", "-1", "a number >= 0" },
        { "color", "1,-1,1",
          "three comma-separated numbers x,y,z, each a number >= 0" },
    };
    for (const Bad& b : cases) {
        CAPTURE(b.key, b.value);
        ModelParams p     = unusual_params();
        std::string error = set_param(p, b.key, b.value).message();
        CHECK(error
              == std::string("key '") + b.key + "': '" + b.value
                     + "' is out of range; expected " + b.expected);
        CHECK(first_difference(p, unusual_params()) == "");  // unchanged
    }
    ModelParams p;
    CHECK(set_param(p, "gain", "1.5").message()
          == "key 'gain': '1.5' is out of range; expected a number in (0, 1)");
}



TEST_CASE("Params: NaN, infinities and non-numbers are refused", "[params]")
{
    const char* numeric[] = { "fx",     "fy",      "lacunarity", "c1",
                              "gain",   "t0",      "phase",      "zphase",
                              "time",   "evolve",  "aa_cutoff",  "ambient",
                              "texmix", "specmix", "shininess",  "t1",
                              "t2",     "d",       "coverage",   "terms",
                              "seed" };
    const char* bad[]     = { "nan", "NaN",  "inf",  "-inf",  "infinity", "abc",
                              "",    "1.5x", "0x10", "1e999", "1,2",      " " };
    for (const char* key : numeric)
        for (const char* value : bad) {
            CAPTURE(key, value);
            ModelParams p     = unusual_params();
            std::string error = set_param(p, key, value).message();
            CHECK_THAT(error, Contains(std::string("key '") + key + "'"));
            CHECK_THAT(error, Contains(std::string("'") + value + "'"));
            CHECK_THAT(error, Contains("expected"));
            CHECK(first_difference(p, unusual_params()) == "");
        }
    ModelParams p;
    CHECK(set_param(p, "fx", "abc").message()
          == "key 'fx': 'abc' is not a number; expected a number > 0");
    CHECK(set_param(p, "fx", "nan").message()
          == "key 'fx': 'nan' is not a finite number; expected a number > 0");
    CHECK(set_param(p, "terms", "6.5").message()
          == "key 'terms': '6.5' is not an integer; expected an integer from "
             "1 to 16, or 'auto'");
}



TEST_CASE("Params: terms accepts 1..16 and auto", "[params]")
{
    ModelParams p;
    for (int n = 1; n <= 16; ++n) {
        CHECK(set_param(p, "terms", std::to_string(n)).message() == "");
        CHECK(p.texture.terms == n);
    }
    CHECK(set_param(p, "terms", "auto").message() == "");
    CHECK(p.texture.terms == 0);
    CHECK(value_of(p, "terms") == "auto");
    CHECK(set_param(p, "terms", "0").message() != "");
    CHECK(set_param(p, "terms", "17").message() != "");
    CHECK(p.texture.terms == 0);
}



TEST_CASE("Params: t0 accepts numbers >= 0 and auto", "[params]")
{
    ModelParams p;
    CHECK(set_param(p, "t0", "0").message() == "");
    REQUIRE(p.texture.t0);
    CHECK(*p.texture.t0 == 0.0);
    CHECK(set_param(p, "t0", "2.5").message() == "");
    CHECK(*p.texture.t0 == 2.5);
    CHECK(set_param(p, "t0", "auto").message() == "");
    CHECK_FALSE(p.texture.t0);
}



TEST_CASE("Params: seed takes any 64-bit integer, -1 == 2^64-1", "[params]")
{
    ModelParams a, b;
    CHECK(set_param(a, "seed", "-1").message() == "");
    CHECK(set_param(b, "seed", "18446744073709551615").message() == "");
    CHECK(a.texture.seed == ~uint64_t(0));
    CHECK(b.texture.seed == ~uint64_t(0));
    CHECK(set_param(a, "seed", "-9223372036854775808").message() == "");
    CHECK(a.texture.seed == uint64_t(1) << 63);
    CHECK(set_param(a, "seed", "9223372036854775808").message() == "");
    CHECK(a.texture.seed == uint64_t(1) << 63);
    CHECK(set_param(a, "seed", "12345").message() == "");
    CHECK(a.texture.seed == 12345u);
    CHECK(set_param(a, "seed", "0").message() == "");
    CHECK(a.texture.seed == 0u);
    CHECK(set_param(a, "seed", "18446744073709551616").message() != "");
    CHECK(set_param(a, "seed", "1.5").message() != "");
    CHECK(set_param(a, "seed", "abc").message()
          == "key 'seed': 'abc' is not an integer; expected a 64-bit integer");
    CHECK(a.texture.seed == 0u);
}



TEST_CASE("Params: vectors need exactly 3 components", "[params]")
{
    for (const char* key : { "offset", "wind", "color" }) {
        CAPTURE(key);
        ModelParams p;
        CHECK(set_param(p, key, "0.5,2,3").message() == "");
        for (const char* bad : { "1", "1,2", "1,2,3,4", "1,,3", "1,2,", ",1,2",
                                 "a,b,c", "1,nan,2", "1,2,inf", "" }) {
            CAPTURE(bad);
            std::string error = set_param(p, key, bad).message();
            CHECK_THAT(error, Contains(std::string("key '") + key + "'"));
            CHECK_THAT(error, Contains(std::string("'") + bad + "'"));
            CHECK_THAT(error,
                       Contains("expected three comma-separated numbers"));
        }
    }
    ModelParams p;
    CHECK(set_param(p, "offset", "-1e5, 2.5 ,3").message() == "");
    CHECK(p.texture.offset == glm::dvec3(-1e5, 2.5, 3));
    CHECK(set_param(p, "wind", "1,2").message()
          == "key 'wind': '1,2' has 2 components; expected three "
             "comma-separated numbers x,y,z");
}



TEST_CASE("Params: aa accepts exactly the four modes", "[params]")
{
    ModelParams p;
    const std::pair<const char*, AAMode> modes[]
        = { { "none", AAMode::None },
            { "truncate", AAMode::Truncate },
            { "fade", AAMode::Fade },
            { "box", AAMode::Box } };
    for (auto& m : modes) {
        CHECK(set_param(p, "aa", m.first).message() == "");
        CHECK(p.texture.aa == m.second);
        CHECK(std::string(aa_mode_name(m.second)) == m.first);
    }
    for (const char* bad : { "Fade", "gauss", "", "0", "nonee", "box2" }) {
        CAPTURE(bad);
        std::string error = set_param(p, "aa", bad).message();
        CHECK(error
              == std::string("key 'aa': '") + bad
                     + "' is not a mode; expected one of none, truncate, "
                       "fade, box");
    }
    CHECK(p.texture.aa == AAMode::Box);
}



TEST_CASE("Params: aa_phase accepts carson, filter and sidebands", "[params]")
{
    ModelParams p;
    CHECK(set_param(p, "aa_phase", "filter").message() == "");
    CHECK(p.texture.aa_phase == AAPhase::Filter);
    CHECK(set_param(p, "aa_phase", "sidebands").message() == "");
    CHECK(p.texture.aa_phase == AAPhase::Sidebands);
    CHECK(set_param(p, "aa_phase", " carson ").message() == "");
    CHECK(p.texture.aa_phase == AAPhase::Carson);
    CHECK(set_param(p, "aa_phase", "Filter").message()
          == "key 'aa_phase': 'Filter' is not a mode; expected filter, carson "
             "or sidebands (model.md §5.2)");
    CHECK(p.texture.aa_phase == AAPhase::Carson);
}



TEST_CASE("Params: aa_ramp accepts expect, widen and none", "[params]")
{
    ModelParams p;
    CHECK(p.translucency.aa_ramp == AARamp::Expect);  // SPEC 5.7: revision 3
    CHECK(set_param(p, "aa_ramp", "widen").message() == "");
    CHECK(p.translucency.aa_ramp == AARamp::Widen);
    CHECK(set_param(p, "aa_ramp", " none").message() == "");
    CHECK(p.translucency.aa_ramp == AARamp::None);
    CHECK(set_param(p, "aa_ramp", "expect").message() == "");
    CHECK(p.translucency.aa_ramp == AARamp::Expect);
    CHECK(set_param(p, "aa_ramp", "widen").message() == "");
    CHECK(set_param(p, "aa_ramp", "erf").message()
          == "key 'aa_ramp': 'erf' is not a mode; expected expect, widen or "
             "none (model.md §5.5)");
    CHECK(p.translucency.aa_ramp == AARamp::Widen);
}



TEST_CASE("Params: unknown keys are refused by name", "[params]")
{
    ModelParams p;
    std::string accepted;
    for (const std::string& k : model_keys())
        accepted += (accepted.empty() ? "" : ", ") + k;
    CHECK(set_param(p, "gian", "0.5").message()
          == "unknown key 'gian'; did you mean 'gain'? Expected one of "
                 + accepted);
    CHECK(set_param(p, "lacunarty", "2").message()
          == "unknown key 'lacunarty'; did you mean 'lacunarity'? Expected "
             "one of "
                 + accepted);
    CHECK(set_param(p, "res", "5x5").message()
          == "unknown key 'res'; expected one of " + accepted);
}



TEST_CASE("Params: param_strings -> set_param round-trips every value",
          "[params]")
{
    ModelParams a = unusual_params();
    ModelParams b;  // every field differs from a
    REQUIRE(first_difference(a, b) == "terms");
    for (auto& kv : param_strings(a)) {
        CAPTURE(kv.first, kv.second);
        CHECK(set_param(b, kv.first, kv.second).message() == "");
    }
    CHECK(first_difference(a, b) == "");
    CHECK(to_string(a) == to_string(b));

    // auto values and extreme numbers
    a.texture.terms = 0;
    a.texture.t0.reset();
    a.texture.fx   = 1e-300;
    a.texture.gain = std::nextafter(1.0, 0.0);
    a.texture.seed = ~uint64_t(0);
    ModelParams c  = unusual_params();
    for (auto& kv : param_strings(a)) {
        CAPTURE(kv.first, kv.second);
        CHECK(set_param(c, kv.first, kv.second).message() == "");
    }
    CHECK(first_difference(a, c) == "");
}



TEST_CASE("Params: param_strings of an unset coverage reads back", "[params]")
{
    // params.h: "set_param().message() reads each one back to the same value" -- also
    // for the defaults, whose coverage is unset.
    ModelParams a;
    ModelParams b = unusual_params();
    for (auto& kv : param_strings(a)) {
        CAPTURE(kv.first, kv.second);
        CHECK(set_param(b, kv.first, kv.second).message() == "");
    }
    CHECK(first_difference(a, b) == "");
}



TEST_CASE("Params: validate names the bad field of a struct", "[params]")
{
    CHECK(validate(ModelParams()).message() == "");
    CHECK(validate(unusual_params()).message() == "");

    struct Case {
        const char* key;
        void (*spoil)(ModelParams&);
    };
    const Case cases[] = {
        { "gain", [](ModelParams& p) { p.texture.gain   = 1.5; } },
        { "terms", [](ModelParams& p) { p.texture.terms= 17; } },
        { "terms", [](ModelParams& p) { p.texture.terms= -1; } },
        { "fx", [](ModelParams& p) { p.texture.fx= std::nan(""); } },
        { "fy", [](ModelParams& p) { p.texture.fy= HUGE_VAL; } },
        { "lacunarity", [](ModelParams& p) { p.texture.lacunarity= 1; } },
        { "t0", [](ModelParams& p) { p.texture.t0= -0.5; } },
        { "phase", [](ModelParams& p) { p.texture.phase= -1; } },
        { "offset", [](ModelParams& p) { p.texture.offset.y= std::nan(""); } },
        { "aa_cutoff", [](ModelParams& p) { p.texture.aa_cutoff= 0; } },
        { "ambient", [](ModelParams& p) { p.shading.ambient= 2; } },
        { "color", [](ModelParams& p) { p.shading.color.z= -1; } },
        { "d", [](ModelParams& p) { p.translucency.d= 0; } },
        { "coverage", [](ModelParams& p) { p.translucency.coverage= 2; } },
    };
    for (const Case& c : cases) {
        ModelParams p = unusual_params();
        c.spoil(p);
        std::string error = validate(p).message();
        CAPTURE(c.key, error);
        CHECK_THAT(error, Contains(std::string("key '") + c.key + "'"));
    }
}



TEST_CASE("Params: number parsers refuse what is not a finite number",
          "[params]")
{
    double v = 7;
    CHECK(parse_number("2.5", v).message() == "");
    CHECK(v == 2.5);
    CHECK(parse_number(" +3 ", v).message() == "");
    CHECK(v == 3);
    CHECK(parse_number("nan", v).message() != "");
    CHECK(parse_number("inf", v).message() != "");
    CHECK(parse_number("1e400", v).message() != "");
    CHECK(parse_number("", v).message() != "");
    CHECK(v == 3);
    int64_t n = 0;
    CHECK(parse_integer("-42", n).message() == "");
    CHECK(n == -42);
    CHECK(parse_integer("4.2", n).message() != "");
    CHECK(parse_integer("99999999999999999999", n).message() != "");
    double xyz[3];
    CHECK(parse_numbers("1,2,3", 3, xyz).message() == "");
    CHECK((xyz[0] == 1 && xyz[1] == 2 && xyz[2] == 3));
    CHECK(parse_numbers("1,2", 3, xyz).message() == "has 2 components");
    CHECK(parse_numbers("1,2,3,4", 3, xyz).message() == "has 4 components");
}



// --- key_values.h ---------------------------------------------------------

TEST_CASE("KeyValues: ',' before name= starts a pair, else joins a vector",
          "[params][keyvalues]")
{
    std::vector<KeyValue> kv;
    REQUIRE(split_key_values("res=512x256,seed=3:window=0,0,2,1", kv).message()
            == "");
    REQUIRE(kv.size() == 3);
    CHECK(kv[0].key == "res");
    CHECK(kv[0].value == "512x256");
    CHECK(kv[1].key == "seed");
    CHECK(kv[1].value == "3");
    CHECK(kv[2].key == "window");
    CHECK(kv[2].value == "0,0,2,1");

    kv.clear();
    REQUIRE(split_key_values("window=0,0,2,1,seed=3", kv).message() == "");
    REQUIRE(kv.size() == 2);
    CHECK(kv[0].value == "0,0,2,1");
    CHECK(kv[1].key == "seed");
}



TEST_CASE("KeyValues: empty pairs are skipped", "[params][keyvalues]")
{
    std::vector<KeyValue> kv;
    REQUIRE(split_key_values("a=1::b=2", kv).message() == "");
    REQUIRE(kv.size() == 2);
    CHECK(kv[0].key == "a");
    CHECK(kv[0].value == "1");
    CHECK(kv[1].key == "b");
    CHECK(kv[1].value == "2");
    kv.clear();
    CHECK(split_key_values("", kv).message() == "");
    CHECK(kv.empty());
    CHECK(split_key_values(":::", kv).message() == "");
    CHECK(kv.empty());
}



TEST_CASE("KeyValues: a pair without '=' is an error naming it",
          "[params][keyvalues]")
{
    std::vector<KeyValue> kv;
    std::string error = split_key_values("res=4x4:seed3", kv).message();
    CHECK(error == "'seed3' is not of the form key=value");
    kv.clear();
    CHECK_THAT(split_key_values("=5", kv).message(), Contains("'=5'"));
}



// --- gardner_name.h ---------------------------------------------------------

TEST_CASE("GardnerName: res, model keys and the default window",
          "[params][gardnername]")
{
    ImageRequest r;
    REQUIRE(parse_gardner_name("gardner:res=512x256,seed=3", r).message()
            == "");
    CHECK(r.width == 512);
    CHECK(r.height == 256);
    CHECK(r.model.texture.seed == 3u);
    CHECK_FALSE(r.window);
    Window w = r.resolved_window();
    CHECK(w.x0 == 0.0);
    CHECK(w.y0 == 0.0);
    CHECK(w.x1 == 2.0);
    CHECK(w.y1 == 1.0);
    // everything else is the default
    ModelParams want;
    want.texture.seed = 3;
    CHECK(first_difference(r.model, want) == "");

    ImageRequest s;
    REQUIRE(
        parse_gardner_name("gardner:res=300x700:gain=0.5:aa=box", s).message()
        == "");
    CHECK(s.model.texture.gain == 0.5);
    CHECK(s.model.texture.aa == AAMode::Box);
    w = s.resolved_window();
    CHECK(w.x1 == Approx(300.0 / 700.0).epsilon(1e-15));
    CHECK(w.y1 == 1.0);
}



TEST_CASE("GardnerName: an explicit window, including flipped ones",
          "[params][gardnername]")
{
    ImageRequest r;
    REQUIRE(
        parse_gardner_name("gardner:res=64x32,window=-1,2.5,-3,0.5", r).message()
        == "");
    REQUIRE(r.window);
    Window w = r.resolved_window();
    CHECK(w.x0 == -1.0);
    CHECK(w.y0 == 2.5);
    CHECK(w.x1 == -3.0);
    CHECK(w.y1 == 0.5);
}



TEST_CASE("GardnerName: bad res values name res and the value",
          "[params][gardnername]")
{
    for (const char* bad : { "0x5", "5x0", "abc", "5", "5x", "x5", "-5x5",
                             "5.5x5", "2000000x1" }) {
        CAPTURE(bad);
        ImageRequest r;
        std::string error
            = parse_gardner_name(std::string("gardner:res=") + bad, r).message();
        CHECK_THAT(error, Contains("'res'"));
        CHECK_THAT(error, Contains(std::string("'") + bad + "'"));
        CHECK_THAT(error, Contains("expected"));
    }
}



TEST_CASE("GardnerName: bad windows are refused", "[params][gardnername]")
{
    for (const char* bad : { "1,0,1,1", "0,2,1,2", "0,0,1", "0,0,1,1,5",
                             "0,0,a,1", "0,0,inf,1" }) {
        CAPTURE(bad);
        ImageRequest r;
        std::string error
            = parse_gardner_name(std::string("gardner:window=") + bad, r)
                  .message();
        CHECK_THAT(error, Contains("'window'"));
        CHECK_THAT(error, Contains(std::string("'") + bad + "'"));
    }
}



TEST_CASE("GardnerName: an unknown key is named, the accepted ones listed",
          "[params][gardnername]")
{
    ImageRequest r;
    std::string error
        = parse_gardner_name("gardner:res=8x8:colour=1,0,0", r).message();
    CHECK_THAT(error, Contains("'colour'"));
    CHECK_THAT(error, Contains("res"));
    CHECK_THAT(error, Contains("window"));
    for (const std::string& k : kSpecNames) {
        CAPTURE(k);
        CHECK_THAT(error, Contains(k));
    }
}



TEST_CASE("GardnerName: a misspelt key is answered with the closest one",
          "[params][gardnername][suggest]")
{
    std::string accepted;
    for (const std::string& k : key_names("view"))
        accepted += (accepted.empty() ? "" : ", ") + k;
    for (const std::string& k : model_keys())
        accepted += ", " + k;
    ImageRequest r;
    CHECK(parse_gardner_name("gardner:res=8x8:sede=3", r).message()
          == "unknown key 'sede' (in 'sede=3'); did you mean 'seed'? "
             "Expected one of "
                 + accepted);
    CHECK(parse_gardner_name("gardner:chanels=T", r).message()
          == "unknown key 'chanels' (in 'chanels=T'); did you mean "
             "'channels'? Expected one of "
                 + accepted);
    CHECK(parse_gardner_name("gardner:bogus=1", r).message()
          == "unknown key 'bogus' (in 'bogus=1'); expected one of " + accepted);
}



TEST_CASE("GardnerName: model errors are set_param's, other names refused",
          "[params][gardnername]")
{
    ImageRequest r;
    CHECK(parse_gardner_name("gardner:gain=1.5", r).message()
          == "key 'gain': '1.5' is out of range; expected a number in (0, 1)");
    CHECK_THAT(parse_gardner_name("gardner:seed3", r).message(),
               Contains("seed3"));
    CHECK(parse_gardner_name("cloud:res=4x4", r).message() != "");
    CHECK(is_gardner_name("gardner:"));
    CHECK_FALSE(is_gardner_name("gardner.exr"));
    ImageRequest d;
    CHECK(parse_gardner_name("gardner:", d).message() == "");
    CHECK(d.width == 1024);
    CHECK(d.height == 1024);
    CHECK(first_difference(d.model, ModelParams()) == "");
}
