// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The setups of issues 6, 12 and 22, each as a sequence of frames (Views):
/// what one sample at a continuous pixel position sees, textured by any
/// Shader.
///
///   sky         the sky plane Z = altitude receding to the horizon, seen
///               through a pinhole camera on the ground (the plug-in's
///               view=sky); its frames move the camera forward.
///   sky_rotated the same camera turned by kRotatedHeading of heading and
///               kRotatedRoll of roll, so that footprints are rotated
///               against the texture axes (model.md §5.1's box filter).
///   sweep1..6   the sky at six (seed, heading, roll, pitch) drawn by
///               sweep_sky() from a fixed generator: skies the suite was
///               not tuned to.
///   zoom        the plane view (model.md §8) in a geometric zoom sweep, from
///               many pixels per base period to many periods per pixel.
///   ellipsoids  a field of flattened ellipsoids at the cloud deck, seen
///               at a grazing angle, composited with *over* in distance
///               order (model.md §9) over black, eq. 11 and the limb function.
///
/// Every sample carries its footprint for one pixel step from the analytic
/// ray differentials, so the same View serves the 1-spp renders (where
/// the footprint truncates the series) and the supersampled ones (aa=none,
/// where it does nothing).

#include "shaders.h"

#include "gardner/camera.h"
#include "gardner/keys.h"
#include "gardner/limb.h"
#include "gardner/params.h"
#include "gardner/quadric.h"
#include "gardner/status.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace gardner::aa {

/// What one sample sees.
struct Sample {
    double T  = 0;  ///< It of the nearest surface; 0 where there is none
    double TR = 1;  ///< translucency of the composite, 1 - alpha
    double S  = 0;  ///< shaded result: eq. 8's I premultiplied by alpha,
                    ///< composited (the plug-in's R with color = 1)
    /// The nearest surface's footprint in base periods,
    /// max(Δx·fx, Δy·fy, Δz·fx): what decides which terms alias.
    double nu       = std::numeric_limits<double>::infinity();
    double distance = 0;   ///< to the nearest surface
    int id          = -1;  ///< the nearest surface; -1 where there is none
};

/// Shading shared by every frame: eq. 8's constants, the sun, and the
/// base frequencies that turn footprints into base periods.
struct Lighting {
    ShadingParams shading;
    /// The model keys of the setups' scene layers (the renderer's
    /// materials; each row's Shader gives the hits their T and TR).
    ModelParams model;
    glm::dvec3 sun { 0.0, 0.0, 1.0 };  ///< unit, towards the sun
    double fx = 1, fy = 1;
};

class View {
public:
    virtual ~View()            = default;
    virtual int width() const  = 0;
    virtual int height() const = 0;
    /// The samples at n continuous pixel positions (px[k], py[k]) into
    /// out[k]; pixel (i, j)'s centre is (i + 0.5, j + 0.5).  Each equals
    /// the sample at that position alone whatever n: the setups find the
    /// geometry of every sample, shade them in one Shader batch call, then
    /// light them.
    virtual void sample_row(int n, const double* px, const double* py,
                            const Shader& shader, Sample* out) const = 0;
    /// The sample at (px, py): sample_row() of one.
    Sample sample(double px, double py, const Shader& shader) const
    {
        Sample out;
        sample_row(1, &px, &py, shader, &out);
        return out;
    }
};

/// The setups' geometry, set by `key=value` arguments next to the model's.
/// gardner-aa's setup keys (aa.md), registered with the key table (keys.h):
/// the `aa` section, whose defaults SetupParams takes.
const KeyTable&
aa_key_table();

/// The default of setup key `name` as a number, from aa_key_table().
double
aa_key_default(const char* name);

