// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "render.h"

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

namespace gardner::composite {

namespace {

    constexpr int kTile = 16;  ///< bin size in pixels

    /// tan(vfov/2)·aspect and tan(vfov/2) (pinhole), or half the view's width
    /// and height (orthographic), from the camera's own ray differentials.
    void half_extents(const Camera& camera, double& half_w, double& half_h)
    {
        Ray r  = camera.generate_ray(0, 0);
        bool o = camera.is_orthographic();
        half_w = glm::length(o ? r.dodu : r.dddu) * camera.width() / 2;
        half_h = glm::length(o ? r.dodv : r.dddv) * camera.height() / 2;
    }

    /// [lo, hi] in image-plane units to a pixel range along an axis of `n`
    /// pixels, one pixel of margin either side.
    void to_pixels(double lo, double hi, int n, int& p0, int& p1)
    {
        lo = std::max(lo, -1.0);
        hi = std::min(hi, double(n) + 1);
        if (!(lo <= hi)) {
            p0 = p1 = 0;
            return;
        }
        p0 = std::max(0, int(std::floor(lo)) - 1);
        p1 = std::min(n, int(std::floor(hi)) + 2);
    }

}  // namespace

PixelRect
screen_bounds(const Ellipsoid& e, const Camera& camera)
{
    const int W = camera.width(), H = camera.height();
    PixelRect all { 0, W, 0, H };
    double half_w, half_h;
    half_extents(camera, half_w, half_h);
    // The ellipsoid is {p : (p-c)ᵀ S⁻¹ (p-c) <= 1}, S = -Q(c)·A⁻¹; its
    // support along a unit direction n is sqrt(nᵀ S n).
    const Quadric& Q = e.quadric();
    glm::dvec3 c     = e.center();
    glm::dmat3 S     = -Q.eval(c) * glm::inverse(Q.A());
    glm::dvec3 F = camera.forward(), R = camera.right(), U = camera.up();
    glm::dvec3 oc = c - camera.position();
    double cF = glm::dot(F, oc), cR = glm::dot(R, oc), cU = glm::dot(U, oc);
    double SFF = glm::dot(F, S * F), SRR = glm::dot(R, S * R),
           SUU = glm::dot(U, S * U);
    double aR0, aR1, aU0, aU1;  // image-plane extents along right and up
    if (camera.is_orthographic()) {
        aR0 = cR - std::sqrt(SRR);
        aR1 = cR + std::sqrt(SRR);
        aU0 = cU - std::sqrt(SUU);
        aU1 = cU + std::sqrt(SUU);
    } else {
        double reach = std::sqrt(SFF);
        if (cF + reach <= 0)
            return {};  // wholly behind the eye's plane: no ray meets it
        if (cF - reach <= 1e-9 * reach)
            return all;  // reaches behind the eye: no bounded silhouette
        // The plane through the eye containing the image column a = a0 has
        // normal n = R - a0·F; it touches the ellipsoid when
        // (n·(c-O))² = nᵀSn, a quadratic in a0 whose roots bound the
        // silhouette (likewise for rows with U).
        auto roots = [&](double cX, const glm::dvec3& X, double SXX, double& lo,
                         double& hi) {
            double SXF = glm::dot(X, S * F);
            double a2 = cF * cF - SFF, b = cX * cF - SXF, c0 = cX * cX - SXX;
            double disc = std::max(0.0, b * b - a2 * c0);
            lo          = (b - std::sqrt(disc)) / a2;
            hi          = (b + std::sqrt(disc)) / a2;
        };
        roots(cR, R, SRR, aR0, aR1);
        roots(cU, U, SUU, aU0, aU1);
    }
    // a = sx·half_w with px = (sx + 1)·W/2; b = sy·half_h, py = (1 - sy)·H/2.
    PixelRect r;
    to_pixels((aR0 / half_w + 1) * W / 2, (aR1 / half_w + 1) * W / 2, W, r.x0,
              r.x1);
    to_pixels((1 - aU1 / half_h) * H / 2, (1 - aU0 / half_h) * H / 2, H, r.y0,
              r.y1);
    if (!std::isfinite(aR0 + aR1 + aU0 + aU1))
        return all;
    return r.empty() ? PixelRect {} : r;
}

double
sun_path_length(const Ellipsoid* const* ellipsoids, size_t n,
                const glm::dvec3& P, const glm::dvec3& L)
{
    // The chords [max(0, entry), exit], sorted and merged: the length of
    // their union.  A handful per cluster, so a small sort.
    thread_local std::vector<std::pair<double, double>> chords;
    chords.clear();
    for (size_t k = 0; k < n; ++k) {
        // The line's two crossings, Q(P + t·L) = α t² + 2β t + γ = 0,
        // wherever P is (Ellipsoid::intersect() wants P outside, and a
        // point of a cluster is often inside a neighbour, or on its own
        // surface).
        const Quadric& Q = ellipsoids[k]->quadric();
        glm::dvec3 AL    = Q.A() * L;
        double alpha     = glm::dot(L, AL);
        double beta      = glm::dot(P, AL) + 0.5 * glm::dot(Q.b(), L);
        double gamma     = Q.eval(P);
        double disc      = beta * beta - alpha * gamma;
        if (!(disc > 0 && alpha > 0))
            continue;
        double root = std::sqrt(disc);
        double lo   = std::max(0.0, (-beta - root) / alpha),
               hi   = (-beta + root) / alpha;
        if (hi > lo)
            chords.emplace_back(lo, hi);
    }
    std::sort(chords.begin(), chords.end());
    double length = 0, end = -HUGE_VAL;
    for (const auto& [lo, hi] : chords) {
        if (hi <= end)
            continue;
        length += hi - std::max(lo, end);
        end = hi;
    }
    return length;
}

glm::dmat3
texture_rotation_matrix(const glm::dvec3& degrees)
{
    glm::dvec3 r = glm::radians(degrees);
    glm::dmat4 I(1.0);
    return glm::dmat3(glm::rotate(I, r.z, glm::dvec3(0, 0, 1))
                      * glm::rotate(I, r.y, glm::dvec3(0, 1, 0))
                      * glm::rotate(I, r.x, glm::dvec3(1, 0, 0)));
}

void
apply_haze(double distance, double visibility, const glm::dvec3& color,
           double* rgba)
{
    double tau = std::exp(-distance / visibility);  // Koschmieder
    for (int k = 0; k < 3; ++k)
        rgba[k] = rgba[k] * tau + color[k] * rgba[3] * (1 - tau);
}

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

