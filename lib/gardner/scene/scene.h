// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// A cloud scene as gardner-composite reads it from JSON: camera, sun,
/// background, colour settings and a list of named layers (sky planes and
/// groups of ellipsoids).  Every model key goes through gardner::set_param(),
/// the one parser and validator of the model's parameters; everything else
/// is checked here, each number against its entry in the key table (keys.h),
/// and every error names the JSON path of the value
/// (`layers[2].ellipsoids[5].radii: expected three numbers > 0`).

#include "gardner/camera.h"
#include "gardner/cluster.h"
#include "gardner/keys.h"
#include "gardner/params.h"
#include "gardner/quadric.h"
#include "gardner/shading.h"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gardner::scene {

/// `camera`: where it is, where it looks, what it sees.
struct CameraDesc {
    glm::dvec3 position { 0.0 };
    std::optional<glm::dvec3> look_at;        ///< else heading/pitch/roll
    glm::dvec3 up { 0.0, 0.0, 1.0 };          ///< with look_at
    double heading = 0, pitch = 0, roll = 0;  ///< degrees (Camera::orientation)
    double vfov        = 50;                  ///< degrees, pinhole
    bool orthographic  = false;
    double view_height = 0;  ///< world units, orthographic
    int width = 1280, height = 720;
};

/// `sun`: a directional light.
struct SunDesc {
    /// Unit, towards the sun: azimuth 0 (north, +Y), elevation 45.
    glm::dvec3 direction { 0.0, 0.70710678118654752, 0.70710678118654752 };
    glm::dvec3 color { 1.0 };  ///< working space
    double intensity = 1;
};

/// `background`: what the clouds are composited over.
struct BackgroundDesc {
    enum class Kind { Color, Gradient, Image };
    Kind kind = Kind::Gradient;
    glm::dvec4 color { 0.0, 0.0, 0.0, 1.0 };  ///< straight RGB, alpha
    glm::dvec3 zenith { 0.045, 0.12, 0.40 };  ///< gradient, working space
    glm::dvec3 horizon { 0.42, 0.55, 0.75 };
    double exponent = 0.5;   ///< gradient: mix by max(0, dz)^exponent
    std::string image;       ///< file name (resolved) or `gardner:` name
    std::string colorspace;  ///< declared; empty: the image's metadata
};

/// `color`: the working space and the display-referred outputs' transform.
/// Empty strings are the defaults (see ColorPipeline).
struct ColorDesc {
    std::string working_space;
    std::string display;
    std::string view;
    std::string look;
};

/// `haze` (docs/look.md, beyond the paper): aerial perspective.  Each
/// surface's colour at distance d along its ray becomes
/// C·τ + color·α·(1 - τ), τ = exp(-d / visibility) (Koschmieder), its
/// opacity unchanged; the background is not hazed.  Off without the
/// section.
struct HazeDesc {
    bool enabled      = false;
    double visibility = 0;     ///< world units: the e-folding distance, > 0
    glm::dvec3 color { 0.0 };  ///< working space; default the horizon's
};

/// One ellipsoid of an `ellipsoids` layer.
struct EllipsoidDesc {
    Ellipsoid ellipsoid;
    /// `texture_rotation` (degrees about x, y, z, as `rotation`): texture
    /// space turned about the ellipsoid's centre (docs/look.md); the
    /// layer's, or the ellipsoid's own, or drawn per ellipsoid.
    glm::dvec3 texture_rotation { 0.0 };
    /// Which of its layer's clusters it belongs to (0 for a listed layer):
    /// only ellipsoids of the same group shadow each other.
    int group          = 0;
    bool has_overrides = false;  ///< keys of its own on top of the layer's
    ModelParams params;          ///< the layer's, with its overrides
    std::string path;            ///< `layers[1].ellipsoids[4]`
};

