// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "scenes.h"

#include "gardner/keys.h"
#include "gardner/shading.h"
#include "gardner/util/hash.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

namespace gardner::aa {

namespace {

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

    /// The sky plane through a pinhole camera (the plug-in's view=sky).
    class SkyPlaneView final : public View {
    public:
        SkyPlaneView(const Camera& camera, double altitude,
                     const Lighting& light)
            : m_camera(camera)
            , m_altitude(altitude)
            , m_light(light)
            , m_N(0.0, 0.0, camera.position().z < altitude ? -1.0 : 1.0)
        {
        }
        int width() const override { return m_camera.width(); }
        int height() const override { return m_camera.height(); }

        void sample_row(int n, const double* px, const double* py,
                        const Shader& shader, Sample* out) const override
        {
            // The hits of the row, then one batch of plane(), then eq. 8.
            thread_local std::vector<int> hit;
            thread_local std::vector<glm::dvec3> P, dPdu, dPdv, V;
            thread_local std::vector<double> T, TR;
            hit.clear();
            P.clear();
            dPdu.clear();
            dPdv.clear();
            V.clear();
            for (int k = 0; k < n; ++k) {
                out[k]   = Sample();
                Ray ray  = m_camera.generate_ray(px[k], py[k]);
                double s = (m_altitude - ray.o.z)
                           / ray.d.z;  // eq. 1: Z - A = 0
                if (!(s > 0) || !std::isfinite(s))
                    continue;  // at and below the horizon: nothing
                glm::dvec3 u, v;
                hit_differentials(ray, s, m_N, u, v);
                hit.push_back(k);
                P.push_back(ray.o + s * ray.d);
                dPdu.push_back(u);
                dPdv.push_back(v);
                V.push_back(-glm::normalize(ray.d));
                out[k].distance = s * glm::length(ray.d);
            }
            const int m = int(hit.size());
            T.resize(size_t(m));
            TR.resize(size_t(m));
            shader.plane_batch(m, P.data(), dPdu.data(), dPdv.data(), T.data(),
                               TR.data());
            for (int h = 0; h < m; ++h) {
                Sample& o    = out[hit[h]];
                o.T          = T[h];
                o.TR         = TR[h];
                double alpha = 1 - o.TR;
                o.S = shade_surface(m_light.shading, m_N, V[h], m_light.sun,
                                    o.T)
                      * m_light.shading.color.r
                      * alpha;  // eq. 8, premultiplied
                o.nu = base_periods(footprint_from_derivatives(dPdu[h], dPdv[h]),
                                    m_light, false);
                o.id = 0;
            }
        }

    private:
        Camera m_camera;
        double m_altitude;
        Lighting m_light;
        glm::dvec3 m_N;  ///< the plane's normal, facing the camera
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

    /// Ellipsoids composited nearest first (model.md §9), eq. 11 with the limb
    /// function of each (model.md §7.1).
    class EllipsoidFieldView final : public View {
    public:
        struct Object {
            Ellipsoid e;
            LimbFunction limb;
            double radius;  ///< bounding sphere about the centre
        };
        EllipsoidFieldView(const Camera& camera, std::vector<Object> objects,
                           const Lighting& light)
            : m_camera(camera)
            , m_objects(std::move(objects))
            , m_light(light)
        {
        }
        int width() const override { return m_camera.width(); }
        int height() const override { return m_camera.height(); }

