// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

/// \file
/// The renderer of gardner's scenes (model.md §5-9), which gardner-composite
/// runs and gardner-aa measures: one ray per pixel (or N×N with
/// supersampling), every surface it meets in front of the camera shaded by
/// eq. 8 and made translucent by eq. 9 (sky planes) or eq. 11 (ellipsoids),
/// antialiased by series truncation against the footprint of the analytic
/// ray differentials at each hit, and composited premultiplied with *over*
/// in distance order over the background.
///
/// Only rays that can hit an ellipsoid test it: each ellipsoid's exact
/// screen-space bounding rectangle (the tangent planes through the eye,
/// see screen_bounds()) is binned into 16×16-pixel tiles.  Every pixel is
/// computed on its own from its column and row, so any thread count gives
/// the same bits.
///
/// Each row's texture samples are evaluated in packets: pass by pass, every
/// sample's next hit that is not hidden behind an opaque composite has its
/// geometry found and is queued by material, each queue goes through the
/// packet evaluator at once, and the hits are composited in order.
///
/// A SurfaceShader in RenderOptions replaces what gives each hit its
/// texture T and translucency TR (gardner-aa's experiment rows); the
/// geometry, the order and the compositing stay the renderer's.

#include "gardner/scene/geometry.h"
#include "gardner/scene/scene.h"