/// A named layer: a sky plane, a group of ellipsoids, or the ground (the
/// opaque textured plane Z = 0 seen from above, Gardner 1984).  The scene's
/// `type`s `cluster` and `field` are groups of ellipsoids built by
/// cluster.h; `preset` names a cloud type (presets.h) whose keys come
/// before the layer's own.
struct LayerDesc {
    enum class Kind { Plane, Ellipsoids, Ground };
    std::string name;
    Kind kind = Kind::Plane;
    std::string type;  ///< as given: plane, ellipsoids, cluster, field, ground
    std::string preset;   ///< cloud type, or empty
    double altitude = 0;  ///< plane: A of eq. 1; cluster, field: cloud base
    ModelParams params;   ///< the layer's model keys
    /// `shadow_density` (docs/look.md, beyond the paper): the optical depth
    /// per world unit of the sun ray's path through the layer's ellipsoids
    /// (of the same cluster), whose transmittance exp(-density·length)
    /// dims eq. 8's sun share (`shadow_terms`).  0: off.
    double shadow_density = 0;
    /// `shadow_terms` (SPEC §6.1): what the sun's transmittance dims, all
    /// of eq. 8's sun share (`all`, revision 2, the default) or Id and Is
    /// only (`direct`, revision 1).
    ShadowTerms shadow_terms = ShadowTerms::DirectTexture;
    /// `shadow_sampling` (model.md §10.9): the other ellipsoids' path taken
    /// from the point itself (`surface`, SPEC §6.1, the default) or from
    /// depths behind it (`depth`, beyond the SPEC: the default scene's).
    bool shadow_at_depth = false;
    /// `cloud_shadows` (the ground, model.md §10.11): the sunlight reaching
    /// the ground is dimmed by the translucency (eq. 9, eq. 11) of every
    /// cloud its sun ray crosses, as the sun sees it.
    bool cloud_shadows = true;
    /// `texture_rotation` (docs/look.md, beyond the paper): a number (degrees
    /// about Z) or, for ellipsoid layers, three angles [x, y, z]; for
    /// cluster and field layers also "random": each ellipsoid its own,
    /// drawn from the shape seed.  Texture space turns about each
    /// ellipsoid's centre (planes, the ground: about the origin).
    glm::dvec3 texture_rotation { 0.0 };
    bool random_texture_rotation = false;
    std::vector<EllipsoidDesc> ellipsoids;
    /// A cluster or field layer: its shape as read, which fills
    /// `ellipsoids` once every layer of the scene is read (cloud_layers.h),
    /// and its ellipsoids as estimated from its keys, printed with -v.
    std::optional<ClusterShape> cluster;
    std::optional<FieldShape> field;
    double estimated_ellipsoids = 0;
    std::string path;  ///< `layers[1]`
};

struct Scene {
    std::string source;  ///< the scene file, or "built-in default scene"
    double time = 0;     ///< the frame time, seconds (animation.h)
    CameraDesc camera;
    SunDesc sun;
    BackgroundDesc background;
    HazeDesc haze;
    ColorDesc color;
    std::vector<LayerDesc> layers;
};

/// Parse and validate a scene from JSON text at frame time `time` (seconds):
/// keyframed values are resolved at that time (animation.h), every layer's
/// `time` key is an offset added to it (model.md §4), and every ellipsoid
/// drifts by its `wind`·`time`, so the texture stays on the cloud as both
/// move.  Every key name of the scene is checked first, then every value;
/// only then do cluster and field layers generate their ellipsoids.
/// `base_dir` resolves relative image file names.  OK, or the first error
/// as "<JSON path>: <what is wrong and what is expected>".
Status
parse_scene(const std::string& text, const std::string& base_dir, Scene& scene,
            double time = 0);

/// A scene file's text, parsed once: a sequence reads the scene of each
/// frame from it.  What it holds (the JSON document) stays inside the
/// library.
class SceneDocument {
public:
    /// Parse `text` in time linear in its size; OK, or the error naming
    /// the line and column or the JSON path.
    Status parse(const std::string& text);

    /// The earliest and latest key time of all keyframed values (comments
    /// aside); false when it has none.
    bool keyframe_time_span(double& first, double& last) const;

    /// The frames whose scenes a sequence checks before it renders any:
    /// every frame within the keys' time span (where keyframed values
    /// change), and the first and last frame before and after it, where the
    /// scene differs only in its time.  Sorted, each once.
    std::vector<int> frames_to_check(const std::vector<int>& frames,
                                     double fps) const;

    struct Impl;
    /// The document itself, for the library's readers.
    const Impl& impl() const { return *m_impl; }

private:
    std::shared_ptr<const Impl> m_impl;
};

/// The same from a parsed document.
Status
parse_scene(const SceneDocument& document, const std::string& base_dir,
            Scene& scene, double time = 0);

/// Read the scene file `path` into `text` (and its folder into `base_dir`):
/// a regular file, a FIFO, or `-` for standard input (then `base_dir` is
/// empty: image names are relative to the working folder), of at most
/// kMaxSceneBytes (json_reader.h); or the reason, with the system's for a
/// file that cannot be opened ("cannot read the scene file: No such file
/// or directory").
Status
read_scene_file(const std::string& path, std::string& text,
                std::string& base_dir);

/// Read `path` and parse it; errors are prefixed with nothing (the caller
/// names the file).
Status
load_scene_file(const std::string& path, Scene& scene, double time = 0);

/// The camera of `desc` (Camera::pinhole or Camera::orthographic), or the
/// camera's reason.
Expected<Camera>
make_camera(const CameraDesc& desc);

/// The scene file's keys (every section but the model's, whose keys a
/// layer takes too), registered with the key table (keys.h).
const KeyTable&
scene_key_table();

/// The built-in default scene (tools/scenes/default.json, compiled in).
const std::string&
default_scene_text();

/// A layer name is usable as an OpenEXR channel prefix: letters, digits,
/// `_` and `-`, starting with a letter or `_`.
bool
is_valid_layer_name(const std::string& name);

}  // namespace gardner::scene
