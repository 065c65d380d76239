// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "setups.h"

#include "gardner/keys.h"
#include "gardner/shading.h"
#include "gardner/sky_view.h"
#include "gardner/util/hash.h"
#include "gardner/util/text.h"

#include "gardner/scene/render.h"
#include "gardner/scene/scene.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

namespace gardner::aa {

namespace {

    using namespace key_ranges;

    KeyTable aa_keys()
    {
        const char* a = "aa";
        return {
            // gardner-aa's setup keys (aa.md); the sky's are the plug-in's.
            real_key(a, "altitude", kAny, "2", nullptr, "the sky plane Z = A"),
            real_key(a, "camera_height", kAny, "0", nullptr, "the camera's Z"),
            real_key(a, "heading", kAny, "0", kDegrees, "as the plug-in's"),
            real_key(a, "pitch", kPitch, "10", kDegrees, "as the plug-in's"),
            real_key(a, "roll", kAny, "0", kDegrees, "as the plug-in's"),
            real_key(a, "fov", kFov, "40", kDegrees, "as the plug-in's"),
            real_key(a, "field_pitch", kPitch, "6", kDegrees,
                     "ellipsoids: the camera's pitch"),
            real_key(a, "field_fov", kFov, "40", kDegrees,
                     "ellipsoids: the field of view"),
            real_key(a, "step", kNonNegative, "0.01", nullptr,
                     "temporal frames: the camera's move per frame"),
        };
    }

    /// Footprint in base periods (Sample::nu).
    double base_periods(const Footprint& fp, const Lighting& light,
                        bool three_d)
    {
        double nu = std::max(fp.dx * light.fx, fp.dy * light.fy);
        return three_d ? std::max(nu, fp.dz * light.fx) : nu;
    }

    /// A uniform number in [0, 1) from (index, slot): the field's layout.
    double unit_hash(uint64_t index, uint64_t slot)
    {
        return hash_to_unit(mix64(mix64(index + 0x9e3779b97f4a7c15ull) ^ slot));
    }

    /// The renderer's hook: every hit's T and TR from the row's Shader.
    class ShaderHook final : public scene::SurfaceShader {
    public:
        explicit ShaderHook(const Shader& shader)
            : m_shader(shader)
        {
        }
        void shade(const scene::ShadeBatch& b) const override
        {
            if (b.three_d)
                m_shader.ellipsoid_batch(b.n, b.P, b.dPdu, b.dPdv, b.limb, b.T,
                                         b.TR);
            else
                m_shader.plane_batch(b.n, b.P, b.dPdu, b.dPdv, b.T, b.TR);
        }

    private:
        const Shader& m_shader;
    };

    /// A setup rendered by the scene library's renderer, the one
    /// gardner-composite runs: its camera, hit finding, order, eq. 8 and
    /// *over* (model.md §9) over a transparent black background, with the
    /// row's Shader giving each hit its T and TR.
    class RenderedView final : public View {
    public:
        RenderedView(std::unique_ptr<scene::Renderer> renderer,
                     const Lighting& light)
            : m_renderer(std::move(renderer))
            , m_light(light)
        {
        }
        int width() const override { return m_renderer->width(); }
        int height() const override { return m_renderer->height(); }

        void sample_row(int n, const double* px, const double* py,
                        const Shader& shader, Sample* out) const override
        {
            ShaderHook hook(shader);
            scene::RenderOptions options;
            options.shader = &hook;
            thread_local std::vector<scene::SampleTrace> traces;
            traces.resize(size_t(n));
            m_renderer->trace(n, px, py, 1.0, options, traces.data());
            for (int k = 0; k < n; ++k) {
                const scene::SampleTrace& t = traces[size_t(k)];
                Sample& o                   = out[k];
                o                           = Sample();
                o.TR                        = 1 - t.rgba[3];
                o.S                         = t.rgba[0];
                if (t.surface < 0)
                    continue;
                o.T        = t.T;
                o.nu       = base_periods(t.fp, m_light, t.three_d);
                o.distance = t.distance;
                o.id       = t.surface;
            }
        }

    private:
        std::unique_ptr<scene::Renderer> m_renderer;
        Lighting m_light;
    };