    /// For each ellipsoid i of one shadow group (centres c, matrices S of
    /// (p-c)ᵀS⁻¹(p-c) <= 1), the group's ellipsoids that can meet a sun ray
    /// from a point of i: their shadows on the plane across L overlap i's
    /// (discs of radius sqrt(trace S) about the projected centres, binned in
    /// a grid of cells as wide as the largest disc, so only neighbouring
    /// cells are searched), and they reach further towards the sun than i's
    /// lowest point along L.  i itself is always one.
    std::vector<std::vector<int>>
    sun_candidates(const std::vector<const Ellipsoid*>& group,
                   const glm::dvec3& L)
    {
        const size_t n = group.size();
        glm::dvec3 e1  = glm::normalize(
             glm::cross(L, std::fabs(L.z) < 0.9 ? glm::dvec3(0, 0, 1)
                                                : glm::dvec3(1, 0, 0)));
        glm::dvec3 e2 = glm::cross(L, e1);
        std::vector<double> u(n), v(n), a(n), r(n), h(n);
        double cell = 0;
        for (size_t k = 0; k < n; ++k) {
            const Quadric& Q = group[k]->quadric();
            glm::dvec3 c     = group[k]->center();
            glm::dmat3 S     = -Q.eval(c) * glm::inverse(Q.A());
            u[k]             = glm::dot(c, e1);
            v[k]             = glm::dot(c, e2);
            a[k]             = glm::dot(c, L);
            r[k] = std::sqrt(std::max(0.0, S[0][0] + S[1][1] + S[2][2]));
            h[k] = std::sqrt(std::max(0.0, glm::dot(L, S * L)));
            cell = std::max(cell, 2 * r[k]);
        }
        std::map<std::pair<int64_t, int64_t>, std::vector<int>> grid;
        auto at = [&](double x) { return int64_t(std::floor(x / cell)); };
        for (size_t k = 0; k < n; ++k)
            grid[{ at(u[k]), at(v[k]) }].push_back(int(k));
        std::vector<std::vector<int>> out(n);
        for (size_t i = 0; i < n; ++i) {
            int64_t cu = at(u[i]), cv = at(v[i]);
            for (int64_t du = -1; du <= 1; ++du)
                for (int64_t dv = -1; dv <= 1; ++dv) {
                    auto found = grid.find({ cu + du, cv + dv });
                    if (found == grid.end())
                        continue;
                    for (int j : found->second) {
                        double dx = u[j] - u[i], dy = v[j] - v[i],
                               rr = r[i] + r[j];
                        if (dx * dx + dy * dy <= rr * rr
                            && a[j] + h[j] >= a[i] - h[i])
                            out[i].push_back(j);
                    }
                }
            std::sort(out[i].begin(), out[i].end());
        }
        return out;
    }

}  // namespace

