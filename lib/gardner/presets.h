// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Cloud types: named parameter sets for the cloud classes of the source
/// paper and of meteorology (WMO genera), in metres.  A preset is a list of
/// model keys applied through set_param() -- the one parser -- before any
/// key the user gives, so every key stays overridable.  Sheet types
/// (cirrus, cirrostratus, altostratus, stratus, stratocumulus) are sky
/// planes; heaped types (cumulus, cumulonimbus) are clusters of ellipsoids,
/// and where only a plane can be drawn (the plug-in) they fall back to
/// their sky-plane texture, `plane_keys`.

#include "gardner/params.h"

#include <string>
#include <string_view>
#include <vector>

namespace gardner {

/// How a cloud type is drawn.
enum class CloudForm {
    Sheet,  ///< a sky plane at `altitude`
    Heaped  ///< a cluster of ellipsoids whose base is at `altitude`
};

struct CloudPreset {
    std::string_view name;         ///< `cirrus`
    std::string_view description;  ///< one line, for the README and errors
    CloudForm form;
    double altitude;                    ///< metres: plane Z, or cluster base
    double altitude_min, altitude_max;  ///< the class's usual range, metres
    /// Model keys, `key=value:key=value` (key_values.h), for ellipsoids and
    /// planes alike.
    std::string_view keys;
    /// Keys applied after `keys` when the type is drawn as a sky plane
    /// (heaped types' fallback; empty for sheets).
    std::string_view plane_keys;
    /// A view of the plane that shows the type: the side of a square
    /// window, metres (the plug-in's plane view with a preset).
    double extent;
    /// Heaped types: the cluster a preset layer builds by default
    /// (cluster.h), metres.
    double footprint = 0, height = 0;
    int count  = 0;
    bool anvil = false;  ///< cumulonimbus: a flattened top
    /// The layer's `shadow_density` when it gives none where the type is
    /// drawn as ellipsoids (model.md §10.2, §10.9), per metre; 0: a cluster
    /// or field layer takes kHeapedShadowDensity, listed ellipsoids none.
    double shadow_density = 0;
    /// Sheet types: keys applied after `keys` where the type is drawn as
    /// ellipsoids, a cluster, a field or listed ellipsoids (stratocumulus
    /// where heaped; model.md §10.2).
    std::string_view heaped_keys;
};

/// The `shadow_density` of a cluster or field layer that gives none, and
/// of a heaped type's layer (model.md §10.2): the extinction per metre the
/// references are measured at, a mean free path of 167 m.
constexpr double kHeapedShadowDensity = 0.006;

/// Every cloud type, in the order the README lists them.
const std::vector<CloudPreset>&
cloud_presets();

/// The preset named `name`, or null.
const CloudPreset*
find_cloud_preset(std::string_view name);

/// "cirrus, cirrostratus, ...": the names, for "expected one of".
std::string
cloud_preset_names();

/// Apply `preset`'s keys to `params`, then its plane_keys when `as_plane`
/// and the type is heaped, or its heaped_keys when not `as_plane` (drawn
/// as ellipsoids) and the type is a sheet: OK, or set_param()'s failure (a
/// preset that does not parse is a bug a test catches).
Status
apply_cloud_preset(const CloudPreset& preset, bool as_plane,
                   ModelParams& params);

}  // namespace gardner
