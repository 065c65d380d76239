// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The scene file's generated cloud layers: `cluster` (one cumulus or
/// cumulonimbus of ellipsoids) and `field` (clusters scattered over a
/// region), built by the library's cluster.h, and the wind drift every
/// ellipsoid of a scene follows.  Used by scene.cpp; errors are
/// SceneError naming the JSON path.

#include "gardner/scene/json_reader.h"
#include "gardner/scene/scene.h"

#include "gardner/presets.h"

#include <cstddef>
#include <string>

namespace gardner::scene {

/// Move an ellipsoid by its texture's wind·time (model.md §4 moves texture
/// space by the same amount, so the texture rides on the cloud).
void
drift_with_wind(const std::string& path, EllipsoidDesc& e);

/// The keys of a `cluster` layer (position, altitude, footprint, height,
/// count, heading, anvil, shape_seed; the defaults from a heaped
/// `preset`), and its ellipsoids with the layer's model keys.
void
read_cluster(ObjectReader& obj, const CloudPreset* preset, LayerDesc& layer);

/// The most ellipsoids a field may hold (about 1.5 GB of scene).
constexpr size_t kMaxFieldEllipsoids = 1000000;

/// The keys of a `field` layer (region, altitude, cover, sizes,
/// size_exponent, aspect, density, anvil, shape_seed), and the ellipsoids
/// of all its clusters.
void
read_field(ObjectReader& obj, const CloudPreset* preset, LayerDesc& layer);

}  // namespace gardner::scene
