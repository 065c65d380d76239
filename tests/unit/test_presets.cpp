// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The cloud types (presets.h) and the plug-in's `preset=NAME` key
// (gardner_name.h): every type parses and validates, and a preset goes
// first wherever it stands, so every other key overrides it.

#include "gardner/params.h"
#include "gardner/presets.h"

#include "gardner_name.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

using namespace gardner;
using Catch::Matchers::Contains;

namespace {

const CloudPreset&
preset(const char* name)
{
    const CloudPreset* p = find_cloud_preset(name);
    INFO(name);
    REQUIRE(p);
    return *p;
}

ImageRequest
request(const std::string& name)
{
    ImageRequest r;
    std::string err = parse_gardner_name(name, r).message();
    INFO(name);
    INFO(err);
    REQUIRE(err.empty());
    return r;
}

/// The resolved keys as one text, for comparing two requests.
std::string
resolved_text(const ImageRequest& r)
{
    std::string s;
    for (const KeyValue& kv : r.resolved())
        s += kv.key + "=" + kv.value + "\n";
    return s;
}

}  // namespace



TEST_CASE("Presets: every type applies, as ellipsoids and as a plane, and "
          "validates",
          "[presets]")
{
    REQUIRE(cloud_presets().size() == 7);
    for (const CloudPreset& p : cloud_presets()) {
        CAPTURE(p.name);
        for (bool as_plane : { false, true }) {
            CAPTURE(as_plane);
            ModelParams m;
            CHECK(apply_cloud_preset(p, as_plane, m).message() == "");
            CHECK(validate(m).message() == "");
            // The keys are applied, not just parsed: every type chooses
            // its own cell size and texture.
            CHECK(m.texture.fx != ModelParams().texture.fx);
            CHECK(m.texture.seed != 0);
        }
    }
}



TEST_CASE("Presets: names are unique and found, descriptions given",
          "[presets]")
{
    std::set<std::string_view> names;
    for (const CloudPreset& p : cloud_presets()) {
        CAPTURE(p.name);
        CHECK(names.insert(p.name).second);
        CHECK(find_cloud_preset(p.name) == &p);
        CHECK_FALSE(p.description.empty());
        CHECK_THAT(cloud_preset_names(), Contains(std::string(p.name)));
    }
    CHECK(cloud_preset_names()
          == "cirrus, cirrostratus, altostratus, stratus, stratocumulus, "
             "cumulus, cumulonimbus");
    CHECK(find_cloud_preset("nope") == nullptr);
    CHECK(find_cloud_preset("") == nullptr);
    CHECK(find_cloud_preset("Cirrus") == nullptr);
    CHECK(find_cloud_preset("none") == nullptr);
}



TEST_CASE("Presets: altitudes lie in each type's range, in metres", "[presets]")
{
    for (const CloudPreset& p : cloud_presets()) {
        CAPTURE(p.name);
        CHECK(p.altitude_min < p.altitude_max);
        CHECK(p.altitude >= p.altitude_min);
        CHECK(p.altitude <= p.altitude_max);
        CHECK(p.extent > 0);
    }
    // The WMO étages: high above 5 km, middle 2-7 km, low below 2 km.
    CHECK(preset("cirrus").altitude_min >= 5000);
    CHECK(preset("cirrostratus").altitude_min >= 5000);
    CHECK(preset("altostratus").altitude >= 2000);
    CHECK(preset("altostratus").altitude <= 7000);
    for (const char* low :
         { "stratus", "stratocumulus", "cumulus", "cumulonimbus" }) {
        CAPTURE(low);
        CHECK(preset(low).altitude_max <= 2000);
    }
}



TEST_CASE("Presets: heaped types have a cluster and a plane fallback",
          "[presets]")
{
    for (const CloudPreset& p : cloud_presets()) {
        CAPTURE(p.name);
        if (p.form == CloudForm::Heaped) {
            CHECK(p.footprint > 0);
            CHECK(p.height > 0);
            CHECK(p.count > 0);
            CHECK_FALSE(p.plane_keys.empty());
            // The fallback is another texture than the ellipsoids'.
            ModelParams solid, plane;
            REQUIRE(apply_cloud_preset(p, false, solid).message() == "");
            REQUIRE(apply_cloud_preset(p, true, plane).message() == "");
            CHECK(to_string(solid) != to_string(plane));
        } else {
            CHECK(p.plane_keys.empty());
            CHECK(p.footprint == 0);
            CHECK(p.height == 0);
            CHECK(p.count == 0);
            CHECK_FALSE(p.anvil);
        }
    }
    const CloudPreset& cu = preset("cumulus");
    CHECK(cu.form == CloudForm::Heaped);
    CHECK_FALSE(cu.anvil);
    const CloudPreset& cb = preset("cumulonimbus");
    CHECK(cb.form == CloudForm::Heaped);
    CHECK(cb.anvil);
    // Towering: its top near 10 km, far above a cumulus's.
    CHECK(cb.altitude + cb.height >= 8000);
    CHECK(cb.height > 3 * cu.height);
    CHECK(cb.footprint > cu.footprint);
}