/// One surface a ray meets, before shading: where along the ray and what.
struct Renderer::Hit {
    double s;   ///< ray parameter
    int order;  ///< ties in s: planes by layer, then ellipsoids by index
    int layer;
    int object;  ///< index into m_objects, or -1 for the layer's plane
};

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

int
Renderer::add_material(const ModelParams& p, const std::string& path,
                       std::map<std::string, int>& by_key, std::string* error)
{
    std::string key = to_string(p);
    auto found      = by_key.find(key);
    if (found != by_key.end())
        return found->second;
    Material m;
    std::string why;
    m.texture = GardnerTexture::Create(p.texture, &why);
    if (!m.texture) {
        *error = path + ": " + why;
        return -1;
    }
    m.shading = p.shading;
    m.T1      = resolve_t1(p.texture, p.translucency);
    m.T2      = p.translucency.t2;
    m.D       = p.translucency.d;
    m.widen   = p.translucency.aa_widen;
    m_materials.push_back(std::move(m));
    return by_key[key] = int(m_materials.size()) - 1;
}

bool
Renderer::sees_plane(double altitude) const
{
    // Some ray meets the plane ahead iff (A - o.z)·d.z > 0 at a corner
    // pixel: both factors are linear over the image.
    const int W = width(), H = height();
    for (double py : { 0.5, H - 0.5 })
        for (double px : { 0.5, W - 0.5 }) {
            Ray ray = m_camera.generate_ray(px, py);
            if ((altitude - ray.o.z) * ray.d.z > 0)
                return true;
        }
    return false;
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
            Object& o        = m_objects[size_t(object_of[e])];
            o.shadow_density = desc.shadow_density;
            o.shadow_begin   = int(m_occluder_lists.size());
            for (int j : cand[e - g0])
                m_occluder_lists.push_back(base + j);
            o.shadow_end = int(m_occluder_lists.size());
        }
        g0 = g1;
    }
}

bool
Renderer::add_layer(const LayerDesc& desc, int index,
                    std::map<std::string, int>& materials, bool& sees_something,
                    std::string* error)
{
    Layer layer;
    layer.name     = desc.name;
    layer.plane    = desc.kind == LayerDesc::Kind::Plane;
    layer.ground   = desc.kind == LayerDesc::Kind::Ground;
    layer.altitude = layer.ground ? 0.0 : desc.altitude;
    layer.material = add_material(desc.params, desc.path, materials, error);
    if (layer.material < 0)
        return false;
    if (desc.texture_rotation != glm::dvec3(0.0)) {
        layer.rotated = true;
        layer.tex_rot = texture_rotation_matrix(desc.texture_rotation);
    }
    if ((layer.plane || layer.ground) && sees_plane(layer.altitude))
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
        if (ed.has_overrides) {
            o.material = add_material(ed.params, ed.path, materials, error);
            if (o.material < 0)
                return false;
        }
        if (ed.texture_rotation != glm::dvec3(0.0)) {
            o.rotated = true;
            o.tex_rot = texture_rotation_matrix(ed.texture_rotation);
        }
        object_of[e] = int(m_objects.size());
        m_objects.push_back(std::move(o));
        sees_something = true;
    }
    if (desc.shadow_density > 0 && m_objects.size() > first_object)
        add_shadow_groups(desc, object_of);
    m_layers.push_back(std::move(layer));
    return true;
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

