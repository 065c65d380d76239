// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// Heaped clouds as Gardner built them: clusters of overlapping ellipsoids
/// (a cumulus or cumulonimbus from a footprint, a height, a count and a
/// seed), and fields that scatter such clusters over a region at a given
/// cover.  Pure geometry, deterministic per seed: the integer hash of
/// util/hash.h draws every random number, and clusters use only + - * /,
/// sqrt and util/math.h's polynomial sine, so the same description gives
/// the same ellipsoids, bit for bit, on every platform.  A field's power
/// law needs std::pow, whose last bit a platform's library may round
/// differently; a field is the same bit for bit from one build to the next.

#include "gardner/status.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace gardner {

/// One ellipsoid of a cluster, in the form Ellipsoid::from_center_radii()
/// takes.
struct ClusterEllipsoid {
    glm::dvec3 center;
    glm::dvec3 radii;
    glm::dvec3 rotation { 0.0 };  ///< degrees about x, y, z
    /// A texture-space rotation of its own (degrees about x, y, z, each
    /// uniform in [0, 360)), drawn from the seed in a stream apart from
    /// the shape's, for `texture_rotation: "random"` (docs/look.md): no
    /// two neighbouring ellipsoids' lattices align.
    glm::dvec3 texture_rotation { 0.0 };
};

/// A cumulus (or, with `anvil`, cumulonimbus) cluster.
struct ClusterShape {
    glm::dvec3 base { 0.0 };  ///< centre of the flat base (Z = cloud base)
    glm::dvec2 footprint { 1000.0 };  ///< extent on the ground along x, y
    double height  = 800;             ///< base to top
    int count      = 12;              ///< ellipsoids, >= 1
    uint64_t seed  = 0;
    double heading = 0;      ///< rotation of the footprint about Z, degrees
    bool anvil     = false;  ///< a flattened, spreading top
};

/// Check a shape: base and heading finite, footprint and height finite and
/// > 0, count in 1..4096: OK, or the failure that says why, naming the
/// field ("count: expected an integer in 1..4096, got 0").
Status
validate(const ClusterShape& shape);

/// The ellipsoids of `shape`, exactly `count` of them (none when the shape
/// does not validate).  A flat base: every ellipsoid's lowest point at or
/// above `base.z`, the large flat ones resting on it (their lowest points
/// exactly at `base.z`; ellipsoids are rotated about Z only, by `heading`,
/// so the lowest point is center.z - radii.z).  Larger ellipsoids low and
/// central, smaller turrets above, filling a dome over the base; each
/// ellipsoid overlaps one placed before it (its centre inside that one;
/// the anvil's centre on the column's top), so the cluster is one cloud.  Every ellipsoid's horizontal section lies inside
/// the footprint's ellipse (semi-axes footprint / 2, turned by `heading`),
/// and its top at or below `base.z + height`; the tallest reaches at least
/// 0.9 × height.  With `anvil` (count >= 3; fewer build a cumulus): a
/// column, then flat anvil ellipsoids whose top is `base.z + height` and
/// which spread to 1.8 × the footprint's ellipse.
std::vector<ClusterEllipsoid>
build_cluster(const ClusterShape& shape);

/// A field of clusters over a rectangle of the ground.
struct FieldShape {
    glm::dvec2 min { 0.0 }, max { 10000.0 };  ///< the region, x and y
    double base  = 1000;                      ///< cloud base altitude
    double cover = 0.3;  ///< fraction of the region under footprints, (0, 1)
    /// Footprint diameters follow a power law, p(D) ∝ D^-size_exponent on
    /// [size_min, size_max] (cumulus fields: exponent near 2).
    double size_min = 300, size_max = 3000, size_exponent = 2;
    double aspect  = 0.8;  ///< height / footprint diameter
    double density = 12;   ///< ellipsoids per cluster at 1000 m of footprint
    uint64_t seed  = 0;
    bool anvil     = false;
};

/// Check a field: region finite with min < max on x and y, base finite,
/// cover in (0, 1), 0 < size_min <= size_max finite, size_exponent in
/// -10..10, aspect and density finite and > 0.  OK, or the failure
/// that says why, naming the field.
/// The largest |coordinate| of a field's region: beyond it a cluster's
/// ellipsoids lose their shape to double precision.
constexpr double kMaxFieldCoordinate = 1e9;

Status
validate(const FieldShape& field);

/// The clusters of `field` (none when it does not validate), in placement
/// order, which is also the drawing order.  Centres are uniform over the
/// region (a footprint may reach out of it by less than its radius);
/// footprint diameters D from the power law, the other axis 0.7-1 × D, a
/// random heading; height aspect × D × 0.85-1.15; count density × D / 1000
/// rounded, in 3..64.  A candidate whose footprint circle (radius D / 2)
/// overlaps a placed one by more than 0.3 of the smaller radius is
/// refused.  Clusters are placed until the footprints' area (π/4 · Dx ·
/// Dy each) reaches cover × the region's area, or 50 tries per cluster
/// placed run out (a crowded region, near 0.65 at the defaults), or
/// 100000 clusters; the clusters of a lower cover are the first of a
/// higher one's.  Each cluster's seed is a hash of the field's seed and
/// its index.
std::vector<ClusterShape>
scatter_field(const FieldShape& field);

/// About how many ellipsoids the clusters of scatter_field(field) hold,
/// from the field's keys alone and in a millisecond or so, to refuse a
/// field too large before it is placed (0 when it does not validate).
/// Placement is followed in expectation, not drawn: diameters in 32 bins
/// of equal probability, candidates in batches, each bin's candidates
/// accepted with the probability that no placed footprint is within the
/// refusal distance (placed centres taken as a Poisson process, the
/// region's edges allowed for), until scatter_field()'s cover, tries or
/// cluster limit is reached; then each bin's count per cluster.  The
/// refusals matter: where the sizes span a wide range, large candidates
/// are refused among many small clusters, and a field holds many times
/// the clusters its cover over the mean footprint suggests.  On the fields
/// tests/unit/test_cluster.cpp tries it is within a factor of 2 of the
/// real count (closer, within 30 %, where clusters are many).
double
estimate_field_ellipsoids(const FieldShape& field);

}  // namespace gardner
