// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "gardner/scene/cloud_layers.h"

#include "gardner/cluster.h"

#include <atomic>
#include <cmath>
#include <optional>

namespace gardner::scene {

namespace {

    std::atomic<size_t> generated_ellipsoids { 0 };

    /// A number > 0 or two of them, [x, y]: a cluster's footprint.
    glm::dvec2 read_footprint(const Json& v, const std::string& path)
    {
        const std::string expected
            = scene_key("cluster", "footprint").expected_text();
        glm::dvec2 f(0.0);
        if (v.is_number()) {
            f = glm::dvec2(v.get<double>());
        } else if (v.is_array() && v.size() == 2 && v[0].is_number()
                   && v[1].is_number()) {
            f = { v[0].get<double>(), v[1].get<double>() };
        }
        if (!(f.x > 0 && f.y > 0 && std::isfinite(f.x) && std::isfinite(f.y)))
            throw SceneError(path,
                             "expected " + expected + ", got " + describe(v));
        return f;
    }

    /// The ellipsoids of one generated cluster, with the layer's keys.
    void add_cluster(const ClusterShape& shape, const LayerDesc& layer,
                     const std::string& path, std::vector<EllipsoidDesc>& out)
    {
        // Each cluster a shadow group of its own (scene.h EllipsoidDesc::group).
        const int group = out.empty() ? 0 : out.back().group + 1;
        for (const ClusterEllipsoid& c : build_cluster(shape)) {
            EllipsoidDesc e;
            e.params           = layer.params;
            e.group            = group;
            e.texture_rotation = layer.random_texture_rotation
                                     ? c.texture_rotation
                                     : layer.texture_rotation;
            e.path             = child_path(path, "ellipsoids") + "["
                     + std::to_string(out.size()) + "] (generated)";
            Expected<Ellipsoid> q
                = Ellipsoid::from_center_radii(c.center, c.radii, c.rotation);
            if (!q)
                throw SceneError(path,
                                 "a generated ellipsoid is not one ("
                                     + q.status().message()
                                     + "): the cluster is too small or "
                                       "too far out for double precision");
            e.ellipsoid = *q;
            drift_with_wind(path, e);
            out.push_back(std::move(e));
            ++generated_ellipsoids;
        }
    }

    /// `shape_seed` of `section` (cluster, field), else the texture's `seed`:
    /// the layout's seed, any unsigned 64-bit integer.
    uint64_t read_shape_seed(ObjectReader& obj, const char* section,
                             const LayerDesc& layer)
    {
        const Json* v = obj.get("shape_seed");
        if (!v)
            return layer.params.texture.seed;
        if (v->is_number_unsigned())
            return v->get<uint64_t>();
        const KeyDesc& key = scene_key(section, "shape_seed");
        throw SceneError(obj.path_of("shape_seed"),
                         refusal_text(describe(*v),
                                      refusal(v->is_number_integer()
                                                  ? "is out of range"
                                                  : "is not an integer",
                                              key.expected_text())));
    }

}  // namespace

size_t
generated_ellipsoid_count()
{
    return generated_ellipsoids;
}

void
drift_with_wind(const std::string& path, EllipsoidDesc& e)
{
    const TextureParams& tp = e.params.texture;
    glm::dvec3 shift        = tp.wind * tp.time;
    if (shift == glm::dvec3(0.0))
        return;
    Expected<Ellipsoid> moved = e.ellipsoid.translated(shift);
    if (!moved)
        throw SceneError(path, "drifted by wind x time, it is no longer an "
                               "ellipsoid ("
                                   + moved.status().message() + ")");
    e.ellipsoid = *moved;
}

void
read_cluster(ObjectReader& obj, const CloudPreset* preset, LayerDesc& layer)
{
    ClusterShape shape;
    if (preset && preset->form == CloudForm::Heaped) {
        shape.footprint = glm::dvec2(preset->footprint);
        shape.height    = preset->height;
        shape.count     = preset->count;
        shape.anvil     = preset->anvil;
    }
    const Json& p     = obj.require("position");
    std::string ppath = obj.path_of("position");
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()
        || !std::isfinite(p[0].get<double>())
        || !std::isfinite(p[1].get<double>()))
        throw SceneError(ppath,
                         "expected "
                             + scene_key("cluster", "position").expected_text()
                             + ", got " + describe(p));
    if (const Json* v = obj.get("altitude"))
        layer.altitude = read_number(*v, obj.path_of("altitude"));
    else if (preset && preset->form == CloudForm::Heaped)
        layer.altitude = preset->altitude;
    else
        throw SceneError(obj.path(), "missing key 'altitude' (the cloud "
                                     "base; a heaped preset gives one)");
    shape.base = { p[0].get<double>(), p[1].get<double>(), layer.altitude };
    if (const Json* v = obj.get("footprint"))
        shape.footprint = read_footprint(*v, obj.path_of("footprint"));
    if (const Json* v = obj.get("height"))
        shape.height = read_key_number(*v, obj.path_of("height"),
                                       scene_key("cluster", "height"));
    if (const Json* v = obj.get("count"))
        shape.count = int(read_key_integer(*v, obj.path_of("count"),
                                           scene_key("cluster", "count")));
    if (const Json* v = obj.get("heading"))
        shape.heading = read_key_number(*v, obj.path_of("heading"),
                                        scene_key("cluster", "heading"));
    if (const Json* v = obj.get("anvil"))
        shape.anvil = read_bool(*v, obj.path_of("anvil"));
    shape.seed = read_shape_seed(obj, "cluster", layer);
    if (Status s = validate(shape); !s.ok())
        throw SceneError(layer.path, s.message());
    layer.estimated_ellipsoids = shape.count;  // exact: build_cluster()'s
    layer.cluster              = shape;
}