std::unique_ptr<Renderer>
Renderer::Create(const Scene& scene, Background background, std::string* error)
{
    std::string why;
    auto fail = [error, &why](const std::string& prefix) {
        if (error)
            *error = prefix + why;
        return nullptr;
    };
    std::optional<Camera> camera = make_camera(scene.camera, &why);
    if (!camera)
        return fail("camera: ");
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
        if (!r->add_layer(scene.layers[l], int(l), materials, sees_something,
                          &why))
            return fail("");
    if (!sees_something) {
        why = "camera: sees nothing: every plane layer is out of view and "
              "every ellipsoid is outside the frame, behind the camera or "
              "around it";
        return fail("");
    }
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
                   double T, double alpha, double* rgba, double sun) const
{
    const glm::dvec3& L = m_sun_dir;
    glm::dvec3 V        = -glm::normalize(d);  // towards the eye
    // shadow_density: the light reaching the point is sun × the sun's; the
    // ambient and texture terms stay (docs/look.md).
    double Id    = lambert(N, L) * sun;
    double Is    = phong(N, L, V, m.shading.shininess) * sun;
    double I     = shade(m.shading, Id, Is, T);  // eq. 8, It = T
    glm::dvec3 c = I * m.shading.color * m_sun_rgb;
    for (int k = 0; k < 3; ++k)
        rgba[k] = c[k] * alpha;  // premultiplied (model.md §9)
    rgba[3] = alpha;
}

/// A hit between the two halves of its shading: what its texture is
/// evaluated at, and what finishing it needs besides T.
struct Renderer::Surface {
    glm::dvec3 N { 0.0 };   ///< the surface normal at the hit
    glm::dvec3 Pt { 0.0 };  ///< the texture's point (planes: Pt.x, Pt.y)
    Footprint fp;
    double sun   = 1;  ///< shadow_density's transmittance of the sunlight
    int material = 0;
    bool three_d = false;  ///< eval3d (ellipsoids) or eval2d (planes)
};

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
        if (!(m_layers[l].plane || m_layers[l].ground) || ray.d.z == 0)
            continue;
        if (m_layers[l].ground && !(ray.o.z > 0 && ray.d.z < 0))
            continue;  // the ground is seen from above only
        double s = (m_layers[l].altitude - ray.o.z) / ray.d.z;
        if (s > 0 && std::isfinite(s))
            hits.push_back({ s, l, l, -1 });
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

void
Renderer::prepare_hit(const Ray& ray, const Hit& h, Surface& s) const
{
    glm::dvec3 P = ray.o + h.s * ray.d;
    glm::dvec3 dPdu, dPdv;
    if (h.object < 0) {
        const Layer& layer = m_layers[h.layer];
        s.material         = layer.material;
        s.three_d          = false;
        // model.md §6: seen from below N = (0,0,-1); from above, (0,0,1).
        s.N = glm::dvec3(0.0, 0.0, ray.d.z > 0 ? -1.0 : 1.0);
        hit_differentials(ray, h.s, s.N, dPdu, dPdv);
        if (layer.rotated) {
            // About the texture's drift, wind·time: the turned texture
            // drifts with the wind as the unturned one does.
            const TextureParams& tp = m_materials[s.material].texture->params();
            turn_texture(layer.tex_rot, tp.wind * tp.time, P, dPdu, dPdv);
        }
        s.sun = 1;
    } else {
        const Object& o = m_objects[h.object];
        s.material      = o.material;
        s.three_d       = true;
        s.N             = o.ellipsoid.normal(P);
        hit_differentials(ray, h.s, s.N, dPdu, dPdv);
        // shadow_density: exp(-density × the sun ray's length inside the
        // cluster), from the surface point before any texture rotation.
        s.sun = 1;
        if (o.shadow_density > 0) {
            thread_local std::vector<const Ellipsoid*> occ;
            occ.clear();
            for (int k = o.shadow_begin; k < o.shadow_end; ++k)
                occ.push_back(
                    &m_occluders[size_t(m_occluder_lists[size_t(k)])]);
            s.sun = std::exp(
                -o.shadow_density
                * sun_path_length(occ.data(), occ.size(), P, m_sun_dir));
        }
        if (o.rotated)
            turn_texture(o.tex_rot, o.ellipsoid.center(), P, dPdu, dPdv);
    }
    s.Pt = P;
    s.fp = footprint_from_derivatives(dPdu, dPdv);
}

