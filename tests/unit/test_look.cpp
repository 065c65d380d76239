// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// docs/look.md: the sun path through a cluster (shadow_density), the
// texture rotation and the haze formula, against closed forms.

#include "gardner/scene/render.h"

#include "gardner/cluster.h"
#include "gardner/presets.h"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>

using namespace gardner;
using namespace gardner::scene;
using Catch::Matchers::WithinAbs;

namespace {

Ellipsoid
sphere(const glm::dvec3& c, double r)
{
    return *Ellipsoid::from_center_radii(c, glm::dvec3(r), glm::dvec3(0.0));
}

}  // namespace

TEST_CASE("sun_path_length: chords of two ellipsoids, merged where they "
          "overlap",
          "[look]")
{
    const glm::dvec3 L(0, 0, 1), P(0, 0, 0);
    Ellipsoid a = sphere({ 0, 0, 10 }, 3);  // chord 6 on the axis
    Ellipsoid b = sphere({ 1, 0, 20 }, 2);  // offset 1: chord 2·sqrt(3)
    const Ellipsoid* ab[] = { &a, &b };
    CHECK_THAT(sun_path_length(ab, 2, P, L),
               WithinAbs(6 + 2 * std::sqrt(3.0), 1e-12));
    // Overlapping: [7, 13] and [11, 15] along the axis: the union is 8.
    Ellipsoid c           = sphere({ 0, 0, 13 }, 2);
    const Ellipsoid* ac[] = { &a, &c };
    CHECK_THAT(sun_path_length(ac, 2, P, L), WithinAbs(8.0, 1e-12));
    // Starting inside a: only the part ahead counts (13 - 9 = 4).
    CHECK_THAT(sun_path_length(ab, 1, { 0, 0, 9 }, L), WithinAbs(4.0, 1e-12));
    // Behind the point, or beside the ray: nothing.
    CHECK(sun_path_length(ab, 2, { 0, 0, 30 }, L) == 0);
    CHECK(sun_path_length(ab, 2, { 10, 0, 0 }, L) == 0);
    // A turned flat ellipsoid, semi-axes 4, 4, 1 tilted 90 degrees about
    // x: along z its semi-axis is 4, so the axial chord is 8.
    Ellipsoid d = *Ellipsoid::from_center_radii({ 0, 0, 10 }, { 4, 4, 1 },
                                                { 90, 0, 0 });
    const Ellipsoid* dd[] = { &d };
    CHECK_THAT(sun_path_length(dd, 1, P, L), WithinAbs(8.0, 1e-9));
}

TEST_CASE("sun_transmittance: the neighbours' path averaged over the depth "
          "behind the surface, the own ellipsoid's taken at it",
          "[look]")
{
    // The eye looks up (+Z) at the bottom P of a unit sphere at the origin
    // (chord 2); the sun is along +X, where a unit sphere at x = 5 lies.
    // At depth s the point X = (0, 0, s - 1) sends its sun ray through the
    // own sphere (not counted) and then through the neighbour along a
    // chord 2·sqrt(1 - z²); P's own chord is 0 (the ray is tangent).
    const glm::dvec3 L(1, 0, 0), d(0, 0, 1), P(0, 0, -1);
    Ellipsoid own = sphere({ 0, 0, 0 }, 1), next = sphere({ 5, 0, 0 }, 1);
    const Ellipsoid* both[] = { &own, &next };
    const double sigma      = 0.7;
    const int K             = 16;
    double expected         = 0;
    for (int k = 0; k < K; ++k) {
        double u = (k + 0.5) / K;
        double s = -std::log(1 - u * (1 - std::exp(-2 * sigma))) / sigma;
        double z = s - 1;
        expected += std::exp(-sigma * 2 * std::sqrt(1 - z * z)) / K;
    }
    CHECK_THAT(sun_transmittance(both, 2, own, P, L, d, 2, sigma, K),
               WithinAbs(expected, 1e-12));
    // A chord of 0 is the SPEC's S at the surface point.
    for (glm::dvec3 Q : { glm::dvec3(0, 0, -1), glm::dvec3(-1, 0, 0),
                          glm::dvec3(0, 0.6, -0.8) })
        CHECK_THAT(sun_transmittance(both, 2, own, Q, L, d, 0, sigma, K),
                   WithinAbs(std::exp(-sigma * sun_path_length(both, 2, Q, L)),
                             1e-12));
    // Alone, the own ellipsoid's path is the surface point's.
    glm::dvec3 W(-1, 0, 0);  // the far side: the sun ray crosses the sphere
    CHECK_THAT(sun_transmittance(both, 1, own, W, L, glm::dvec3(1, 0, 0), 2,
                                 sigma, K),
               WithinAbs(std::exp(-2 * sigma), 1e-12));
}

