// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The renderer's geometry (model.md §7, §9; docs/look.md): which pixels
/// an ellipsoid can cover, the sun's path through a cluster and which
/// ellipsoids can lie on it, texture rotation and haze.

#include "gardner/camera.h"
#include "gardner/quadric.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <vector>

namespace gardner::scene {

/// A pixel rectangle [x0, x1) × [y0, y1).
struct PixelRect {
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    bool empty() const { return x0 >= x1 || y0 >= y1; }
};

/// The pixels whose rays can meet `e` (conservative by one pixel), from the
/// planes through the eye tangent to the ellipsoid (pinhole) or its support
/// along the image axes (orthographic); the whole image where the
/// ellipsoid reaches behind the eye's plane, nothing where it lies wholly
/// behind.
PixelRect
screen_bounds(const Ellipsoid& e, const Camera& camera);

/// `shadow_density` (docs/look.md): the length of the ray P + t·L, t > 0
/// (L unit, towards the sun), inside the union of `n` ellipsoids: the
/// chords of the analytic ray-ellipsoid intersections, merged where they
/// overlap, so a region two ellipsoids share counts once.
double
sun_path_length(const Ellipsoid* const* ellipsoids, size_t n,
                const glm::dvec3& P, const glm::dvec3& L);

/// `shadow_sampling = depth` (model.md §10.9): the sun's transmittance of
/// a surface point P of ellipsoid `own` (one of the `n` occluders) seen
/// along the unit eye direction `d`, the eye's chord through `own` being
/// `chord` long.  `own`'s path from P is taken at the surface, as the
/// SPEC's S (Lambert's Id stands for the light's way inside its own
/// ellipsoid); the other ellipsoids' path, outside `own`, is averaged
/// over `samples` depths s_k behind P, quantiles of the exponential
/// distribution of mean 1/`sigma` truncated to [0, chord]:
///     S = e^(-σ·ℓ_own(P)) · (1/K)·Σ_k e^(-σ·(ℓ(P + s_k·d) - ℓ_own(P + s_k·d))),
/// ℓ the path inside the union (sun_path_length()).  At chord 0 it is the
/// SPEC's S = e^(-σ·ℓ(P)).
double
sun_transmittance(const Ellipsoid* const* ellipsoids, size_t n,
                  const Ellipsoid& own, const glm::dvec3& P,
                  const glm::dvec3& L, const glm::dvec3& d, double chord,
                  double sigma, int samples);

/// The clouds' shadows on the ground (model.md §10.11): which ellipsoids
/// a ray from a ground point (X, Y, 0) towards the sun can cross, through
/// a grid of the rectangles that bound their shadows on Z = 0.
class GroundShadowGrid {
public:
    /// For the unit sun direction L, L.z > 0.
    explicit GroundShadowGrid(const glm::dvec3& L);
    /// Adds ellipsoid number size() (its shadow's bounds only).
    void add(const Ellipsoid& e);
    /// Bins what add() gave; before it find() finds nothing.
    void build();
    size_t size() const { return m_bounds.size(); }
    /// Appends to `out` the numbers, increasing, of the ellipsoids whose
    /// shadow's rectangle holds (X, Y): every one a sun ray from (X, Y, 0)
    /// meets, and some it misses.
    void find(double X, double Y, std::vector<int>& out) const;

private:
    struct Bounds {
        double x0, x1, y0, y1;
    };
    glm::dvec3 m_L;
    std::vector<Bounds> m_bounds;
    double m_x0 = 0, m_y0 = 0, m_cell = 1;
    int m_nx = 0, m_ny = 0;
    /// Cell c = cy·m_nx + cx's ellipsoids, m_index[m_start[c],
    /// m_start[c + 1]), increasing.
    std::vector<size_t> m_start;
    std::vector<int> m_index;
};

/// `texture_rotation` (docs/look.md): the rotation of three angles in
/// degrees about x, y and z, applied as Z·Y·X (x first), as an
/// ellipsoid's `rotation`.  Texture space is turned by it about a pivot:
/// the texture at world point P is the unturned texture at
/// Rᵀ·(P - pivot) + pivot.
glm::dmat3
texture_rotation_matrix(const glm::dvec3& degrees);

/// `haze` (docs/look.md): a surface's premultiplied colour `rgba` at
/// distance `distance` along its ray, seen through haze of `visibility`
/// and colour `color`: rgb·τ + color·α·(1 - τ), τ = exp(-distance /
/// visibility) (Koschmieder); α unchanged.
void
apply_haze(double distance, double visibility, const glm::dvec3& color,
           double* rgba);


/// For each ellipsoid i of one shadow group (centres c, matrices S of
/// (p-c)ᵀS⁻¹(p-c) <= 1), the group's ellipsoids that can meet a sun ray
/// from a point of i: their shadows on the plane across L overlap i's
/// (discs of radius sqrt(trace S) about the projected centres, binned in
/// a grid of cells as wide as the largest disc, so only neighbouring
/// cells are searched), and they reach further towards the sun than i's
/// lowest point along L.  i itself is always one.
std::vector<std::vector<int>>
sun_candidates(const std::vector<const Ellipsoid*>& group, const glm::dvec3& L);

}  // namespace gardner::scene