    /// model.md §8's plane view over a window: the plane straight on from below.
    class ZoomView final : public View {
    public:
        ZoomView(int W, int H, double x0, double y0, double x1, double y1,
                 const Lighting& light)
            : m_W(W)
            , m_H(H)
            , m_x0(x0)
            , m_y0(y0)
            , m_dx((x1 - x0) / W)
            , m_dy((y1 - y0) / H)
            , m_light(light)
        {
        }
        int width() const override { return m_W; }
        int height() const override { return m_H; }

        void sample_row(int n, const double* px, const double* py,
                        const Shader& shader, Sample* out) const override
        {
            thread_local std::vector<glm::dvec3> P, dPdu, dPdv;
            thread_local std::vector<double> T, TR;
            P.resize(size_t(n));
            dPdu.assign(size_t(n), glm::dvec3(m_dx, 0.0, 0.0));
            dPdv.assign(size_t(n), glm::dvec3(0.0, m_dy, 0.0));
            T.resize(size_t(n));
            TR.resize(size_t(n));
            // model.md §8: x = x0 + (i + 1/2)·(x1 - x0)/W at pixel centres.
            for (int k = 0; k < n; ++k)
                P[k] = glm::dvec3(m_x0 + px[k] * m_dx, m_y0 + py[k] * m_dy,
                                  0.0);
            shader.plane_batch(n, P.data(), dPdu.data(), dPdv.data(), T.data(),
                               TR.data());
            const glm::dvec3 N(0.0, 0.0, -1.0), V(0.0, 0.0, -1.0);
            const double nu = base_periods(Footprint { std::fabs(m_dx),
                                                       std::fabs(m_dy), 0 },
                                           m_light, false);
            for (int k = 0; k < n; ++k) {
                Sample& o = out[k];
                o         = Sample();
                o.T       = T[k];
                o.TR      = TR[k];
                o.S = shade_surface(m_light.shading, N, V, m_light.sun, o.T)
                      * m_light.shading.color.r * (1 - o.TR);
                o.nu       = nu;
                o.distance = 0;
                o.id       = 0;
            }
        }

    private:
        int m_W, m_H;
        double m_x0, m_y0, m_dx, m_dy;
        Lighting m_light;
    };

}  // namespace

const KeyTable&
aa_key_table()
{
    return registered_key_table(kAAKeys, aa_keys);
}

double
aa_key_default(const char* name)
{
    return key_default(*find_key(aa_key_table(), "aa", name));
}

Status
set_setup_param(SetupParams& p, const std::string& key,
                const std::string& value, bool& known)
{
    known = true;
    // The numbers: read and refused through the key table, in the words
    // of the plug-in's keys of the same name.
    static const std::pair<const char*, double SetupParams::*> numbers[]
        = { { "altitude", &SetupParams::altitude },
            { "camera_height", &SetupParams::camera_height },
            { "heading", &SetupParams::heading },
            { "pitch", &SetupParams::pitch },
            { "roll", &SetupParams::roll },
            { "fov", &SetupParams::fov },
            { "field_pitch", &SetupParams::field_pitch },
            { "field_fov", &SetupParams::field_fov },
            { "step", &SetupParams::step } };
    for (const auto& [name, field] : numbers)
        if (key == name)
            return set_number(*find_key(aa_key_table(), "aa", name), value,
                              p.*field);
    if (key == "zoom" || key == "zoom_center") {
        double v[2];
        Status why = parse_numbers(value, 2, v);
        bool zoom  = key == "zoom";
        const char* expected
            = zoom ? "NU0,NU1: two footprints in base periods > 0"
                   : "X,Y: two numbers";
        if (!why.ok())
            return bad_value(key, value, why.message(), expected);
        if (zoom && !(v[0] > 0 && v[1] > 0))
            return bad_value(key, value, "is out of range", expected);
        (zoom ? p.zoom_from : p.zoom_x) = v[0];
        (zoom ? p.zoom_to : p.zoom_y)   = v[1];
        return {};
    }
    known = false;
    return {};
}

namespace {