void
Renderer::finish_hit(const Ray& ray, const Hit& h, const Surface& s, double T,
                     double s2, double* rgba) const
{
    const Material& m = m_materials[s.material];
    Ramp ramp         = widen_ramp({ m.T1, m.T2, m.D }, m.widen, s2);
    double alpha;
    if (h.object < 0) {
        // eq. 9; the ground is opaque (Gardner 1984's textured plane).
        alpha = m_layers[h.layer].ground
                    ? 1.0
                    : 1 - translucency_plane(T, ramp.T1, ramp.D);
    } else {
        double g = m_objects[h.object].limb.g(ray.o, ray.d);  // model.md §7.1
        alpha    = 1 - translucency_ellipsoid(T, g, ramp.T1, ramp.T2, ramp.D);
    }
    color_of(m, s.N, ray.d, T, alpha, rgba, s.sun);  // eq. 8
    if (m_haze)
        apply_haze(h.s * glm::length(ray.d), m_haze_visibility, m_haze_color,
                   rgba);
}

namespace {

    /// Whether a hit of the layer whose composite so far is L, behind the
    /// composite C, adds nothing: both are opaque and Z is already set.
    inline bool hidden(const double* C, const double* L, double dist)
    {
        return C[3] == 1 && L[3] == 1 && dist != HUGE_VAL;
    }

    /// *over* (model.md §9): the premultiplied colour `c` of the next hit
    /// behind the composite C and its layer's L; Z, the distance `s_dist` of
    /// the nearest hit whose opacity passes 0.5, into `dist`.
    inline void composite_over(const double* c, double s_dist, double* C,
                               double* L, double& dist)
    {
        double w = 1 - C[3], wl = 1 - L[3];
        for (int k = 0; k < 4; ++k) {
            C[k] += w * c[k];
            L[k] += wl * c[k];
        }
        if (c[3] > 0.5 && dist == HUGE_VAL)
            dist = s_dist;
    }

}  // namespace

void
Renderer::shade_sample(double px, double py, double scale, bool cull, int tile,
                       std::vector<Hit>& hits, double* acc, float& z) const
{
    Ray ray     = sample_ray(px, py, scale);
    const int i = int(px), j = int(py);
    hits.clear();
    find_hits(ray, i, j, cull, tile, hits);

    // *over*, nearest first (model.md §9), into the composite (acc[0..3])
    // and each layer alone (acc[4 + 4l ..]).  A hidden hit adds exactly
    // zero to both, so it is not shaded at all.
    double* C         = acc;
    double dist       = std::numeric_limits<double>::infinity();
    const double dlen = glm::length(ray.d);
    for (const Hit& h : hits) {
        double* L = acc + 4 + 4 * h.layer;
        if (hidden(C, L, dist))
            continue;
        Surface sf;
        prepare_hit(ray, h, sf);
        const Material& m = m_materials[sf.material];
        double s2 = 0;  // σ² from the same weights as T (model.md §5.5)
        double* removed = m.widen > 0 ? &s2 : nullptr;
        double T        = sf.three_d
                              ? m.texture->eval3d(sf.Pt, sf.fp, removed)
                              : m.texture->eval2d(sf.Pt.x, sf.Pt.y, sf.fp, removed);
        double c[4];
        finish_hit(ray, h, sf, T, s2, c);
        composite_over(c, h.s * dlen, C, L, dist);
    }
    glm::dvec4 bg = background(i, j, ray.d);
    double w      = 1 - C[3];
    for (int k = 0; k < 4; ++k)
        C[k] += w * bg[k];
    z = float(dist);
}

/// The packet render's buffers for one thread, kept from row to row.
struct Renderer::RowScratch {
    struct Sample {
        Ray ray;
        int begin = 0, end = 0;  ///< its hits, hits[begin, end)
        int next    = 0;         ///< the first not composited yet
        double dist = 0;         ///< Z so far
    };
    /// The hits of one pass that share a material and a dimension, laid
    /// out as the packet evaluator takes them.
    struct Queue {
        std::vector<int> sample;
        std::vector<Surface> surface;
        std::vector<double> X, Y;
        std::vector<glm::dvec3> P;
        std::vector<Footprint> fp;
        std::vector<double> T, s2;
        void clear()
        {
            sample.clear();
            surface.clear();
            X.clear();
            Y.clear();
            P.clear();
            fp.clear();
        }
    };
    std::vector<Sample> samples;
    std::vector<Hit> hits;
    std::vector<double> acc;    ///< per sample, the channels but Z
    std::vector<Queue> queues;  ///< 2 per material: planes, ellipsoids
    std::vector<double> sum;
};