        void sample_row(int n, const double* px, const double* py,
                        const Shader& shader, Sample* out) const override
        {
            // Each sample's hits nearest first; then in rounds, the h-th hit
            // of every sample still not opaque in one ellipsoid() batch,
            // composited over what is in front of it.
            struct Pending {
                Ray ray;
                double dd;
                int first, count;  ///< its hits in `hits`
                double C, A;       ///< premultiplied composite so far
            };
            thread_local std::vector<Pending> pend;
            thread_local std::vector<std::pair<double, int>> hits;
            pend.resize(size_t(n));
            hits.clear();
            int rounds = 0;
            for (int k = 0; k < n; ++k) {
                Pending& q = pend[k];
                q.ray      = m_camera.generate_ray(px[k], py[k]);
                q.dd       = glm::dot(q.ray.d, q.ray.d);
                q.first    = int(hits.size());
                q.C = q.A = 0;
                for (int j = 0; j < int(m_objects.size()); ++j) {
                    const Object& o = m_objects[j];
                    // The bounding sphere first: most rays miss most ellipsoids.
                    glm::dvec3 oc = o.e.center() - q.ray.o;
                    double along  = glm::dot(oc, q.ray.d);
                    if (glm::dot(oc, oc) - along * along / q.dd
                        > o.radius * o.radius)
                        continue;
                    if (auto e = o.e.intersect(q.ray.o, q.ray.d))
                        hits.push_back({ e->s_entry, j });
                }
                q.count = int(hits.size()) - q.first;
                std::sort(hits.begin() + q.first, hits.end());
                rounds = std::max(rounds, q.count);
                out[k] = Sample();
            }
            thread_local std::vector<int> who;
            thread_local std::vector<glm::dvec3> P, N, dPdu, dPdv;
            thread_local std::vector<double> g, T, TR;
            for (int h = 0; h < rounds; ++h) {
                who.clear();
                P.clear();
                N.clear();
                dPdu.clear();
                dPdv.clear();
                g.clear();
                for (int k = 0; k < n; ++k) {
                    const Pending& q = pend[k];
                    if (h >= q.count || !(q.A < 1))
                        continue;
                    const Object& o = m_objects[hits[q.first + h].second];
                    double s        = hits[q.first + h].first;
                    glm::dvec3 p    = q.ray.o + s * q.ray.d;
                    glm::dvec3 nrm  = o.e.normal(p);
                    glm::dvec3 u, v;
                    hit_differentials(q.ray, s, nrm, u, v);
                    who.push_back(k);
                    P.push_back(p);
                    N.push_back(nrm);
                    dPdu.push_back(u);
                    dPdv.push_back(v);
                    g.push_back(o.limb.g(q.ray.o, q.ray.d));
                }
                const int m = int(who.size());
                T.resize(size_t(m));
                TR.resize(size_t(m));
                shader.ellipsoid_batch(m, P.data(), dPdu.data(), dPdv.data(),
                                       g.data(), T.data(), TR.data());
                for (int w = 0; w < m; ++w) {
                    const int k        = who[w];
                    Pending& q         = pend[k];
                    const glm::dvec3 V = -q.ray.d / std::sqrt(q.dd);
                    double alpha       = 1 - TR[w];
                    double I           = shade_surface(m_light.shading, N[w], V,
                                                       m_light.sun,
                                                       T[w])
                               * m_light.shading.color.r;  // eq. 8
                    q.C += (1 - q.A) * I * alpha;  // over, nearest first
                    q.A += (1 - q.A) * alpha;
                    if (h == 0) {
                        Sample& o = out[k];
                        o.T       = T[w];
                        o.nu = base_periods(footprint_from_derivatives(dPdu[w],
                                                                       dPdv[w]),
                                            m_light, true);
                        o.distance = hits[q.first].first * std::sqrt(q.dd);
                        o.id       = hits[q.first].second;
                    }
                }
            }
            for (int k = 0; k < n; ++k) {
                out[k].S  = pend[k].C;
                out[k].TR = 1 - pend[k].A;
            }
        }

