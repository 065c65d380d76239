// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/scene/render.h"

#include "gardner/sky_view.h"

#include "gardner/shading.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include <OpenImageIO/parallel.h>

#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>

namespace gardner::scene {

namespace {

    /// The texture point and footprint for a hit at P with differentials
    /// dPdu, dPdv under a texture rotation R about `pivot`: P' = Rᵀ(P - pivot)
    /// + pivot, the differentials turned alike.
    void turn_texture(const glm::dmat3& R, const glm::dvec3& pivot,
                      glm::dvec3& P, glm::dvec3& dPdu, glm::dvec3& dPdv)
    {
        glm::dmat3 Rt = glm::transpose(R);
        P             = Rt * (P - pivot) + pivot;
        dPdu          = Rt * dPdu;
        dPdv          = Rt * dPdv;
    }

    /// The limb value g of `f` on the ray o + s·d (model.md §7.1) and, with
    /// `steps`, its change per sample step from the ray's differentials
    /// (do_, dd_ of its origin and direction; model.md §5.5, central
    /// differences).
    LimbSample limb_sample(const LimbFunction& f, const glm::dvec3& o,
                           const glm::dvec3& d, const glm::dvec3& do_u,
                           const glm::dvec3& dd_u, const glm::dvec3& do_v,
                           const glm::dvec3& dd_v, bool steps)
    {
        LimbSample s;
        s.g = f.g(o, d);
        if (steps) {
            s.g_u = (f.g(o + do_u, d + dd_u) - f.g(o - do_u, d - dd_u)) / 2;
            s.g_v = (f.g(o + do_v, d + dd_v) - f.g(o - do_v, d - dd_v)) / 2;
        }
        return s;
    }

}  // namespace

void
PixelBuffer::Free::operator()(float* p) const
{
    std::free(p);
}

void
PixelBuffer::allocate(size_t count)
{
    constexpr size_t kHuge = size_t(2) << 20;
    size_t bytes = (count * sizeof(float) + kHuge - 1) / kHuge * kHuge;
    void* p      = std::aligned_alloc(kHuge, std::max(bytes, kHuge));
    if (!p)
        throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    madvise(p, bytes, MADV_HUGEPAGE);  // a hint: failure changes nothing
#endif
    m_data.reset(static_cast<float*>(p));
    m_size = count;
}

Renderer::~Renderer() = default;

Expected<int>
Renderer::add_material(const ModelParams& p, const std::string& path,
                       std::map<std::string, int>& by_key)
{
    std::string key = to_string(p);
    auto found      = by_key.find(key);
    if (found != by_key.end())
        return found->second;
    Expected<GardnerTexture> texture = GardnerTexture::Create(p.texture);
    if (!texture)
        return texture.status().prefixed(path + ": ");
    Material m;
    m.texture = std::move(*texture);
    m.shading = p.shading;
    m.T1      = resolve_t1(p.texture, p.translucency);
    m.T2      = p.translucency.t2;
    m.D       = p.translucency.d;
    m.ramp    = p.translucency.aa_ramp;
    m.widen   = m.ramp == AARamp::Widen ? p.translucency.aa_widen : 0.0;
    m_materials.push_back(std::move(m));
    return by_key[key] = int(m_materials.size()) - 1;
}

void
Renderer::add_shadow_groups(const LayerDesc& desc,
                            const std::vector<int>& object_of)
{
    // Each group's ellipsoids (seen or not) are occluders; each seen one
    // keeps the list of those that can lie on its sun rays.
    for (size_t g0 = 0; g0 < desc.ellipsoids.size();) {
        size_t g1 = g0;
        while (g1 < desc.ellipsoids.size()
               && desc.ellipsoids[g1].group == desc.ellipsoids[g0].group)
            ++g1;
        std::vector<const Ellipsoid*> group;
        for (size_t e = g0; e < g1; ++e)
            group.push_back(&desc.ellipsoids[e].ellipsoid);
        std::vector<std::vector<int>> cand = sun_candidates(group, m_sun_dir);

        const int base = int(m_occluders.size());
        for (size_t e = g0; e < g1; ++e)
            m_occluders.push_back(desc.ellipsoids[e].ellipsoid);
        for (size_t e = g0; e < g1; ++e) {
            if (object_of[e] < 0)
                continue;
            Object& o         = m_objects[size_t(object_of[e])];
            o.shadow_density  = desc.shadow_density;
            o.shadow_terms    = desc.shadow_terms;
            o.shadow_at_depth = desc.shadow_at_depth;
            o.shadow_begin    = int(m_occluder_lists.size());
            for (int j : cand[e - g0])
                m_occluder_lists.push_back(base + j);
            o.shadow_end = int(m_occluder_lists.size());
        }
        g0 = g1;
    }
}

Status
Renderer::ellipsoid_look(const EllipsoidDesc& ed,
                         std::map<std::string, int>& materials, int& material,
                         bool& rotated, glm::dmat3& tex_rot)
{
    if (ed.has_overrides) {
        Expected<int> own = add_material(ed.params, ed.path, materials);
        if (!own)
            return own.status();
        material = *own;
    }
    if (ed.texture_rotation != glm::dvec3(0.0)) {
        rotated = true;
        tex_rot = texture_rotation_matrix(ed.texture_rotation);
    }
    return {};
}

Status
Renderer::add_layer(const LayerDesc& desc, int index,
                    std::map<std::string, int>& materials, bool& sees_something)
{
    Layer layer;
    layer.name             = desc.name;
    layer.plane            = desc.kind == LayerDesc::Kind::Plane;
    layer.ground           = desc.kind == LayerDesc::Kind::Ground;
    layer.cloud_shadows    = layer.ground && desc.cloud_shadows;
    layer.altitude         = layer.ground ? 0.0 : desc.altitude;
    Expected<int> material = add_material(desc.params, desc.path, materials);
    if (!material)
        return material.status();
    layer.material = *material;
    if (desc.texture_rotation != glm::dvec3(0.0)) {
        layer.rotated = true;
        layer.tex_rot = texture_rotation_matrix(desc.texture_rotation);
    }
    if ((layer.plane || layer.ground)
        && camera_sees_plane(m_camera, layer.altitude))
        sees_something = true;
    const size_t first_object = m_objects.size();
    std::vector<int> object_of(desc.ellipsoids.size(), -1);
    for (size_t e = 0; e < desc.ellipsoids.size(); ++e) {
        const EllipsoidDesc& ed = desc.ellipsoids[e];
        std::optional<LimbFunction> limb
            = LimbFunction::for_camera(ed.ellipsoid, m_camera);
        if (!limb)
            continue;  // model.md §7.1: a camera inside sees it absent
        PixelRect rect = screen_bounds(ed.ellipsoid, m_camera);
        if (rect.empty())
            continue;
        Object o { ed.ellipsoid, *limb, index, layer.material, rect };
        o.surface = m_scene_ellipsoids + int(e);  // + the layer count, later
        if (Status s = ellipsoid_look(ed, materials, o.material, o.rotated,
                                      o.tex_rot);
            !s.ok())
            return s;
        object_of[e] = int(m_objects.size());
        m_objects.push_back(std::move(o));
        sees_something = true;
    }
    if (desc.shadow_density > 0 && m_objects.size() > first_object)
        add_shadow_groups(desc, object_of);
    m_scene_ellipsoids += int(desc.ellipsoids.size());
    m_layers.push_back(std::move(layer));
    return {};
}

Status
Renderer::add_ground_shadows(const Scene& scene,
                             std::map<std::string, int>& materials)
{
    bool wanted = false;
    for (const Layer& l : m_layers)
        wanted = wanted || l.cloud_shadows;
    if (!wanted || !(m_sun_dir.z > 0))
        return {};
    m_shadow_grid.emplace(m_sun_dir);
    for (size_t l = 0; l < scene.layers.size(); ++l) {
        const LayerDesc& desc = scene.layers[l];
        if (desc.kind == LayerDesc::Kind::Plane && desc.altitude > 0)
            m_shadow_planes.push_back(int(l));
        if (desc.kind != LayerDesc::Kind::Ellipsoids)
            continue;
        for (const EllipsoidDesc& ed : desc.ellipsoids) {
            std::optional<LimbFunction> limb
                = LimbFunction::orthographic(ed.ellipsoid, -m_sun_dir);
            if (!limb)
                continue;
            Caster c { ed.ellipsoid, *limb, m_layers[l].material };
            if (Status s = ellipsoid_look(ed, materials, c.material, c.rotated,
                                          c.tex_rot);
                !s.ok())
                return s;
            m_shadow_grid->add(ed.ellipsoid);
            m_casters.push_back(std::move(c));
        }
    }
    m_shadow_grid->build();
    return {};
}

double
Renderer::ground_sun(const glm::dvec3& P, const glm::dvec3& dPdu,
                     const glm::dvec3& dPdv) const
{
    if (!m_shadow_grid)
        return 1;
    const glm::dvec3& L = m_sun_dir;
    double sun          = 1;
    thread_local std::vector<int> found;
    found.clear();
    m_shadow_grid->find(P.x, P.y, found);
    for (int k : found) {
        const Caster& c             = m_casters[size_t(k)];
        std::optional<QuadricHit> q = c.ellipsoid.intersect(P, L);
        if (!q)
            continue;
        // Where the sunlight enters, the point of the chord nearest the
        // sun; the ground's differentials carried along L to its tangent
        // plane (model.md §11.11 with L for the ray).
        glm::dvec3 X  = P + q->s_exit * L;
        glm::dvec3 N  = c.ellipsoid.normal(X);
        double NL     = glm::dot(N, L);
        NL            = NL < 0 ? std::min(NL, -1e-3) : std::max(NL, 1e-3);
        glm::dvec3 du = dPdu - (glm::dot(N, dPdu) / NL) * L;
        glm::dvec3 dv = dPdv - (glm::dot(N, dPdv) / NL) * L;
        if (c.rotated)
            turn_texture(c.tex_rot, c.ellipsoid.center(), X, du, dv);
        const Material& m = m_materials[size_t(c.material)];
        // model.md §7.1, as the sun sees the ellipsoid: the ray's origin
        // moves with the ground's differentials, its direction is L.
        const glm::dvec3 none(0.0);
        LimbSample limb = limb_sample(c.limb, P, L, dPdu, none, dPdv, none,
                                      m.ramp == AARamp::Expect);
        double s2       = 0;
        double T = m.texture->eval3d(X, footprint_from_derivatives(du, dv),
                                     m.wants_sigma2() ? &s2 : nullptr);
        sun *= m.translucency(T, s2, &limb);  // eq. 11
        if (sun == 0)
            return 0;
    }
    for (int l : m_shadow_planes) {
        // The sun ray meets the plane Z = A at P + (A / Lz)·L; between
        // parallel planes the projection along L keeps the footprint.
        const Layer& layer = m_layers[size_t(l)];
        const Material& m  = m_materials[size_t(layer.material)];
        glm::dvec3 Q       = P + (layer.altitude / L.z) * L;
        glm::dvec3 du = dPdu, dv = dPdv;
        if (layer.rotated) {
            const TextureParams& tp = m.texture->params();
            turn_texture(layer.tex_rot, tp.wind * tp.time, Q, du, dv);
        }
        double s2 = 0;
        double T  = m.texture->eval2d(Q.x, Q.y,
                                      footprint_from_derivatives(du, dv),
                                     m.wants_sigma2() ? &s2 : nullptr);
        sun *= m.translucency(T, s2, nullptr);  // eq. 9
        if (sun == 0)
            return 0;
    }
    return sun;
}

void
Renderer::bin_tiles()
{
    m_tiles_x = (width() + kTile - 1) / kTile;
    m_tiles_y = (height() + kTile - 1) / kTile;
    m_tile_objects.resize(size_t(m_tiles_x) * m_tiles_y);
    for (size_t k = 0; k < m_objects.size(); ++k) {
        const PixelRect& b = m_objects[k].rect;
        for (int ty = b.y0 / kTile; ty <= (b.y1 - 1) / kTile; ++ty)
            for (int tx = b.x0 / kTile; tx <= (b.x1 - 1) / kTile; ++tx)
                m_tile_objects[size_t(ty) * m_tiles_x + tx].push_back(int(k));
    }
}

Expected<std::unique_ptr<Renderer>>
Renderer::Create(const Scene& scene, Background background)
{
    Expected<Camera> camera = make_camera(scene.camera);
    if (!camera)
        return camera.status().prefixed("camera: ");
    std::unique_ptr<Renderer> r(new Renderer(*camera));
    r->m_sun_dir         = glm::normalize(scene.sun.direction);
    r->m_sun_rgb         = scene.sun.color * scene.sun.intensity;
    r->m_background      = std::move(background);
    r->m_haze            = scene.haze.enabled;
    r->m_haze_visibility = scene.haze.visibility;
    r->m_haze_color      = scene.haze.color;

    // One material per distinct parameter set: ellipsoids whose overrides
    // agree share one (and solve `coverage` once).
    std::map<std::string, int> materials;
    bool sees_something = false;
    for (size_t l = 0; l < scene.layers.size(); ++l)
        if (Status s = r->add_layer(scene.layers[l], int(l), materials,
                                    sees_something);
            !s.ok())
            return s;
    if (!sees_something)
        return Status::error(
            "camera: sees nothing: every plane layer is out of view and "
            "every ellipsoid is outside the frame, behind the camera or "
            "around it");
    for (Object& o : r->m_objects)
        o.surface += int(r->m_layers.size());
    if (Status s = r->add_ground_shadows(scene, materials); !s.ok())
        return s;
    r->bin_tiles();
    return r;
}

std::vector<std::string>
Renderer::channel_names() const
{
    std::vector<std::string> names = { "R", "G", "B", "A" };
    for (const Layer& l : m_layers)
        for (const char* c : { ".R", ".G", ".B", ".A" })
            names.push_back(l.name + c);
    names.push_back("Z");
    return names;
}

glm::dvec4
Renderer::background(int i, int j, const glm::dvec3& d) const
{
    const Background& b = m_background;
    switch (b.kind) {
    case BackgroundDesc::Kind::Color: return b.color;
    case BackgroundDesc::Kind::Gradient: {
        double up = std::max(0.0, d.z / glm::length(d));
        double t  = std::pow(up, b.exponent);
        return glm::dvec4(b.horizon + (b.zenith - b.horizon) * t, 1.0);
    }
    case BackgroundDesc::Kind::Image: {
        const float* p = &b.plate[(size_t(j) * b.plate_width + i) * 4];
        return { p[0], p[1], p[2], p[3] };
    }
    }
    return b.color;
}

void
Renderer::color_of(const Material& m, const glm::dvec3& N, const glm::dvec3& d,
                   double T, double alpha, double* rgba, double sun,
                   ShadowTerms terms) const
{
    const glm::dvec3& L = m_sun_dir;
    glm::dvec3 V        = -glm::normalize(d);  // towards the eye
    // shadow_density: the light reaching the point is sun × the sun's; it
    // dims the sun's share of eq. 8 (SPEC §6.1, model.md §10.9).
    double Id    = lambert(N, L);
    double Is    = phong(N, L, V, m.shading.shininess);
    double I     = shade_shadowed(m.shading, Id, Is, T, sun, terms);  // eq. 8
    glm::dvec3 c = I * m.shading.color * m_sun_rgb;
    for (int k = 0; k < 3; ++k)
        rgba[k] = c[k] * alpha;  // premultiplied (model.md §9)
    rgba[3] = alpha;
}

Ray
Renderer::sample_ray(double px, double py, double scale) const
{
    Ray ray = m_camera.generate_ray(px, py);
    // Differentials per sample step: 1/N of a pixel with N×N samples.
    ray.dodu *= scale;
    ray.dodv *= scale;
    ray.dddu *= scale;
    ray.dddv *= scale;
    return ray;
}

void
Renderer::find_hits(const Ray& ray, int i, int j, bool cull, int tile,
                    std::vector<Hit>& hits) const
{
    // The planes (eq. 1: Z = A) and the entry points of the ellipsoids
    // whose screen bounds hold this pixel.
    const size_t first = hits.size();
    const int nl       = int(m_layers.size());
    for (int l = 0; l < nl; ++l) {
        if (!(m_layers[l].plane || m_layers[l].ground))
            continue;
        if (m_layers[l].ground && !(ray.o.z > 0 && ray.d.z < 0))
            continue;  // the ground is seen from above only
        if (std::optional<double> s = sky_plane_distance(ray,
                                                         m_layers[l].altitude))
            hits.push_back({ *s, l, l, -1 });
    }
    auto test = [&](int k) {
        const Object& o = m_objects[k];
        if (std::optional<QuadricHit> q = o.ellipsoid.intersect(ray.o, ray.d))
            hits.push_back({ q->s_entry, nl + k, o.layer, k });
    };
    if (cull) {
        for (int k : m_tile_objects[tile]) {
            const PixelRect& b = m_objects[k].rect;
            if (i >= b.x0 && i < b.x1 && j >= b.y0 && j < b.y1)
                test(k);
        }
    } else {
        for (size_t k = 0; k < m_objects.size(); ++k)
            test(int(k));
    }
    std::sort(hits.begin() + first, hits.end(), [](const Hit& a, const Hit& b) {
        return a.s < b.s || (a.s == b.s && a.order < b.order);
    });
}

double
Renderer::sun_at_depth(const Object& o,
                       const std::vector<const Ellipsoid*>& occluders,
                       const Ray& ray, const glm::dvec3& P) const
{
    // model.md §10.9: the eye's chord through the ellipsoid bounds the
    // depths the surface point stands for.
    double len   = glm::length(ray.d);
    double chord = 0;
    if (std::optional<QuadricHit> q = o.ellipsoid.intersect(ray.o, ray.d))
        chord = (q->s_exit - q->s_entry) * len;
    return sun_transmittance(occluders.data(), occluders.size(), o.ellipsoid, P,
                             m_sun_dir, ray.d / len, chord, o.shadow_density,
                             kShadowDepths);
}

void
Renderer::prepare_hit(const Ray& ray, const Hit& h, bool for_shader,
                      Surface& s) const
{
    glm::dvec3 P = ray.o + h.s * ray.d;
    glm::dvec3 dPdu, dPdv;
    if (h.object < 0) {
        const Layer& layer       = m_layers[h.layer];
        s.material               = layer.material;
        s.three_d                = false;
        const PlaneSurface plane = sky_plane_surface(ray, h.s);
        P                        = plane.P;
        s.N                      = plane.N;
        dPdu                     = plane.dPdu;
        dPdv                     = plane.dPdv;
        // The ground's cloud shadows, from the point before its own
        // texture rotation (model.md §10.11).
        s.sun = layer.cloud_shadows ? ground_sun(P, dPdu, dPdv) : 1.0;
        if (layer.rotated) {
            // About the texture's drift, wind·time: the turned texture
            // drifts with the wind as the unturned one does.
            const TextureParams& tp = m_materials[s.material].texture->params();
            turn_texture(layer.tex_rot, tp.wind * tp.time, P, dPdu, dPdv);
        }
    } else {
        const Object& o = m_objects[h.object];
        s.material      = o.material;
        s.three_d       = true;
        s.N             = o.ellipsoid.normal(P);
        hit_differentials(ray, h.s, s.N, dPdu, dPdv);
        // shadow_density: exp(-density × the sun ray's length inside the
        // cluster), from the surface point before any texture rotation.
        s.sun          = 1;
        s.shadow_terms = o.shadow_terms;
        if (o.shadow_density > 0) {
            thread_local std::vector<const Ellipsoid*> occ;
            occ.clear();
            for (int k = o.shadow_begin; k < o.shadow_end; ++k)
                occ.push_back(
                    &m_occluders[size_t(m_occluder_lists[size_t(k)])]);
            s.sun = o.shadow_at_depth
                        ? sun_at_depth(o, occ, ray, P)
                        : std::exp(-o.shadow_density
                                   * sun_path_length(occ.data(), occ.size(), P,
                                                     m_sun_dir));
        }
        if (o.rotated)
            turn_texture(o.tex_rot, o.ellipsoid.center(), P, dPdu, dPdv);
        // model.md §7.1; g's change per pixel step for aa_ramp = expect
        // (§5.5) or a SurfaceShader.
        s.limb = limb_sample(
            o.limb, ray.o, ray.d, ray.dodu, ray.dddu, ray.dodv, ray.dddv,
            for_shader || m_materials[s.material].ramp == AARamp::Expect);
    }
    s.Pt   = P;
    s.dPdu = dPdu;
    s.dPdv = dPdv;
    s.fp   = footprint_from_derivatives(dPdu, dPdv);
}

double
Renderer::translucency(const Hit& h, const Surface& s, double T,
                       double s2) const
{
    return m_materials[s.material].translucency(T, s2,
                                                h.object < 0 ? nullptr
                                                             : &s.limb);
}

void
Renderer::finish_hit(const Ray& ray, const Hit& h, const Surface& s, double T,
                     double TR, double* rgba) const
{
    // The ground is opaque (Gardner 1984's textured plane).
    const bool ground = h.object < 0 && m_layers[h.layer].ground;
    double alpha      = ground ? 1.0 : 1 - TR;
    color_of(m_materials[s.material], s.N, ray.d, T, alpha, rgba, s.sun,
             s.shadow_terms);  // eq. 8
    if (m_haze)
        apply_haze(h.s * glm::length(ray.d), m_haze_visibility, m_haze_color,
                   rgba);
}


}  // namespace gardner::scene