TEST_CASE("texture_rotation_matrix: the ellipsoid's Z·Y·X convention, "
          "orthonormal, inverted by its transpose",
          "[look]")
{
    glm::dmat3 R = texture_rotation_matrix({ 0, 0, 90 });
    glm::dvec3 x = R * glm::dvec3(1, 0, 0);
    CHECK_THAT(x.x, WithinAbs(0, 1e-15));
    CHECK_THAT(x.y, WithinAbs(1, 1e-15));
    glm::dmat3 Q = texture_rotation_matrix({ 30, -40, 125 });
    glm::dmat3 I = glm::transpose(Q) * Q;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            CHECK_THAT(I[i][j], WithinAbs(i == j ? 1 : 0, 1e-15));
    // X first: (1,0,0) turned 90 about x stays, then 90 about z.
    glm::dvec3 v = texture_rotation_matrix({ 90, 0, 90 }) * glm::dvec3(0, 1, 0);
    CHECK_THAT(v.x, WithinAbs(0, 1e-15));  // y -> z by x, z stays under z
    CHECK_THAT(v.z, WithinAbs(1, 1e-15));
}

TEST_CASE("apply_haze: Koschmieder's C·τ + h·α·(1 - τ)", "[look]")
{
    double c[4] = { 0.2, 0.4, 0.6, 0.5 };
    apply_haze(1000, 2000, { 1, 0.5, 0 }, c);
    double tau = std::exp(-0.5);
    CHECK_THAT(c[0], WithinAbs(0.2 * tau + 0.5 * (1 - tau), 1e-15));
    CHECK_THAT(c[1], WithinAbs(0.4 * tau + 0.25 * (1 - tau), 1e-15));
    CHECK_THAT(c[2], WithinAbs(0.6 * tau, 1e-15));
    CHECK(c[3] == 0.5);
    double z[4] = { 0.2, 0.4, 0.6, 0.5 };
    apply_haze(0, 2000, { 1, 1, 1 }, z);
    CHECK(z[0] == 0.2);
}

TEST_CASE("build_cluster: texture rotations drawn from the seed, apart "
          "from the shape",
          "[look]")
{
    ClusterShape s;
    s.seed                          = 17;
    std::vector<ClusterEllipsoid> a = build_cluster(s), b = build_cluster(s);
    REQUIRE(a.size() == size_t(s.count));
    bool differ = false;
    for (size_t k = 0; k < a.size(); ++k) {
        CHECK(a[k].texture_rotation == b[k].texture_rotation);
        for (int i = 0; i < 3; ++i)
            CHECK((a[k].texture_rotation[i] >= 0
                   && a[k].texture_rotation[i] < 360));
        if (k > 0 && a[k].texture_rotation != a[0].texture_rotation)
            differ = true;
    }
    CHECK(differ);
    s.seed = 18;
    CHECK(build_cluster(s)[0].texture_rotation != a[0].texture_rotation);
}