void
Renderer::render_row_packets(int j, int x0, int x1, int samples, bool cull,
                             RowScratch& scr, float* out) const
{
    const int n = std::max(1, samples), nch = nchannels(), nacc = nch - 1;
    const int ns = (x1 - x0) * n * n;

    // 1. Every sample's ray and hits, pixel by pixel, samples as
    //    render_pixel() takes them.
    scr.samples.resize(size_t(ns));
    scr.hits.clear();
    scr.acc.assign(size_t(ns) * nacc, 0.0);
    for (int i = x0, si = 0; i < x1; ++i) {
        const int tile = (j / kTile) * m_tiles_x + i / kTile;
        for (int sy = 0; sy < n; ++sy)
            for (int sx = 0; sx < n; ++sx, ++si) {
                RowScratch::Sample& sm = scr.samples[size_t(si)];
                sm.ray   = sample_ray(i + (sx + 0.5) / n, j + (sy + 0.5) / n,
                                      1.0 / n);
                sm.begin = int(scr.hits.size());
                find_hits(sm.ray, i, j, cull, tile, scr.hits);
                sm.end  = int(scr.hits.size());
                sm.next = sm.begin;
                sm.dist = std::numeric_limits<double>::infinity();
            }
    }

    // 2. Pass by pass, each sample's next hit that is not hidden: its
    //    geometry, queued by material; then one packet evaluation per
    //    queue, and each hit composited.  A sample's hits are composited in
    //    order, as shade_sample() does, so only T can differ (within
    //    kPacketTolerance).
    scr.queues.resize(2 * m_materials.size());
    for (;;) {
        for (RowScratch::Queue& q : scr.queues)
            q.clear();
        bool queued = false;
        for (int si = 0; si < ns; ++si) {
            RowScratch::Sample& sm = scr.samples[size_t(si)];
            const double* C        = &scr.acc[size_t(si) * nacc];
            while (sm.next < sm.end
                   && hidden(C, C + 4 + 4 * scr.hits[size_t(sm.next)].layer,
                             sm.dist))
                ++sm.next;
            if (sm.next == sm.end)
                continue;
            Surface sf;
            prepare_hit(sm.ray, scr.hits[size_t(sm.next)], sf);
            RowScratch::Queue& q
                = scr.queues[2 * size_t(sf.material) + sf.three_d];
            q.sample.push_back(si);
            q.surface.push_back(sf);
            if (sf.three_d) {
                q.P.push_back(sf.Pt);
            } else {
                q.X.push_back(sf.Pt.x);
                q.Y.push_back(sf.Pt.y);
            }
            q.fp.push_back(sf.fp);
            queued = true;
        }
        if (!queued)
            break;
        for (size_t k = 0; k < scr.queues.size(); ++k) {
            RowScratch::Queue& q = scr.queues[k];
            const int count      = int(q.sample.size());
            if (count == 0)
                continue;
            const Material& m = m_materials[k / 2];
            q.T.resize(size_t(count));
            q.s2.assign(size_t(count), 0.0);
            double* removed = m.widen > 0 ? q.s2.data() : nullptr;
            if (k % 2)
                m.texture->eval3d_packet(q.P.data(), q.fp.data(), count,
                                         q.T.data(), removed);
            else
                m.texture->eval2d_packet(q.X.data(), q.Y.data(), q.fp.data(),
                                         count, q.T.data(), removed);
            for (int e = 0; e < count; ++e) {
                RowScratch::Sample& sm = scr.samples[size_t(q.sample[e])];
                const Hit& h           = scr.hits[size_t(sm.next)];
                double* C              = &scr.acc[size_t(q.sample[e]) * nacc];
                double c[4];
                finish_hit(sm.ray, h, q.surface[e], q.T[e], q.s2[e], c);
                composite_over(c, h.s * glm::length(sm.ray.d), C,
                               C + 4 + 4 * h.layer, sm.dist);
                ++sm.next;
            }
        }
    }

    // 3. The background under each sample, and each pixel the mean of its
    //    samples, summed in render_pixel()'s order.
    const double inv = 1.0 / (double(n) * n);
    scr.sum.resize(size_t(nacc));
    for (int i = x0, si = 0; i < x1; ++i) {
        float* o   = out + size_t(i - x0) * nch;
        float zmin = std::numeric_limits<float>::infinity();
        std::fill(scr.sum.begin(), scr.sum.end(), 0.0);
        for (int s = 0; s < n * n; ++s, ++si) {
            const RowScratch::Sample& sm = scr.samples[size_t(si)];
            double* C                    = &scr.acc[size_t(si) * nacc];
            glm::dvec4 bg                = background(i, j, sm.ray.d);
            double w                     = 1 - C[3];
            for (int k = 0; k < 4; ++k)
                C[k] += w * bg[k];
            for (int c = 0; c < nacc; ++c)
                scr.sum[c] += C[c];
            zmin = std::min(zmin, float(sm.dist));
        }
        for (int c = 0; c < nacc; ++c)
            o[c] = float(n > 1 ? scr.sum[c] * inv : scr.sum[c]);
        o[nch - 1] = zmin;
    }
}