TEST_CASE("Presets: cirrus is streaky (its frequencies differ by 2x or "
          "more), stratus few-termed",
          "[presets]")
{
    ModelParams ci;
    REQUIRE(apply_cloud_preset(preset("cirrus"), true, ci).message() == "");
    double ratio = std::max(ci.texture.fx, ci.texture.fy)
                   / std::min(ci.texture.fx, ci.texture.fy);
    CHECK(ratio >= 2);
    ModelParams st;
    REQUIRE(apply_cloud_preset(preset("stratus"), true, st).message() == "");
    CHECK(st.texture.terms >= 1);
    CHECK(st.texture.terms <= 4);
    // Nearly opaque: the threshold lies below every value of T.
    CHECK(st.translucency.t1 < 0);
}



TEST_CASE("Presets: a key set after the preset overrides it", "[presets]")
{
    ModelParams m;
    REQUIRE(apply_cloud_preset(preset("cirrus"), true, m).message() == "");
    double fy = m.texture.fy;
    REQUIRE(set_param(m, "fx", "0.5").message() == "");
    REQUIRE(set_param(m, "seed", "3").message() == "");
    CHECK(m.texture.fx == 0.5);
    CHECK(m.texture.seed == 3);
    CHECK(m.texture.fy == fy);  // the keys not given stay the preset's
}



TEST_CASE("GardnerName: preset goes first wherever it stands",
          "[presets][gardnername]")
{
    ImageRequest before = request("gardner:preset=cirrus:seed=3:fx=2e-5");
    ImageRequest after  = request("gardner:seed=3:fx=2e-5:preset=cirrus");
    CHECK(after.model.texture.seed == 3);
    CHECK(after.model.texture.fx == 2e-5);
    CHECK(to_string(before.model) == to_string(after.model));
    REQUIRE(after.preset == &preset("cirrus"));

    // Every other key of the preset is the preset's.
    ModelParams want;
    REQUIRE(apply_cloud_preset(preset("cirrus"), true, want).message() == "");
    REQUIRE(set_param(want, "seed", "3").message() == "");
    REQUIRE(set_param(want, "fx", "2e-5").message() == "");
    CHECK(to_string(after.model) == to_string(want));

    // The REST form over an empty preset file, likewise.
    const std::string path = "gardner_presets_rest.gardner";
    std::ofstream(path) << "";
    ImageRequest rest = request(path + "?seed=3&fx=2e-5&preset=cirrus");
    std::remove(path.c_str());
    CHECK(to_string(rest.model) == to_string(want));
}



TEST_CASE("GardnerName: a heaped preset draws its plane fallback",
          "[presets][gardnername]")
{
    ImageRequest r = request("gardner:preset=cumulus");
    ModelParams want;
    REQUIRE(apply_cloud_preset(preset("cumulus"), true, want).message() == "");
    CHECK(to_string(r.model) == to_string(want));
    CHECK(r.model.texture.fx == 3e-4);
}



TEST_CASE("GardnerName: a preset sets the altitude and the window unless "
          "given",
          "[presets][gardnername]")
{
    const CloudPreset& ci = preset("cirrus");
    ImageRequest sky      = request("gardner:view=sky:preset=cirrus");
    CHECK(sky.sky.altitude == ci.altitude);
    ImageRequest low = request("gardner:altitude=500:view=sky:preset=cirrus");
    CHECK(low.sky.altitude == 500);
    CHECK(request("gardner:view=sky").sky.altitude == 10);

    // The window: extent high, square pixels (model.md §8's 0,0,W/H,1 scaled).
    ImageRequest plane = request("gardner:res=64x32:preset=cirrus");
    Window w           = plane.resolved_window();
    CHECK(w.x0 == 0);
    CHECK(w.y0 == 0);
    CHECK(w.x1 == 2 * ci.extent);
    CHECK(w.y1 == ci.extent);
    Window given
        = request("gardner:window=0,0,3,1:preset=cirrus").resolved_window();
    CHECK(given.x1 == 3);
    CHECK(given.y1 == 1);
    Window plain = request("gardner:res=64x32").resolved_window();
    CHECK(plain.x1 == 2);
    CHECK(plain.y1 == 1);
}