struct SetupParams {
    // sky (and the ellipsoid deck's height): the plug-in's view=sky keys.
    /// The sky plane Z = A; two base periods.
    double altitude      = aa_key_default("altitude");
    double camera_height = aa_key_default("camera_height");
    double heading       = aa_key_default("heading");
    double pitch         = aa_key_default("pitch");
    double roll          = aa_key_default("roll");
    double fov           = aa_key_default("fov");
    /// Temporal frames: the sky and ellipsoid cameras move this far along
    /// their view direction per frame, as a fraction of
    /// |altitude - camera_height|.
    double step = aa_key_default("step");
    // zoom: the footprint in base periods (Sample::nu) of the first and
    // last frame; the window follows from it at any resolution.
    double zoom_from = 0.003, zoom_to = 4;  // not powers of two: see aa.md
    double zoom_x = 0.37, zoom_y = 0.61;    ///< the fixed centre
    // ellipsoids: camera pitch and field of view for the grazing view.
    double field_pitch = aa_key_default("field_pitch");
    double field_fov   = aa_key_default("field_fov");
};

/// Set one setup key (altitude, camera_height, heading, pitch, roll, fov,
/// step, zoom=NU0,NU1, zoom_center=X,Y, field_pitch, field_fov): OK, or
/// the failure in set_param()'s words; `known` tells whether `key` is a
/// setup key at all.
Status
set_setup_param(SetupParams& p, const std::string& key,
                const std::string& value, bool& known);

/// sky_rotated: the sky scene's heading and roll plus these (degrees).
constexpr double kRotatedHeading = 35, kRotatedRoll = 20;

/// The sweep (issue 22): the sky setup at kSweepSkies draws of its seed and
/// camera, named sweep1 .. sweep6.
constexpr int kSweepSkies = 6;

/// One sky of the sweep: the texture's seed and the camera's angles
/// (degrees); the sky's other keys stay the run's.
struct SweepSky {
    uint64_t seed  = 0;
    double heading = 0, roll = 0, pitch = 0;
};

/// The state the sweep's generator starts from (issue 22).
constexpr uint64_t kSweepState = 22;

/// Sky k of the sweep, k in 1..kSweepSkies, from SplitMix64 started at
/// kSweepState (x += 0x9e3779b97f4a7c15, out = mix64(x), util/hash.h): its
/// outputs 4k-3 .. 4k are the seed (all 64 bits), the heading in [0, 360),
/// the roll in [-30, 30) and the pitch in [5, 20) degrees, each angle
/// from the output's top 53 bits (hash_to_unit()).  Pitch below half the
/// default 40° field of view keeps the horizon in the image.
SweepSky
sweep_sky(int k);

/// k for the setup name "sweep<k>", k in 1..kSweepSkies; 0 for any other.
int
sweep_index(const std::string& name);

/// The sky frame `frame` (0: the table's), W × H; the failure for a
/// camera that sees no plane.
Expected<std::unique_ptr<View>>
make_sky_view(const SetupParams& p, const Lighting& light, int W, int H,
              int frame);

/// Zoom frame k of n: footprint ν_k = zoom_from·(zoom_to/zoom_from)^(k/(n-1))
/// base periods, i.e. a window ν_k·H/max(fx, fy) units high (square
/// pixels) centred on zoom_center.
std::unique_ptr<View>
make_zoom_view(const SetupParams& p, const Lighting& light, int W, int H, int k,
               int n);
/// ν_k of zoom frame k of n.
double
zoom_footprint(const SetupParams& p, int k, int n);

/// The scene (gardner-composite's JSON) that the sky view of frame `frame`
/// renders: its camera, the sun, a transparent black background and one
/// plane layer with the model keys of `light`.
std::string
sky_scene_json(const SetupParams& p, const Lighting& light, int W, int H,
               int frame);

/// The scene that the ellipsoid view of frame `frame` renders: one layer
/// of the deck's ellipsoids.
std::string
ellipsoid_scene_json(const SetupParams& p, const Lighting& light, int W, int H,
                     int frame);

/// The ellipsoid field, W × H, seen from the camera of frame `frame`
/// (moved forward as the sky's).
Expected<std::unique_ptr<View>>
make_ellipsoid_view(const SetupParams& p, const Lighting& light, int W, int H,
                    int frame);

}  // namespace gardner::aa