    /// A number as JSON writes it: the shortest text that reads back to it.
    std::string json_number(double v) { return format_number(v); }

    std::string json_vec3(const glm::dvec3& v)
    {
        return "[" + json_number(v.x) + ", " + json_number(v.y) + ", "
               + json_number(v.z) + "]";
    }

    /// The model keys of a layer as JSON members: numbers as numbers,
    /// "x,y,z" as arrays, the rest as strings (set_param() reads each back
    /// to the same value).
    std::string json_model_keys(const ModelParams& model)
    {
        std::string out;
        for (const auto& [key, value] : param_strings(model)) {
            double v;
            std::string json;
            if (value.find(',') != std::string::npos)
                json = "[" + value + "]";
            else if (parse_number(value, v).ok())
                json = value;
            else
                json = "\"" + value + "\"";
            out += ", \"" + key + "\": " + json;
        }
        return out;
    }

    /// The scene's camera, sun and background: a pinhole at `pos` with the
    /// setup's heading, `pitch` and roll, the sun of `light`, and black
    /// that adds nothing under the clouds.
    std::string json_frame(const glm::dvec3& pos, const SetupParams& p,
                           double pitch, double fov, const Lighting& light,
                           int W, int H)
    {
        return "{\n  \"camera\": {\"position\": " + json_vec3(pos)
               + ", \"heading\": " + json_number(p.heading) + ", \"pitch\": "
               + json_number(pitch) + ", \"roll\": " + json_number(p.roll)
               + ", \"vfov\": " + json_number(fov) + ", \"resolution\": ["
               + std::to_string(W) + ", " + std::to_string(H)
               + "]},\n  \"sun\": {\"direction\": " + json_vec3(light.sun)
               + "},\n  \"background\": {\"color\": [0, 0, 0, 0]},\n";
    }

    /// The camera of frame `frame`: from (0, 0, camera_height), moved
    /// forward along the view by frame·step·|altitude - camera_height|.
    glm::dvec3 frame_position(const SetupParams& p, double pitch, int frame)
    {
        glm::dvec3 forward, up;
        Camera::orientation(p.heading, pitch, p.roll, forward, up);
        double h = std::fabs(p.altitude - p.camera_height);
        return glm::dvec3(0.0, 0.0, p.camera_height)
               + (frame * p.step * h) * forward;
    }

