// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#include "run.h"

#include "gardner/scene/render.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace gardner::povray {

using namespace gardner::scene;

namespace {

    std::string vec(const glm::dvec3& v)
    {
        char b[200];
        std::snprintf(b, sizeof b, "<%.17g, %.17g, %.17g>", v.x, v.y, v.z);
        return b;
    }

    /// The lower-triangular L with L·Lᵀ = S (S symmetric positive
    /// definite): the unit sphere mapped by u -> c + L·u is the ellipsoid
    /// (p-c)ᵀ S⁻¹ (p-c) <= 1.  Indices [row][column].
    bool cholesky(const double S[3][3], double L[3][3])
    {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                L[i][j] = 0;
        for (int j = 0; j < 3; ++j) {
            double d = S[j][j];
            for (int k = 0; k < j; ++k)
                d -= L[j][k] * L[j][k];
            if (!(d > 0))
                return false;
            L[j][j] = std::sqrt(d);
            for (int i = j + 1; i < 3; ++i) {
                double s = S[i][j];
                for (int k = 0; k < j; ++k)
                    s -= L[i][k] * L[j][k];
                L[i][j] = s / L[j][j];
            }
        }
        return true;
    }

    /// The camera by its vectors: POV-Ray's ray through the image point
    /// (x, y) in [-1/2, 1/2]² (x right, y up) is direction + x·right +
    /// y·up, which is gardner's ray for the same pixel.
    std::string camera_text(const Camera& cam)
    {
        Ray r0        = cam.generate_ray(0, 0);
        bool ortho    = cam.is_orthographic();
        double full_w = glm::length(ortho ? r0.dodu : r0.dddu)
                        * double(cam.width());
        double full_h = glm::length(ortho ? r0.dodv : r0.dddv)
                        * double(cam.height());
        std::ostringstream pov;
        pov << "camera {\n  " << (ortho ? "orthographic" : "perspective")
            << "\n  location " << vec(cam.position()) << "\n  direction "
            << vec(cam.forward()) << "\n  right " << vec(cam.right() * full_w)
            << "\n  up " << vec(cam.up() * full_h) << "\n}\n";
        return pov.str();
    }

    /// One ellipsoid as a unit sphere under its matrix, widening the box
    /// [lo, hi] that holds every ellipsoid.
    Status ellipsoid_text(const EllipsoidDesc& e, std::ostream& body,
                          glm::dvec3& lo, glm::dvec3& hi)
    {
        glm::dvec3 c  = e.ellipsoid.center();
        glm::dmat3 Sg = e.ellipsoid.shape();
        double S[3][3], L[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                S[i][j] = 0.5 * (Sg[j][i] + Sg[i][j]);
        if (!cholesky(S, L))
            return Status::error(e.path
                                 + ": not an ellipsoid POV-Ray can hold");
        // POV-Ray's matrix maps row vectors: p' = [u 1]·M, so its element
        // (i, j) is L[j][i], and its last row the centre.
        char b[600];
        std::snprintf(b, sizeof b,
                      "  sphere { 0, 1 matrix <%.17g, %.17g, %.17g, %.17g, "
                      "%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, "
                      "%.17g> }\n",
                      L[0][0], L[1][0], L[2][0], L[0][1], L[1][1], L[2][1],
                      L[0][2], L[1][2], L[2][2], c.x, c.y, c.z);
        body << b;
        for (int k = 0; k < 3; ++k) {
            double reach = std::sqrt(S[k][k]);
            lo[k]        = std::min(lo[k], c[k] - reach);
            hi[k]        = std::max(hi[k], c[k] + reach);
        }
        return {};
    }

    /// A parallel light from the sun's direction, placed beyond every
    /// ellipsoid (its shadow rays end at its location's plane).
    std::string light_text(const SunDesc& sun, const glm::dvec3& lo,
                           const glm::dvec3& hi)
    {
        glm::dvec3 centre = 0.5 * (lo + hi), L = glm::normalize(sun.direction);
        double reach = glm::length(hi - lo) * 10 + 1e5;
        std::ostringstream pov;
        pov << "light_source {\n  " << vec(centre + L * reach)
            << "\n  color rgb " << vec(sun.color * sun.intensity)
            << "\n  parallel point_at " << vec(centre)
            << "\n  media_interaction on media_attenuation on\n}\n";
        return pov.str();
    }

}  // namespace

Status
povray_scene(const Scene& scene, const std::string& name, const Options& o,
             std::string& text)
{
    Expected<Camera> camera = make_camera(scene.camera);
    if (!camera)
        return camera.status().prefixed("camera: ");
    for (const std::string& layer : o.only) {
        bool found = false;
        for (const LayerDesc& l : scene.layers)
            found = found || l.name == layer;
        if (!found)
            return Status::error("--layer " + layer
                                 + ": the scene has no layer of that name");
    }

    glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
    std::ostringstream body;
    size_t count = 0;
    for (const LayerDesc& layer : scene.layers) {
        if (layer.kind != LayerDesc::Kind::Ellipsoids
            || (!o.only.empty() && !o.only.count(layer.name)))
            continue;
        body << "// layer " << layer.name << "\nmerge {\n";
        for (const EllipsoidDesc& e : layer.ellipsoids) {
            if (Status why = ellipsoid_text(e, body, lo, hi); !why.ok())
                return why;
            ++count;
        }
        body << "  hollow\n  texture { pigment { rgbt 1 } }\n"
                "  interior { media {\n    method 3 intervals 1 samples "
             << o.samples << ", " << o.samples
             << "\n    aa_threshold 0.01 aa_level 4 jitter 0\n"
                "    scattering { 1, rgb "
             << o.sigma << " }\n  } }\n}\n";
    }
    if (count == 0)
        return Status::error(
            "the scene has no ellipsoid layer to export"
            + std::string(o.only.empty() ? "" : " among the named layers"));

    std::ostringstream pov;
    pov << "// " << name
        << ", written by gardner-povray: homogeneous isotropic media, "
           "sigma = "
        << o.sigma << " per world unit\n";
    pov << "#version 3.7;\n"
           "global_settings { assumed_gamma 1.0 max_trace_level 8 }\n"
           "background { rgb 0 }\n";
    pov << camera_text(*camera) << light_text(scene.sun, lo, hi) << body.str();
    text = pov.str();
    return {};
}

Status
run(const Options& o)
{
    Scene scene;
    Status err = o.default_scene ? parse_scene(default_scene_text(), "", scene)
                                 : load_scene_file(o.scene_file, scene);
    const std::string name = o.default_scene ? "the default scene"
                                             : o.scene_file;
    if (!err.ok())
        return err.prefixed(
            (o.default_scene ? std::string("default scene") : o.scene_file)
            + ": ");
    if (o.width > 0) {
        scene.camera.width  = o.width;
        scene.camera.height = o.height;
    }
    std::string pov;
    if (Status e = povray_scene(scene, name, o, pov); !e.ok())
        return e;
    std::ofstream f(o.out);
    f << pov;
    f.close();
    if (!f)
        return Status::error("-o " + o.out + ": cannot write the file");
    return {};
}

}  // namespace gardner::povray