#include "gardner/camera.h"
#include "gardner/limb.h"
#include "gardner/shading.h"
#include "gardner/texture.h"

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gardner::scene {

/// A background in the working space, ready to sample.
struct Background {
    BackgroundDesc::Kind kind = BackgroundDesc::Kind::Color;
    glm::dvec4 color { 0.0, 0.0, 0.0, 1.0 };  ///< premultiplied
    glm::dvec3 zenith { 0.0 }, horizon { 0.0 };
    double exponent = 1;
    /// Image: premultiplied RGBA at the output resolution, row 0 at the top.
    std::vector<float> plate;
    int plate_width = 0, plate_height = 0;
};

/// Uninitialised float storage for a whole image: every value is written
/// by the render, so none is zeroed first, and the block is 2 MiB-aligned
/// and offered to the kernel for huge pages (a 1080p multi-layer image is
/// some 100 MB: far fewer page faults).
class PixelBuffer {
public:
    void allocate(size_t count);
    float* data() { return m_data.get(); }
    const float* data() const { return m_data.get(); }
    size_t size() const { return m_size; }
    float& operator[](size_t k) { return m_data.get()[k]; }
    const float& operator[](size_t k) const { return m_data.get()[k]; }

private:
    struct Free {
        void operator()(float* p) const;
    };
    std::unique_ptr<float, Free> m_data;
    size_t m_size = 0;
};

/// Texture samples of one material and kind of surface, for a SurfaceShader:
/// n hits at texture-space points P with their derivatives per sample step.
struct ShadeBatch {
    int n        = 0;
    bool three_d = false;  ///< ellipsoids (eq. 7, 11) or planes (eq. 3, 9)
    int material = 0;      ///< the renderer's index of the material
    const glm::dvec3* P    = nullptr;
    const glm::dvec3* dPdu = nullptr;
    const glm::dvec3* dPdv = nullptr;
    /// Ellipsoids: the limb value g (§7.1) and its change per pixel step
    /// (g_u, g_v: what aa_ramp=expect adds to s², §5.6), as the renderer
    /// computes them for its own materials.
    const LimbSample* limb = nullptr;
    double* T              = nullptr;  ///< out: eq. 3 / 7
    double* TR             = nullptr;  ///< out: eq. 9 / 11
};

/// What gives a hit its T and TR in place of its material's texture and
/// eq. 9 / 11 (the ground stays opaque whatever TR says).
class SurfaceShader {
public:
    virtual ~SurfaceShader()                          = default;
    virtual void shade(const ShadeBatch& batch) const = 0;
};

/// What one sample saw, for measurements (gardner-aa).
struct SampleTrace {
    /// The composite, premultiplied, over the background.
    double rgba[4] = { 0, 0, 0, 0 };
    // The nearest surface:
    double T = 0;                ///< its T; 0 where there is none
    Footprint fp;                ///< its footprint, per sample step
    bool three_d    = false;     ///< an ellipsoid
    double distance = HUGE_VAL;  ///< along the ray
    /// Which surface: a plane layer's index, or the layer count plus the
    /// ellipsoid's place among the scene's ellipsoids (the same in every
    /// frame of one scene); -1 where there is none.
    int surface = -1;
};

struct RenderOptions {
    /// At most this many threads (OpenImageIO's parallel_for); 0: as many
    /// as OpenImageIO's `threads` attribute allows (every core unless set).
    int threads = 0;
    int samples = 1;  ///< N: N×N samples per pixel
    /// false: every ray tests every ellipsoid (the plain path the binned
    /// one must equal, for tests).
    bool cull = true;
    /// true: each row's texture samples are evaluated in packets, per
    /// material (GardnerTexture::eval2d_packet(), eval3d_packet());
    /// false: one at a time by eval2d() and eval3d() (the plain path the
    /// packet one equals within kPacketTolerance, for tests and
    /// gardner-bench).
    bool packets = true;
    /// The pixels to render; empty: the whole image.  A pixel's value does
    /// not depend on which others are rendered, so parts of a frame
    /// stitched together equal the whole frame bit for bit.
    PixelRect region;
    /// Called about ten times a second with the rows done so far, from
    /// one render thread at a time, and last from the calling thread with
    /// (rows, rows).
    std::function<void(int rows_done, int rows)> progress;
    /// T and TR of every hit; null: each material's own (the model).
    const SurfaceShader* shader = nullptr;
};

class Renderer {
public:
    /// Everything the render needs, built once: camera, textures, resolved
    /// T1, limb functions, screen bounds and tile bins.  Fails (naming the
    /// JSON path) for a camera that sees nothing.
    static Expected<std::unique_ptr<Renderer>> Create(const Scene& scene,
                                                      Background background);
    ~Renderer();

    /// Channel names in pixel order: R,G,B,A, then <layer>.R,G,B,A for each
    /// layer, then Z.
    std::vector<std::string> channel_names() const;
    int nchannels() const { return 4 + 4 * int(m_layers.size()) + 1; }
    int width() const { return m_camera.width(); }
    int height() const { return m_camera.height(); }
    const Camera& camera() const { return m_camera; }

    /// Render every pixel of the region into `pixels` (its width × height ×
    /// nchannels floats, its first row first).
    void render(const RenderOptions& options, PixelBuffer& pixels) const;

    /// The region `options` asks for, or the whole image.
    PixelRect region_of(const RenderOptions& options) const;

    /// Receives each finished row of the region: its width × nchannels
    /// floats; `row` counts from the top of the image.  Called from the
    /// render threads, once per row, rows in any order.
    using RowSink = std::function<void(int row, const float* pixels)>;
    /// Render every pixel of the region, handing each row to `sink` as it
    /// is done (the whole image in float never needs to exist).
    void render(const RenderOptions& options, const RowSink& sink) const;

    /// One pixel's channels (what render() writes there with `packets`
    /// false).
    void render_pixel(int i, int j, int samples, bool cull, float* out,
                      const SurfaceShader* shader = nullptr) const;

    /// The samples at continuous pixel positions (px[k], py[k]) (pixel
    /// (i, j)'s centre is (i + 0.5, j + 0.5)), their ray differentials
    /// `scale` of a pixel step, each what render() computes for a sample
    /// there: evaluated in packets across the n, with options.shader.
    void trace(int n, const double* px, const double* py, double scale,
               const RenderOptions& options, SampleTrace* out) const;

    /// How many ellipsoids are visible (non-empty screen bounds).
    size_t visible_ellipsoids() const { return m_objects.size(); }

private:
    Renderer(const Camera& camera)
        : m_camera(camera)
    {
    }

    /// A texture with its shading and translucency constants (eq. 8-11).
    struct Material {
        std::optional<GardnerTexture> texture;
        ShadingParams shading;
        double T1 = 0, T2 = 0, D = 1;
        double widen = 0;  ///< aa_widen: k of widen_ramp(), 0 unless Widen
        AARamp ramp  = AARamp::Expect;  ///< model.md §5.5
        /// Whether T's evaluation gives the removed variance σ².
        bool wants_sigma2() const
        {
            return widen > 0 || ramp == AARamp::Expect;
        }
        /// TR of T and its removed variance `s2`: eq. 9 on a plane (`limb`
        /// null), eq. 11 on an ellipsoid, as aa_ramp says (model.md §5.5).
        double translucency(double T, double s2, const LimbSample* limb) const
        {
            return filtered_translucency(T, { T1, T2, D }, ramp, widen, s2,
                                         limb);
        }
    };
    struct Object {  ///< a visible ellipsoid
        Ellipsoid ellipsoid;
        LimbFunction limb;
        int layer    = 0;
        int material = 0;
        PixelRect rect;
        int surface  = 0;      ///< SampleTrace::surface
        bool rotated = false;  ///< texture_rotation: tex_rot is not I
        glm::dmat3 tex_rot { 1.0 };
        /// shadow_density: the ellipsoids that can lie on a sun ray from
        /// its surface, m_occluder_lists[shadow_begin, shadow_end).
        double shadow_density    = 0;
        ShadowTerms shadow_terms = ShadowTerms::DirectTexture;
        bool shadow_at_depth     = false;  ///< shadow_sampling = depth
        int shadow_begin = 0, shadow_end = 0;
    };
    struct Layer {
        std::string name;
        bool plane         = false;
        bool ground        = false;  ///< the opaque plane Z = 0 from above
        bool cloud_shadows = false;  ///< the ground: the clouds shadow it
        double altitude    = 0;
        int material       = 0;  ///< plane and ground layers
        bool rotated       = false;
        glm::dmat3 tex_rot { 1.0 };
    };
    /// One surface a ray meets, before shading: where along the ray and
    /// what.
    struct Hit {
        double s;   ///< ray parameter
        int order;  ///< ties in s: planes by layer, then ellipsoids by index
        int layer;
        int object;  ///< index into m_objects, or -1 for the layer's plane
    };
    /// A hit between the two halves of its shading: what its texture is
    /// evaluated at, and what finishing it needs besides T and TR.
    struct Surface {
        glm::dvec3 N { 0.0 };   ///< the surface normal at the hit
        glm::dvec3 Pt { 0.0 };  ///< the texture's point (planes: Pt.x, Pt.y)
        glm::dvec3 dPdu { 0.0 }, dPdv { 0.0 };  ///< Pt's, per sample step
        Footprint fp;
        /// Ellipsoids: the limb value (model.md §7.1), and its change per
        /// pixel step for aa_ramp=expect.
        LimbSample limb;
        double sun   = 1;  ///< shadow_density's transmittance of the sunlight
        int material = 0;
        bool three_d = false;  ///< eval3d (ellipsoids) or eval2d (planes)
        /// shadow_terms: which of eq. 8's terms `sun` dims (SPEC §6.1)
        ShadowTerms shadow_terms = ShadowTerms::DirectTexture;
    };
    struct Scratch;

    // The steps of Create(); each that can fail says why, naming the
    // scene's JSON path.

    /// The index of the material of `p` (shared with any earlier one of
    /// equal parameters, `by_key`).
    Expected<int> add_material(const ModelParams& p, const std::string& path,
                               std::map<std::string, int>& by_key);
    /// An ellipsoid's own material where it overrides its layer's keys
    /// (`material` keeps the layer's otherwise), and its texture rotation.
    Status ellipsoid_look(const EllipsoidDesc& ed,
                          std::map<std::string, int>& materials, int& material,
                          bool& rotated, glm::dmat3& tex_rot);
    /// Layer `index` with its visible ellipsoids; `sees_something` becomes
    /// true if the camera sees any of it.
    Status add_layer(const LayerDesc& desc, int index,
                     std::map<std::string, int>& materials,
                     bool& sees_something);
    /// shadow_density: the occluders of the layer's groups, and each
    /// visible ellipsoid's (object_of: desc's ellipsoid to m_objects, or -1).
    void add_shadow_groups(const LayerDesc& desc,
                           const std::vector<int>& object_of);
    static constexpr int kTile = 16;  ///< bin size in pixels
    /// Bin the ellipsoids' screen rectangles into kTile-pixel tiles.
    void bin_tiles();
    /// The tile of pixel (i, j).
    int tile_of(int i, int j) const;

    /// The ray of the sample at (px, py), its differentials per sample
    /// step (`scale` of a pixel).
    Ray sample_ray(double px, double py, double scale) const;
    /// Appends every surface `ray` (of pixel (i, j), in `tile`) meets
    /// ahead to `hits`, and sorts what it appended nearest first.
    void find_hits(const Ray& ray, int i, int j, bool cull, int tile,
                   std::vector<Hit>& hits) const;
    /// The geometry half of shading hit `h`: point, normal, footprint,
    /// texture point and sunlight; what the texture is evaluated at.  On
    /// an ellipsoid g's change per pixel step too where the material's
    /// aa_ramp is expect, or for a SurfaceShader (`for_shader`).
    void prepare_hit(const Ray& ray, const Hit& h, bool for_shader,
                     Surface& s) const;
    /// eq. 9 or 11 from the texture's T and removed variance `s2`: the
    /// hit's translucency TR.
    double translucency(const Hit& h, const Surface& s, double T,
                        double s2) const;
    /// The other half, from T and TR: `h`'s premultiplied colour (eq. 8,
    /// its opacity, haze) into `rgba`.
    void finish_hit(const Ray& ray, const Hit& h, const Surface& s, double T,
                    double TR, double* rgba) const;
    /// One sample: adds its composite and layers (premultiplied RGBA, in
    /// channel order without Z) to `acc`; its Z to `z`.
    void shade_sample(double px, double py, double scale, bool cull, int tile,
                      const SurfaceShader* shader, std::vector<Hit>& hits,
                      double* acc, float& z) const;
    /// Adds sample (px, py)'s ray and hits to the scratch's samples.
    void start_sample(double px, double py, double scale, bool cull,
                      Scratch& scr) const;
    /// Every started sample's hits shaded and composited in order, the
    /// texture evaluated in packets, pass by pass over the samples; with
    /// `first`, each sample's nearest surface is recorded there.
    void shade_samples(const SurfaceShader* shader, Scratch& scr,
                       SampleTrace* first) const;
    /// Pixels [x0, x1) of row j, as render_pixel() of each but with the
    /// texture evaluated in packets, pass by pass over the row's samples.
    void render_row_packets(int j, int x0, int x1, const RenderOptions& options,
                            Scratch& scratch, float* out) const;
    /// shadow_sampling = depth (model.md §10.9): the sun's transmittance
    /// of the hit P of `o` on `ray`, sun_transmittance() at kShadowDepths
    /// depths.
    double sun_at_depth(const Object& o,
                        const std::vector<const Ellipsoid*>& occluders,
                        const Ray& ray, const glm::dvec3& P) const;
    /// The ground's `cloud_shadows` (model.md §10.11): the sun's
    /// transmittance to ground point P, whose differentials per sample step
    /// are dPdu, dPdv: the product of the translucencies TR (eq. 9, eq. 11)
    /// of every cloud surface the sun ray from P crosses, each as the sun
    /// sees it (an ellipsoid's limb function g along L, its texture where
    /// the sunlight enters it), filtered over the ground's footprint
    /// carried along the ray.
    double ground_sun(const glm::dvec3& P, const glm::dvec3& dPdu,
                      const glm::dvec3& dPdv) const;
    /// Every ellipsoid of the scene (seen or not) and the sky planes above
    /// the ground, for ground_sun(); with a ground layer that has
    /// cloud_shadows and the sun above the horizon only.
    Status add_ground_shadows(const Scene& scene,
                              std::map<std::string, int>& materials);
    /// An ellipsoid as the sun sees it, for ground_sun().
    struct Caster {
        Ellipsoid ellipsoid;
        LimbFunction limb;  ///< orthographic along L
        int material = 0;
        bool rotated = false;
        glm::dmat3 tex_rot { 1.0 };
    };
    /// The depths sun_at_depth() averages over: each shadow edge becomes
    /// this many steps of 1/kShadowDepths of its height.
    static constexpr int kShadowDepths = 16;
    /// eq. 8 for normal N and view ray d, premultiplied by alpha.
    /// `sun` (shadow_density): the transmittance of the sun's light to
    /// the point, which scales the terms `terms` names (SPEC §6.1; 1: eq. 8
    /// as it is).
    void color_of(const Material& m, const glm::dvec3& N, const glm::dvec3& d,
                  double T, double alpha, double* rgba, double sun = 1,
                  ShadowTerms terms = ShadowTerms::DirectTexture) const;
    glm::dvec4 background(int i, int j, const glm::dvec3& d) const;

    Camera m_camera;
    glm::dvec3 m_sun_dir { 0.0 }, m_sun_rgb { 1.0 };
    Background m_background;
    std::vector<Material> m_materials;
    std::vector<Layer> m_layers;
    std::vector<Object> m_objects;
    int m_scene_ellipsoids = 0;  ///< of the layers added so far, seen or not
    std::vector<Ellipsoid> m_occluders;  ///< every shadowing ellipsoid
    std::vector<int> m_occluder_lists;   ///< indices into m_occluders
    /// add_ground_shadows(): the ellipsoids' grid, the ellipsoids and the
    /// plane layers ground_sun() crosses.
    std::optional<GroundShadowGrid> m_shadow_grid;
    std::vector<Caster> m_casters;
    std::vector<int> m_shadow_planes;
    bool m_haze              = false;
    double m_haze_visibility = 0;
    glm::dvec3 m_haze_color { 0.0 };
    int m_tiles_x = 0, m_tiles_y = 0;
    std::vector<std::vector<int>> m_tile_objects;  ///< per tile, sorted
};

}  // namespace gardner::scene