    /// The view of a setup's scene text, through the scene library.
    Expected<std::unique_ptr<View>> rendered_view(const std::string& json,
                                                  const Lighting& light)
    {
        scene::Scene sc;
        if (Status why = scene::parse_scene(json, "", sc); !why.ok())
            return why;
        scene::Background black;  // transparent: composites add nothing
        black.color = glm::dvec4(0.0);
        auto r      = scene::Renderer::Create(sc, black);
        if (!r)
            return r.status();
        return std::unique_ptr<View>(
            std::make_unique<RenderedView>(std::move(*r), light));
    }

}  // namespace

std::string
sky_scene_json(const SetupParams& p, const Lighting& light, int W, int H,
               int frame)
{
    return json_frame(frame_position(p, p.pitch, frame), p, p.pitch, p.fov,
                      light, W, H)
           + "  \"layers\": [{\"name\": \"sky\", \"type\": \"plane\", "
             "\"altitude\": "
           + json_number(p.altitude) + json_model_keys(light.model) + "}]\n}\n";
}

Expected<std::unique_ptr<View>>
make_sky_view(const SetupParams& p, const Lighting& light, int W, int H,
              int frame)
{
    if (p.altitude == p.camera_height)
        return Status::error("the camera is on the sky plane (altitude = "
                             "camera_height): it sees the plane edge-on");
    glm::dvec3 forward, up;
    Camera::orientation(p.heading, p.pitch, p.roll, forward, up);
    Expected<Camera> camera = Camera::pinhole(frame_position(p, p.pitch, frame),
                                              forward, up, p.fov, W, H);
    if (!camera)
        return camera.status();
    if (!camera_sees_plane(*camera, p.altitude))
        return Status::error("the sky camera sees no plane: with the camera "
                             "below the plane, raise pitch or fov");
    return rendered_view(sky_scene_json(p, light, W, H, frame), light);
}

SweepSky
sweep_sky(int k)
{
    constexpr uint64_t kGamma = 0x9e3779b97f4a7c15ull;  // SplitMix64's step
    uint64_t x                = kSweepState + uint64_t(4 * (k - 1)) * kGamma;
    auto next                 = [&x] { return mix64(x += kGamma); };
    SweepSky s;
    s.seed    = next();
    s.heading = 360 * hash_to_unit(next());
    s.roll    = -30 + 60 * hash_to_unit(next());
    s.pitch   = 5 + 15 * hash_to_unit(next());
    return s;
}

int
sweep_index(const std::string& name)
{
    for (int k = 1; k <= kSweepSkies; ++k)
        if (name == "sweep" + std::to_string(k))
            return k;
    return 0;
}

double
zoom_footprint(const SetupParams& p, int k, int n)
{
    double f = n > 1 ? double(k) / (n - 1) : 0.0;
    return p.zoom_from * std::pow(p.zoom_to / p.zoom_from, f);
}

std::unique_ptr<View>
make_zoom_view(const SetupParams& p, const Lighting& light, int W, int H, int k,
               int n)
{
    double h = zoom_footprint(p, k, n) * H / std::max(light.fx, light.fy);
    double w = h * W / H;
    return std::make_unique<ZoomView>(W, H, p.zoom_x - w / 2, p.zoom_y - h / 2,
                                      p.zoom_x + w / 2, p.zoom_y + h / 2,
                                      light);
}

std::string
ellipsoid_scene_json(const SetupParams& p, const Lighting& light, int W, int H,
                     int frame)
{
    // The deck: 7 columns × 12 rows of flattened ellipsoids (radii about
    // 0.9, 0.6, 0.3 times the deck's height above the camera), from 2 to
    // 31 heights away along the heading, each jittered, resized and turned
    // about Z by a fixed hash: a grazing view of many cloud undersides.
    const double ah = std::fabs(p.altitude - p.camera_height);
    glm::dvec3 fwd, up;
    Camera::orientation(p.heading, 0, 0, fwd, up);
    glm::dvec3 right = glm::normalize(glm::cross(fwd, glm::dvec3(0, 0, 1)));
    std::string list;
    for (int row = 0; row < 12; ++row)
        for (int col = -3; col <= 3; ++col) {
            uint64_t idx = uint64_t(row * 16 + col + 8);
            double along = (2 + 2.6 * row + 0.8 * (unit_hash(idx, 1) - 0.5))
                           * ah;
            double side  = (2.2 * col + 0.8 * (unit_hash(idx, 2) - 0.5)) * ah;
            double z     = p.altitude + 0.2 * (unit_hash(idx, 3) - 0.5) * ah;
            double size  = 0.8 + 0.4 * unit_hash(idx, 4);
            glm::dvec3 c = along * fwd + side * right;
            c.z          = z;
            glm::dvec3 radii(0.9 * size * ah, 0.6 * size * ah, 0.3 * size * ah);
            glm::dvec3 rot(0.0, 0.0, 180 * unit_hash(idx, 5));
            list += std::string(list.empty() ? "" : ",\n") + "    {\"center\": "
                    + json_vec3(c) + ", \"radii\": " + json_vec3(radii)
                    + ", \"rotation\": " + json_vec3(rot) + "}";
        }
    return json_frame(frame_position(p, p.field_pitch, frame), p, p.field_pitch,
                      p.field_fov, light, W, H)
           + "  \"layers\": [{\"name\": \"deck\", \"type\": "
             "\"ellipsoids\""
           + json_model_keys(light.model) + ", \"ellipsoids\": [\n" + list
           + "]}]\n}\n";
}

Expected<std::unique_ptr<View>>
make_ellipsoid_view(const SetupParams& p, const Lighting& light, int W, int H,
                    int frame)
{
    if (p.altitude == p.camera_height)
        return Status::error("the ellipsoid deck is at the camera's height "
                             "(altitude = camera_height)");
    return rendered_view(ellipsoid_scene_json(p, light, W, H, frame), light);
}

}  // namespace gardner::aa
