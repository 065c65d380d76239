// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The sky view: the sky plane Z = A (eq. 1) seen through a camera, each
/// pixel's footprint carried to the plane by the ray's analytic
/// differentials (model.md §5.1, §8), so the series is truncated per pixel all
/// the way to the horizon.

#include "gardner/camera.h"
#include "gardner/shading.h"
#include "gardner/texture.h"

#include <cstddef>
#include <optional>

namespace gardner {

/// One pixel's ray where it meets the sky plane.
struct PlaneHit {
    glm::dvec3 P { 0.0 };  ///< the hit point (world)
    glm::dvec3 V { 0.0 };  ///< unit vector from P towards the eye
    Footprint footprint;   ///< model.md §5.1 at P: a = dP/du, b = dP/dv
    double distance = 0;   ///< |P - eye|
};

/// The one sky-plane path of the project: the plug-in's sky view and the
/// scene renderer (lib/gardner/scene) both find the plane and its footprint
/// here, and make it translucent with filtered_translucency() (shading.h).
/// @{

/// The parameter s at which `ray` meets the plane Z = `altitude` (eq. 1)
/// ahead of its origin, P = o + s·d; nothing when it runs parallel to the
/// plane or leaves it behind.
std::optional<double>
sky_plane_distance(const Ray& ray, double altitude);

/// The plane Z = const where `ray` meets it at parameter `s`.
struct PlaneSurface {
    glm::dvec3 P { 0.0 };
    /// Facing the ray's origin: (0, 0, -1) seen from below (model.md §6).
    glm::dvec3 N { 0.0 };
    glm::dvec3 dPdu { 0.0 }, dPdv { 0.0 };  ///< per pixel step (model.md §5.1)
};
PlaneSurface
sky_plane_surface(const Ray& ray, double s);

/// Whether some ray of `camera` meets the plane Z = `altitude` ahead.
bool
camera_sees_plane(const Camera& camera, double altitude);

/// @}

/// Where the ray of pixel position (px, py) meets the plane Z = altitude in
/// front of the camera; nothing when it runs parallel to the plane or away
/// from it (at and below the horizon for a camera under the plane).
std::optional<PlaneHit>
intersect_sky_plane(const Camera& camera, double altitude, double px,
                    double py);

/// `view=sky`'s camera, its defaults those of the plug-in's view keys
/// (plugin.md, which takes them from here): on the ground, looking 15°
/// above the horizon along +Y with a vertical field of view of 60°, at the
/// sky plane Z = 10.
struct SkyCamera {
    double camera_height = 0;   ///< camera Z
    double heading       = 0;   ///< degrees; 0 looks along +Y, 90 along +X
    double pitch         = 15;  ///< degrees above the horizon
    double roll          = 0;   ///< degrees, > 0 banks right
    double fov           = 60;  ///< vertical field of view, degrees
    double altitude      = 10;  ///< the sky plane Z = A (eq. 1)
};

class SkyView {
public:
    /// `T1` is the resolved threshold (resolve_t1()), `D` the range of
    /// eq. 9, widened at each pixel's footprint by `aa_widen` (shading.h,
    /// widen_ramp(); 0: eq. 9 as the model has it) under `aa_ramp=widen`,
    /// or TR the ramp's expectation under `aa_ramp=expect` (model.md §5.5);
    /// `shading` and `sun` (unit, towards the sun) give I.
    SkyView(const GardnerTexture& texture, double T1, double D,
            const Camera& camera, double altitude,
            const ShadingParams& shading = ShadingParams(),
            const glm::dvec3& sun        = glm::dvec3(0.0, 0.0, 1.0),
            double aa_widen = 0, AARamp aa_ramp = AARamp::Expect);

    /// T, TR and I (eq. 3, 9, 8) for pixels [xbegin, xend) × [ybegin,
    /// yend), strided as PlaneView::render(); any output may be null.
    /// Pixels whose ray meets no plane are fully transparent: T = 0,
    /// TR = 1, I = 0.  On the plane seen from below N = (0, 0, -1) (model.md §6),
    /// from above (0, 0, 1).  Each row's hits are evaluated in packets
    /// (GardnerTexture::eval2d_packet()), so a pixel is render_plain()'s
    /// but for T within kPacketTolerance under `aa=box`, whatever the
    /// window or tile it is rendered in.
    void render(int xbegin, int xend, int ybegin, int yend, float* T, float* TR,
                float* I, std::ptrdiff_t xstride, std::ptrdiff_t ystride) const;

    /// render() with GardnerTexture::eval2d() at each pixel, the plain path
    /// (for tests and gardner-bench).
    void render_plain(int xbegin, int xend, int ybegin, int yend, float* T,
                      float* TR, float* I, std::ptrdiff_t xstride,
                      std::ptrdiff_t ystride) const;

    const Camera& camera() const { return m_camera; }
    double altitude() const { return m_altitude; }

private:
    /// TR (eq. 9) of T = `t`, with D widened by σ² = `s2` (aa_widen).
    double translucency_at(double t, double s2) const;

    const GardnerTexture& m_texture;
    double m_T1, m_D, m_aa_widen;
    bool m_expect;  ///< aa_ramp=expect
    Camera m_camera;
    double m_altitude;
    ShadingParams m_shading;
    glm::dvec3 m_sun;
};

}  // namespace gardner
