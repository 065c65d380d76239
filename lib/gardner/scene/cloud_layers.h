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
/// `preset`) into `layer.cluster`.
void
read_cluster(ObjectReader& obj, const CloudPreset* preset, LayerDesc& layer);

/// The most ellipsoids a field may hold (about 1.5 GB of scene), counted
/// once its clusters are placed and before any is built.
constexpr size_t kMaxFieldEllipsoids = 1000000;

/// The most ellipsoids a cluster or field layer may be estimated to hold
/// (estimate_field_ellipsoids(), cluster.h), refused before any cluster
/// is placed: beyond it the placement alone takes seconds to minutes.
constexpr double kMaxLayerEllipsoids = 100000;

/// The ellipsoids cluster and field layers have generated in this process:
/// a test's witness that a scene refused early built none.
size_t
generated_ellipsoid_count();

/// The keys of a `field` layer (region, altitude, cover, sizes,
/// size_exponent, aspect, density, anvil, shape_seed) into `layer.field`;
/// a field estimated to hold more than kMaxLayerEllipsoids is refused.
void
read_field(ObjectReader& obj, const CloudPreset* preset, LayerDesc& layer);

/// The ellipsoids of a layer read by read_cluster() or read_field(), with
/// the layer's model keys (nothing for other layers): called once every
/// layer of the scene is read, so that no error of a later layer waits for
/// an earlier field to be placed.
void
generate_cloud_layer(LayerDesc& layer);

}  // namespace gardner::scene