void
read_field(ObjectReader& obj, const CloudPreset* preset, LayerDesc& layer)
{
    FieldShape field;
    bool heaped = preset && preset->form == CloudForm::Heaped;
    if (heaped) {
        field.base   = preset->altitude;
        field.aspect = preset->height / preset->footprint;
        field.anvil  = preset->anvil;
    }
    const Json& r     = obj.require("region");
    std::string rpath = obj.path_of("region");
    bool ok           = r.is_array() && r.size() == 4;
    for (size_t k = 0; ok && k < 4; ++k)
        ok = r[k].is_number() && std::isfinite(r[k].get<double>())
             && std::fabs(r[k].get<double>()) <= kMaxFieldCoordinate;
    if (ok)
        ok = r[0].get<double>() < r[2].get<double>()
             && r[1].get<double>() < r[3].get<double>();
    if (!ok)
        throw SceneError(rpath,
                         "expected "
                             + scene_key("field", "region").expected_text()
                             + ", got " + describe(r));
    field.min = { r[0].get<double>(), r[1].get<double>() };
    field.max = { r[2].get<double>(), r[3].get<double>() };
    if (const Json* v = obj.get("altitude"))
        field.base = read_number(*v, obj.path_of("altitude"));
    else if (!heaped)
        throw SceneError(obj.path(), "missing key 'altitude' (the cloud "
                                     "base; a heaped preset gives one)");
    layer.altitude = field.base;
    field.cover    = read_key_number(obj.require("cover"), obj.path_of("cover"),
                                     scene_key("field", "cover"));
    if (const Json* v = obj.get("sizes")) {
        std::string p = obj.path_of("sizes");
        if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number()
            || !(*v)[1].is_number())
            throw SceneError(p,
                             "expected "
                                 + scene_key("field", "sizes").expected_text()
                                 + ", got " + describe(*v));
        field.size_min = (*v)[0].get<double>();
        field.size_max = (*v)[1].get<double>();
    }
    if (const Json* v = obj.get("size_exponent"))
        field.size_exponent
            = read_key_number(*v, obj.path_of("size_exponent"),
                              scene_key("field", "size_exponent"));
    if (const Json* v = obj.get("aspect"))
        field.aspect = read_key_number(*v, obj.path_of("aspect"),
                                       scene_key("field", "aspect"));
    if (const Json* v = obj.get("density"))
        field.density = read_key_number(*v, obj.path_of("density"),
                                        scene_key("field", "density"));
    if (const Json* v = obj.get("anvil"))
        field.anvil = read_bool(*v, obj.path_of("anvil"));
    field.seed = read_shape_seed(obj, "field", layer);
    if (Status s = validate(field); !s.ok())
        throw SceneError(layer.path, s.message());
    // A typo in the sizes ([4, 1200] for [400, 1200]) must not spend half
    // a minute placing clusters: refused from the keys alone.
    layer.estimated_ellipsoids = estimate_field_ellipsoids(field);
    if (layer.estimated_ellipsoids > kMaxLayerEllipsoids)
        throw SceneError(layer.path,
                         "the field would hold about "
                             + std::to_string(
                                 int64_t(layer.estimated_ellipsoids + 0.5))
                             + " ellipsoids (estimated from its region, "
                               "cover, sizes and density), more than the "
                               "limit of "
                             + std::to_string(int64_t(kMaxLayerEllipsoids))
                             + " a layer may hold; shrink the region, lower "
                               "the cover or the density, or raise the "
                               "smaller of the sizes");
    layer.field = field;
}

void
generate_cloud_layer(LayerDesc& layer)
{
    if (layer.cluster)
        add_cluster(*layer.cluster, layer, layer.path, layer.ellipsoids);
    if (!layer.field)
        return;
    // A mistyped region (kilometres as metres) must not fill the memory:
    // the ellipsoids are counted before any is built.
    std::vector<ClusterShape> clusters = scatter_field(*layer.field);
    size_t total                       = 0;
    for (const ClusterShape& c : clusters)
        total += size_t(c.count);
    if (total > kMaxFieldEllipsoids)
        throw SceneError(layer.path,
                         "the field would hold " + std::to_string(total)
                             + " ellipsoids in "
                             + std::to_string(clusters.size())
                             + " clusters, more than "
                             + std::to_string(kMaxFieldEllipsoids)
                             + "; shrink the region, lower the cover or the "
                               "density, or raise the sizes");
    for (const ClusterShape& c : clusters)
        add_cluster(c, layer, layer.path, layer.ellipsoids);
    if (layer.ellipsoids.empty())
        throw SceneError(layer.path, "the field holds no cloud: the region "
                                     "is smaller than the smallest "
                                     "footprint");
}

}  // namespace gardner::scene