    private:
        Camera m_camera;
        std::vector<Object> m_objects;
        Lighting m_light;
    };

}  // namespace

std::string
set_scene_param(SceneParams& p, const std::string& key,
                const std::string& value, bool& known)
{
    known = true;
    // The numbers: read and refused through the key table, in the words
    // of the plug-in's keys of the same name.
    static const std::pair<const char*, double SceneParams::*> numbers[]
        = { { "altitude", &SceneParams::altitude },
            { "camera_height", &SceneParams::camera_height },
            { "heading", &SceneParams::heading },
            { "pitch", &SceneParams::pitch },
            { "roll", &SceneParams::roll },
            { "fov", &SceneParams::fov },
            { "field_pitch", &SceneParams::field_pitch },
            { "field_fov", &SceneParams::field_fov },
            { "step", &SceneParams::step } };
    for (const auto& [name, field] : numbers)
        if (key == name)
            return set_number(*find_key("aa", name), value, p.*field);
    if (key == "zoom" || key == "zoom_center") {
        double v[2];
        std::string why = parse_numbers(value, 2, v);
        bool zoom       = key == "zoom";
        const char* expected
            = zoom ? "NU0,NU1: two footprints in base periods > 0"
                   : "X,Y: two numbers";
        if (!why.empty())
            return bad_value_message(key, value, why, expected);
        if (zoom && !(v[0] > 0 && v[1] > 0))
            return bad_value_message(key, value, "is out of range", expected);
        (zoom ? p.zoom_from : p.zoom_x) = v[0];
        (zoom ? p.zoom_to : p.zoom_y)   = v[1];
        return {};
    }
    known = false;
    return {};
}

std::unique_ptr<View>
make_sky_view(const SceneParams& p, const Lighting& light, int W, int H,
              int frame, std::string* error)
{
    if (p.altitude == p.camera_height) {
        if (error)
            *error = "the camera is on the sky plane (altitude = "
                     "camera_height): it sees the plane edge-on";
        return nullptr;
    }
    glm::dvec3 forward, up;
    Camera::orientation(p.heading, p.pitch, p.roll, forward, up);
    double h       = std::fabs(p.altitude - p.camera_height);
    glm::dvec3 pos = glm::dvec3(0.0, 0.0, p.camera_height)
                     + (frame * p.step * h) * forward;
    std::optional<Camera> camera = Camera::pinhole(pos, forward, up, p.fov, W,
                                                   H, error);
    if (!camera)
        return nullptr;
    auto view = std::make_unique<SkyPlaneView>(*camera, p.altitude, light);
    // Some ray meets the plane ahead iff (A - o.z)·d.z > 0 at a corner.
    bool sees = false;
    for (double py : { 0.5, H - 0.5 })
        for (double px : { 0.5, W - 0.5 }) {
            Ray r = camera->generate_ray(px, py);
            sees |= (p.altitude - r.o.z) * r.d.z > 0;
        }
    if (!sees) {
        if (error)
            *error = "the sky camera sees no plane: with the camera below "
                     "the plane, raise pitch or fov";
        return nullptr;
    }
    return view;
}

double
zoom_footprint(const SceneParams& p, int k, int n)
{
    double f = n > 1 ? double(k) / (n - 1) : 0.0;
    return p.zoom_from * std::pow(p.zoom_to / p.zoom_from, f);
}

std::unique_ptr<View>
make_zoom_view(const SceneParams& p, const Lighting& light, int W, int H, int k,
               int n)
{
    double h = zoom_footprint(p, k, n) * H / std::max(light.fx, light.fy);
    double w = h * W / H;
    return std::make_unique<ZoomView>(W, H, p.zoom_x - w / 2, p.zoom_y - h / 2,
                                      p.zoom_x + w / 2, p.zoom_y + h / 2,
                                      light);
}

std::unique_ptr<View>
make_ellipsoid_view(const SceneParams& p, const Lighting& light, int W, int H,
                    int frame, std::string* error)
{
    if (p.altitude == p.camera_height) {
        if (error)
            *error = "the ellipsoid deck is at the camera's height "
                     "(altitude = camera_height)";
        return nullptr;
    }
    glm::dvec3 view_dir, view_up;
    Camera::orientation(p.heading, p.field_pitch, p.roll, view_dir, view_up);
    glm::dvec3 pos = glm::dvec3(0.0, 0.0, p.camera_height)
                     + (frame * p.step
                        * std::fabs(p.altitude - p.camera_height))
                           * view_dir;
    std::optional<Camera> camera = Camera::pinhole(pos, view_dir, view_up,
                                                   p.field_fov, W, H, error);
    if (!camera)
        return nullptr;
    // The deck: 7 columns × 12 rows of flattened ellipsoids (radii about
    // 0.9, 0.6, 0.3 times the deck's height above the camera), from 2 to
    // 31 heights away along the heading, each jittered, resized and turned
    // about Z by a fixed hash: a grazing view of many cloud undersides.
    const double h  = p.altitude - p.camera_height;
    const double ah = std::fabs(h);
    glm::dvec3 fwd, up;
    Camera::orientation(p.heading, 0, 0, fwd, up);
    glm::dvec3 right = glm::normalize(glm::cross(fwd, glm::dvec3(0, 0, 1)));
    std::vector<EllipsoidFieldView::Object> objects;
    for (int row = 0; row < 12; ++row)
        for (int col = -3; col <= 3; ++col) {
            uint64_t idx = uint64_t(row * 16 + col + 8);
            double along = (2 + 2.6 * row + 0.8 * (unit_hash(idx, 1) - 0.5))
                           * ah;
            double side  = (2.2 * col + 0.8 * (unit_hash(idx, 2) - 0.5)) * ah;
            double z     = p.altitude + 0.2 * (unit_hash(idx, 3) - 0.5) * ah;
            double size  = 0.8 + 0.4 * unit_hash(idx, 4);
            glm::dvec3 c = glm::dvec3(0, 0, 0) + along * fwd + side * right;
            c.z          = z;
            glm::dvec3 radii(0.9 * size * ah, 0.6 * size * ah, 0.3 * size * ah);
            glm::dvec3 rot(0.0, 0.0, 180 * unit_hash(idx, 5));
            std::optional<Ellipsoid> e = Ellipsoid::from_center_radii(c, radii,
                                                                      rot);
            if (!e)
                continue;
            std::optional<LimbFunction> limb
                = LimbFunction::for_camera(*e, *camera);
            if (!limb)
                continue;  // model.md §7.1: a camera inside sees it absent
            objects.push_back({ *e, *limb, radii.x * 1.000001 });
        }
    return std::make_unique<EllipsoidFieldView>(*camera, std::move(objects),
                                                light);
}

}  // namespace gardner::aa