namespace {

/// Every ellipsoid of each shadow group of `scene`'s ellipsoid layers: the
/// sun path from points on its surface through its sun_candidates() equals
/// the path through the whole group (the culling drops no occluder).
void
check_candidates_exact(const Scene& scene)
{
    glm::dvec3 L  = glm::normalize(scene.sun.direction);
    size_t groups = 0, points = 0;
    for (const LayerDesc& layer : scene.layers) {
        for (size_t g0 = 0; g0 < layer.ellipsoids.size();) {
            size_t g1 = g0;
            while (g1 < layer.ellipsoids.size()
                   && layer.ellipsoids[g1].group == layer.ellipsoids[g0].group)
                ++g1;
            std::vector<const Ellipsoid*> group;
            for (size_t e = g0; e < g1; ++e)
                group.push_back(&layer.ellipsoids[e].ellipsoid);
            std::vector<std::vector<int>> cand = sun_candidates(group, L);
            for (size_t i = 0; i < group.size(); ++i) {
                std::vector<const Ellipsoid*> kept;
                for (int j : cand[i])
                    kept.push_back(group[size_t(j)]);
                glm::dvec3 c    = group[i]->center();
                glm::dmat3 Sinv = glm::inverse(group[i]->shape());
                // Fibonacci directions n; c + n/sqrt(nᵀS⁻¹n) on the surface.
                const int n = 2000;
                for (int k = 0; k < n; ++k) {
                    double z = 1 - (2 * k + 1) / double(n);
                    double a = k * 2.399963229728653, s = std::sqrt(1 - z * z);
                    glm::dvec3 d(s * std::cos(a), s * std::sin(a), z);
                    glm::dvec3 P = c + d / std::sqrt(glm::dot(d, Sinv * d));
                    double all = sun_path_length(group.data(), group.size(), P,
                                                 L);
                    double culled = sun_path_length(kept.data(), kept.size(), P,
                                                    L);
                    if (culled != all)
                        FAIL_CHECK("group " << groups << " ellipsoid " << i
                                            << " point " << k << ": culled "
                                            << culled << ", all " << all);
                    ++points;
                }
            }
            ++groups;
            g0 = g1;
        }
    }
    CHECK(points > 0);
}

}  // namespace

TEST_CASE("sun_candidates keeps every occluder a sun ray from the surface "
          "meets: the default scene and a cluster lit from the side",
          "[look]")
{
    Scene scene;
    REQUIRE(parse_scene(default_scene_text(), "", scene).message().empty());
    check_candidates_exact(scene);
    Scene side;
    REQUIRE(parse_scene(
                R"({"camera": {"position": [0, 0, 1200],
                               "look_at": [0, 6000, 1900]},
                    "sun": {"azimuth": 90, "elevation": 20},
                    "layers": [{"name": "c", "preset": "cumulus",
                                "position": [0, 6000], "altitude": 1500,
                                "footprint": 2400, "height": 1400,
                                "count": 18, "shape_seed": 5,
                                "shadow_density": 0.006}]})",
                "", side)
                .message()
                .empty());
    check_candidates_exact(side);
}

TEST_CASE("GroundShadowGrid finds every ellipsoid a sun ray from the ground "
          "meets: a field of clusters under a high and a low sun",
          "[look]")
{
    Scene scene;
    REQUIRE(parse_scene(
                R"({"camera": {"position": [0, -3000, 2000], "pitch": -20},
                    "layers": [{"name": "f", "type": "field",
                                "preset": "cumulus", "seed": 4,
                                "region": [-6000, -6000, 6000, 6000],
                                "cover": 0.2}]})",
                "", scene)
                .message()
                .empty());
    const std::vector<EllipsoidDesc>& field = scene.layers[0].ellipsoids;
    REQUIRE(field.size() > 100);
    for (double elevation : { 60.0, 8.0 }) {
        double el = glm::radians(elevation), az = glm::radians(110.0);
        glm::dvec3 L(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el),
                     std::sin(el));
        GroundShadowGrid grid(L);
        for (const EllipsoidDesc& e : field)
            grid.add(e.ellipsoid);
        grid.build();
        REQUIRE(grid.size() == field.size());
        // A lattice of ground points over the field and its shadows: the
        // ellipsoids the grid finds against every one the ray meets.
        size_t met = 0, found_total = 0;
        std::vector<int> found;
        for (double X = -30000; X <= 12000; X += 97)
            for (double Y = -20000; Y <= 12000; Y += 89) {
                found.clear();
                grid.find(X, Y, found);
                REQUIRE(std::is_sorted(found.begin(), found.end()));
                found_total += found.size();
                for (size_t k = 0; k < field.size(); ++k) {
                    if (!field[k].ellipsoid.intersect({ X, Y, 0.0 }, L))
                        continue;
                    ++met;
                    INFO("elevation " << elevation << ", ground (" << X << ", "
                                      << Y << "), ellipsoid " << k);
                    REQUIRE(
                        std::binary_search(found.begin(), found.end(), int(k)));
                }
            }
        INFO("elevation " << elevation);
        CHECK(met > 1000);
        // The rectangles bound the ellipses: not many more candidates
        // than rays that hit.
        CHECK(found_total < 3 * met);
    }
}