void
Renderer::render_pixel(int i, int j, int samples, bool cull, float* out) const
{
    const int nch = nchannels();
    thread_local std::vector<Hit> hits;
    thread_local std::vector<double> acc, sum;
    const int tile = (j / kTile) * m_tiles_x + i / kTile;
    const int n    = std::max(1, samples);
    float zmin     = std::numeric_limits<float>::infinity();
    sum.assign(size_t(nch - 1), 0.0);
    for (int sy = 0; sy < n; ++sy)
        for (int sx = 0; sx < n; ++sx) {
            float z;
            acc.assign(size_t(nch - 1), 0.0);
            shade_sample(i + (sx + 0.5) / n, j + (sy + 0.5) / n, 1.0 / n, cull,
                         tile, hits, acc.data(), z);
            for (int c = 0; c < nch - 1; ++c)
                sum[c] += acc[c];
            zmin = std::min(zmin, z);
        }
    const double inv = 1.0 / (double(n) * n);
    for (int c = 0; c < nch - 1; ++c)
        out[c] = float(n > 1 ? sum[c] * inv : sum[c]);
    out[nch - 1] = zmin;  // Z: the nearest of the samples'
}

PixelRect
Renderer::region_of(const RenderOptions& options) const
{
    if (options.region.empty())
        return { 0, width(), 0, height() };
    return options.region;
}

void
Renderer::render(const RenderOptions& options, const RowSink& sink) const
{
    using clock       = std::chrono::steady_clock;
    const PixelRect R = region_of(options);
    const int W = R.x1 - R.x0, H = R.y1 - R.y0, nch = nchannels();
    std::atomic<int> rows_done { 0 };
    // Progress from whichever thread finishes a row, one at a time, at
    // most ten times a second but also as each tenth of the rows is done
    // (progress lines report every tenth); a thread that finds it busy
    // moves on.
    std::mutex progress_mutex;
    clock::time_point last_report = clock::now();
    int last_tenth                = 0;

    auto report = [&]() {
        std::unique_lock<std::mutex> lock(progress_mutex, std::try_to_lock);
        if (!lock.owns_lock())
            return;
        const int done        = rows_done.load();
        const int tenth       = int(int64_t(done) * 10 / H);
        clock::time_point now = clock::now();
        if (now - last_report < std::chrono::milliseconds(100)
            && tenth == last_tenth)
            return;
        last_report = now, last_tenth = tenth;
        options.progress(done, H);
    };
    // One row per task, in a buffer that stays in cache.  A pixel depends
    // only on its column and row, so the split changes no bit.
    OIIO::parallel_for(
        0, H,
        [&](int k) {
            thread_local std::vector<float> row;
            thread_local RowScratch scratch;
            row.resize(size_t(W) * nch);
            if (options.packets)
                render_row_packets(R.y0 + k, R.x0, R.x1, options.samples,
                                   options.cull, scratch, row.data());
            else
                for (int i = 0; i < W; ++i)
                    render_pixel(R.x0 + i, R.y0 + k, options.samples,
                                 options.cull, row.data() + size_t(i) * nch);
            sink(R.y0 + k, row.data());
            rows_done.fetch_add(1);
            if (options.progress)
                report();
        },
        OIIO::paropt(options.threads, OIIO::paropt::SplitDir::Y, 1));
    if (options.progress)
        options.progress(H, H);
}

void
Renderer::render(const RenderOptions& options, PixelBuffer& pixels) const
{
    const PixelRect R       = region_of(options);
    const size_t row_floats = size_t(R.x1 - R.x0) * nchannels();
    pixels.allocate(row_floats * (R.y1 - R.y0));
    render(options, [&](int j, const float* row) {
        std::copy(row, row + row_floats,
                  pixels.data() + (j - R.y0) * row_floats);
    });
}

}  // namespace gardner::composite
