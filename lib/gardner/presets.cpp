// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/presets.h"

#include "gardner/key_values.h"

namespace gardner {

namespace {

    // What each type's keys do, in the terms of model.md §3-7:
    //  - fx, fy set the size of the cells (one cycle is 1/fx metres); their
    //    ratio sets the streaking: fy >> fx draws bands along x (cirrus);
    //  - t0 above ΣCi lowers the contrast of T (eq. 3): the sheets;
    //  - t1 and d (eq. 9) set the cover: a high t1 leaves only the peaks of T
    //    (scattered puffs, thin streaks), a negative t1 makes the whole plane
    //    opaque, a large d keeps every point partly transparent (a veil);
    //  - ambient, texmix and color (eq. 8) set how bright and how mottled the
    //    cloud is: white high ice clouds, grey low water clouds;
    //  - seed picks a texture that does not show the seed-0 texture's
    //    regular lattice.
    // Heaped types' `keys` are for ellipsoids (cumulus's are the default
    // scene's, tools/scenes/default.json); their `plane_keys` redraw the type
    // as a sky plane.  A function-local table: no static initialisation order.
    const std::vector<CloudPreset>& preset_table()
    {
        static const std::vector<CloudPreset> presets = {
            { "cirrus", "high, thin, fibrous streaks of ice (mares' tails)",
              CloudForm::Sheet, 9000, 5000, 13000,
              "terms=auto:fx=3e-5:fy=2.4e-4:gain=0.7:phase=4:seed=11"
              ":t1=0.25:d=0.4:ambient=0.75:texmix=0.5:specmix=0.1"
              ":color=0.96,0.97,1",
              "", 40000 },
            { "cirrostratus",
              "high, thin, near-uniform milky veil through which the sky shows",
              CloudForm::Sheet, 8000, 5000, 13000,
              "terms=auto:fx=4e-5:fy=1.2e-4:gain=0.6:t0=6:phase=2:seed=5"
              ":t1=0.1:d=1.6:ambient=0.85:texmix=0.3:specmix=0.1"
              ":color=0.95,0.96,1",
              "", 40000 },
            { "altostratus",
              "mid-level grey sheet, fairly uniform, thinning here and there",
              CloudForm::Sheet, 4000, 2000, 7000,
              "terms=auto:fx=1.5e-4:fy=2e-4:gain=0.6:t0=6:seed=9"
              ":t1=-0.3:d=1:ambient=0.55:texmix=0.3:specmix=0.05"
              ":color=0.72,0.75,0.82",
              "", 20000 },
            { "stratus", "low, featureless, nearly opaque grey layer",
              CloudForm::Sheet, 500, 0, 2000,
              "terms=3:fx=3e-4:fy=2.5e-4:gain=0.5:t0=8:seed=2"
              ":t1=-0.5:d=0.55:ambient=0.45:texmix=0.25:specmix=0.02"
              ":color=0.6,0.62,0.66",
              "", 8000 },
            { "stratocumulus",
              "low, lumpy sheet of grey-white rolls and patches with gaps",
              CloudForm::Sheet, 1200, 500, 2000,
              "terms=auto:fx=5e-4:fy=8e-4:gain=0.55:phase=1.8:seed=4"
              ":t1=0.06:d=0.2:ambient=0.4:texmix=0.65:specmix=0.05"
              ":color=0.84,0.85,0.88",
              "", 10000, 0, 0, 0, false, 0.001, "ambient=0.15:texmix=0.4" },
            { "cumulus",
              "heaped fair-weather cloud with a flat base; scattered puffs as a "
              "plane",
              CloudForm::Heaped, 1500, 500, 2000,
              "terms=auto:fx=0.0011:fy=0.0011:zphase=3.14159:seed=3"
              ":t1=-0.15:t2=0.9:d=0.22:ambient=0.35:texmix=0.45:specmix=0.15"
              ":shininess=4",
              "fx=3e-4:fy=3e-4:gain=0.5:phase=1.2:t1=0.35:d=0.2:ambient=0.45"
              ":texmix=0.6:specmix=0.1",
              8000, 1500, 1000, 14, false, kHeapedShadowDensity },
            { "cumulonimbus",
              "towering storm cloud, about 10 km tall, with an anvil top; a dark, "
              "heavy base as a plane",
              CloudForm::Heaped, 1000, 500, 2000,
              "terms=auto:fx=5e-4:fy=5e-4:gain=0.68:zphase=3.14159:seed=8"
              ":t1=-0.25:t2=0.9:d=0.2:ambient=0.25:texmix=0.5:specmix=0.1"
              ":shininess=4:color=0.9,0.91,0.95",
              "fx=8e-5:fy=9e-5:gain=0.62:phase=2:t1=-0.3:d=0.35:ambient=0.3"
              ":texmix=0.6:specmix=0.02:color=0.45,0.47,0.52",
              30000, 9000, 9000, 90, true, 0.002 },
        };
        return presets;
    }

    Status apply_keys(std::string_view text, ModelParams& params)
    {
        std::vector<KeyValue> pairs;
        if (Status s = split_key_values(text, pairs); !s.ok())
            return s;
        for (const KeyValue& kv : pairs)
            if (Status s = set_param(params, kv.key, kv.value); !s.ok())
                return s;
        return {};
    }

}  // namespace



const std::vector<CloudPreset>&
cloud_presets()
{
    return preset_table();
}



const CloudPreset*
find_cloud_preset(std::string_view name)
{
    for (const CloudPreset& p : preset_table())
        if (p.name == name)
            return &p;
    return nullptr;
}



std::string
cloud_preset_names()
{
    std::string names;
    for (const CloudPreset& p : preset_table()) {
        if (!names.empty())
            names += ", ";
        names += p.name;
    }
    return names;
}



Status
apply_cloud_preset(const CloudPreset& preset, bool as_plane,
                   ModelParams& params)
{
    Status s = apply_keys(preset.keys, params);
    if (s.ok() && as_plane && preset.form == CloudForm::Heaped)
        return apply_keys(preset.plane_keys, params);
    if (s.ok() && !as_plane && preset.form == CloudForm::Sheet
        && !preset.heaped_keys.empty())
        return apply_keys(preset.heaped_keys, params);
    return s;
}

}  // namespace gardner