TEST_CASE("GardnerName: preset is resolved first, and the resolved keys "
          "read back to the same request",
          "[presets][gardnername]")
{
    for (const char* name :
         { "gardner:res=64x32:preset=cumulonimbus:seed=9",
           "gardner:view=sky:preset=stratus:res=64x32",
           "gardner:res=64x32:tile=16x16:mip=1:preset=cirrus",
           "gardner:res=8x8" }) {
        CAPTURE(name);
        ImageRequest r                 = request(name);
        std::vector<KeyValue> resolved = r.resolved();
        REQUIRE_FALSE(resolved.empty());
        CHECK(resolved[0].key == "preset");
        CHECK(resolved[0].value
              == (r.preset ? std::string(r.preset->name) : "none"));
        std::string again = "gardner:";
        for (const KeyValue& kv : resolved)
            again += kv.key + "=" + kv.value + ":";
        CHECK(resolved_text(request(again)) == resolved_text(r));
    }
    CHECK(request("gardner:preset=none").preset == nullptr);
}



TEST_CASE("GardnerName: an unknown or repeated preset is refused by name",
          "[presets][gardnername]")
{
    ImageRequest r;
    CHECK(parse_gardner_name("gardner:preset=nope", r).message()
          == "key 'preset': 'nope' is not a cloud type; expected one of "
             "cirrus, cirrostratus, altostratus, stratus, stratocumulus, "
             "cumulus, cumulonimbus, or 'none'");
    ImageRequest twice;
    CHECK(
        parse_gardner_name("gardner:preset=cirrus:seed=1:preset=stratus", twice)
            .message()
        == "key 'preset': 'stratus' is a second cloud type (the name "
           "already gives 'cirrus'); expected one preset per name");
    ImageRequest same;
    CHECK_THAT(parse_gardner_name("gardner:preset=cirrus:preset=cirrus", same)
                   .message(),
               Contains("second cloud type"));
    // The unknown-key message lists the key.
    ImageRequest u;
    CHECK_THAT(parse_gardner_name("gardner:presets=cirrus", u).message(),
               Contains("did you mean 'preset'? Expected one of preset, res, "
                        "window"));
}



TEST_CASE("GardnerName: a preset file's `preset` line goes first",
          "[presets][gardnername]")
{
    std::string path = "gardner_presets_test.gardner";
    std::ofstream(path) << "# stratus, darker\ncolor = 0.3,0.3,0.3\n"
                           "preset = stratus\nres = 16x8\n";
    ImageRequest r;
    std::string err = parse_gardner_name(path + "?seed=12", r).message();
    ImageRequest bad;
    std::ofstream(path) << "res = 16x8\npreset = stratos\n";
    std::string bad_err = parse_gardner_name(path, bad).message();
    ImageRequest twice;
    std::ofstream(path) << "preset = stratus\n";
    std::string twice_err
        = parse_gardner_name(path + "?preset=cirrus", twice).message();
    std::remove(path.c_str());

    REQUIRE(err == "");
    CHECK(r.preset == &preset("stratus"));
    CHECK(r.preset_file == path);
    CHECK(r.model.shading.color.x == 0.3);  // the file's line wins
    CHECK(r.model.texture.seed == 12);      // and the REST pair
    ModelParams st;
    REQUIRE(apply_cloud_preset(preset("stratus"), true, st).message() == "");
    CHECK(r.model.texture.fx == st.texture.fx);
    CHECK(r.model.translucency.t1 == st.translucency.t1);

    CHECK(bad_err
          == path
                 + ":2: key 'preset': 'stratos' is not a cloud type; "
                   "expected one of "
                 + cloud_preset_names() + ", or 'none'");
    CHECK_THAT(twice_err, Contains("key 'preset': 'cirrus' is a second "
                                   "cloud type (the name already gives "
                                   "'stratus')"));
}