TEST_CASE("shadow_density's defaults: clusters and fields 0.006 or their "
          "preset's, listed ellipsoids their preset's or none; stratocumulus "
          "heaped takes its heaped keys, as a plane its sheet keys",
          "[look]")
{
    // Each layer alone in a scene, seen from below; what parse_scene() read.
    auto read = [](const std::string& layer) {
        Scene scene;
        std::string text = R"({"camera": {"position": [0, 0, 10], "pitch": 30},
                  "layers": [)"
                           + layer + "]}";
        INFO(layer);
        REQUIRE(parse_scene(text, "", scene).message().empty());
        REQUIRE(scene.layers.size() == 1);
        return scene.layers[0];
    };
    const std::string cluster
        = R"({"name": "c", "type": "cluster", "position": [0, 3000],
              "altitude": 1500)";
    const std::string field
        = R"({"name": "f", "type": "field", "region": [-3000, 1000, 3000,
              7000], "cover": 0.1, "altitude": 1500)";
    const std::string listed
        = R"({"name": "e", "type": "ellipsoids", "ellipsoids": [
              {"center": [0, 3000, 1500], "radii": [300, 300, 200]}])";
    CHECK(read(cluster + "}").shadow_density == kHeapedShadowDensity);
    CHECK(read(field + "}").shadow_density == kHeapedShadowDensity);
    CHECK(read(listed + "}").shadow_density == 0);
    for (const char* name : { "cumulus", "cumulonimbus", "stratocumulus" }) {
        const CloudPreset& p = *find_cloud_preset(name);
        CAPTURE(name);
        REQUIRE(p.shadow_density > 0);
        std::string with = std::string(R"(, "preset": ")") + name + "\"}";
        CHECK(read(cluster + with).shadow_density == p.shadow_density);
        CHECK(read(field + with).shadow_density == p.shadow_density);
        CHECK(read(listed + with).shadow_density == p.shadow_density);
        CHECK(read(cluster + R"(, "shadow_density": 0)" + with).shadow_density
              == 0);
    }
    // A sheet with no density for ellipsoids: a cluster takes the default.
    CHECK(read(cluster + R"(, "preset": "stratus"})").shadow_density
          == kHeapedShadowDensity);
    // stratocumulus: its heaped keys over the sheet's where it is heaped.
    ModelParams sheet, heaped;
    const CloudPreset& sc = *find_cloud_preset("stratocumulus");
    REQUIRE(apply_cloud_preset(sc, true, sheet).message().empty());
    REQUIRE(apply_cloud_preset(sc, false, heaped).message().empty());
    CHECK(sheet.shading.ambient == 0.4);
    CHECK(sheet.shading.texmix == 0.65);
    CHECK(heaped.shading.ambient == 0.15);
    CHECK(heaped.shading.texmix == 0.4);
    CHECK(heaped.texture.fx == sheet.texture.fx);
    LayerDesc as_cluster = read(cluster + R"(, "preset": "stratocumulus"})");
    CHECK(as_cluster.params.shading.ambient == 0.15);
    LayerDesc as_plane = read(R"({"name": "p", "preset": "stratocumulus"})");
    CHECK(as_plane.kind == LayerDesc::Kind::Plane);
    CHECK(as_plane.params.shading.ambient == 0.4);
    CHECK(as_plane.shadow_density == 0);
}
