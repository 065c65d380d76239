// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// gardner-povray: write a gardner scene's ellipsoids as a POV-Ray 3.7
/// scene, the physically based reference of docs/look.md.  Each ellipsoid
/// layer is one hollow `merge` of the ellipsoids (so overlaps hold the
/// density once) filled with homogeneous, isotropic, single-scattering
/// media of density sigma per world unit; the camera is the scene's
/// (explicit direction, right and up vectors: POV-Ray's handedness and its
/// horizontal `angle` never enter); the sun a parallel light whose light
/// the media attenuate; the background black.  Plane layers are left out.

#include "render.h"
#include "scene.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>

using namespace gardner;
using namespace gardner::composite;

namespace {

const char* kUsage
    = "usage: gardner-povray SCENE.json|--default-scene -o OUT.pov\n"
      "         [--layer NAME]... [--sigma S] [--samples N] [--res WxH]\n"
      "  Writes the ellipsoids of SCENE's ellipsoid layers (or of the named\n"
      "  layers) as POV-Ray media: density S per world unit (default 0.006),\n"
      "  N media samples per interval (default 10).\n";

[[noreturn]] void
fail(const std::string& why)
{
    std::cerr << "gardner-povray: " << why << "\n";
    std::exit(1);
}

std::string
vec(const glm::dvec3& v)
{
    char b[200];
    std::snprintf(b, sizeof b, "<%.17g, %.17g, %.17g>", v.x, v.y, v.z);
    return b;
}

/// The lower-triangular L with L·Lᵀ = S (S symmetric positive definite):
/// the unit sphere mapped by u -> c + L·u is the ellipsoid
/// (p-c)ᵀ S⁻¹ (p-c) <= 1.  Indices [row][column].
bool
cholesky(const double S[3][3], double L[3][3])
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

}  // namespace

int
main(int argc, char** argv)
{
    std::string scene_path, out;
    std::set<std::string> only;
    double sigma = 0.006;
    int samples = 10, width = 0, height = 0;
    bool default_scene = false;
    for (int k = 1; k < argc; ++k) {
        std::string a = argv[k];
        auto next     = [&]() -> std::string {
            if (k + 1 >= argc)
                fail(a + ": expected a value\n" + kUsage);
            return argv[++k];
        };
        if (a == "-o")
            out = next();
        else if (a == "--layer")
            only.insert(next());
        else if (a == "--sigma") {
            std::string v = next();
            char* end     = nullptr;
            sigma         = std::strtod(v.c_str(), &end);
            if (*end || !(sigma > 0) || !std::isfinite(sigma))
                fail("--sigma: '" + v
                     + "'; expected a density > 0 per "
                       "world unit");
        } else if (a == "--samples") {
            std::string v = next();
            char* end     = nullptr;
            long n        = std::strtol(v.c_str(), &end, 10);
            if (*end || n < 1 || n > 10000)
                fail("--samples: '" + v
                     + "'; expected an integer in "
                       "1..10000");
            samples = int(n);
        } else if (a == "--res") {
            std::string v = next();
            if (std::sscanf(v.c_str(), "%dx%d", &width, &height) != 2
                || width < 1 || height < 1 || width > 65536 || height > 65536)
                fail("--res: '" + v + "'; expected WxH");
        } else if (a == "--default-scene")
            default_scene = true;
        else if (a == "-h" || a == "--help") {
            std::cout << kUsage;
            return 0;
        } else if (!a.empty() && a[0] == '-')
            fail("unknown option '" + a + "'\n" + std::string(kUsage));
        else if (scene_path.empty())
            scene_path = a;
        else
            fail(std::string("more than one scene given\n") + kUsage);
    }
    if (scene_path.empty() == !default_scene)
        fail(std::string("expected one scene file or --default-scene\n")
             + std::string(kUsage));
    if (out.empty())
        fail("expected -o OUT.pov\n" + std::string(kUsage));

    Scene scene;
    std::string err = default_scene
                          ? parse_scene(default_scene_text(), "", scene)
                          : load_scene_file(scene_path, scene);
    if (!err.empty())
        fail((default_scene ? std::string("default scene") : scene_path) + ": "
             + err);
    if (width > 0) {
        scene.camera.width  = width;
        scene.camera.height = height;
    }
    std::optional<Camera> camera = make_camera(scene.camera, &err);
    if (!camera)
        fail("camera: " + err);
    for (const std::string& name : only) {
        bool found = false;
        for (const LayerDesc& l : scene.layers)
            found = found || l.name == name;
        if (!found)
            fail("--layer " + name + ": the scene has no layer of that name");
    }

    std::ostringstream pov;
    pov << "// " << (default_scene ? "the default scene" : scene_path)
        << ", written by gardner-povray: homogeneous isotropic media, "
           "sigma = "
        << sigma << " per world unit\n";
    pov << "#version 3.7;\n"
           "global_settings { assumed_gamma 1.0 max_trace_level 8 }\n"
           "background { rgb 0 }\n";
    // The camera by its vectors: POV-Ray's ray through the image point
    // (x, y) in [-1/2, 1/2]² (x right, y up) is direction + x·right + y·up,
    // which is gardner's ray for the same pixel.
    const Camera& cam = *camera;
    Ray r0            = cam.generate_ray(0, 0);
    bool ortho        = cam.is_orthographic();
    double full_w     = glm::length(ortho ? r0.dodu : r0.dddu)
                    * double(cam.width());
    double full_h = glm::length(ortho ? r0.dodv : r0.dddv)
                    * double(cam.height());
    pov << "camera {\n  " << (ortho ? "orthographic" : "perspective")
        << "\n  location " << vec(cam.position()) << "\n  direction "
        << vec(cam.forward()) << "\n  right " << vec(cam.right() * full_w)
        << "\n  up " << vec(cam.up() * full_h) << "\n}\n";

    glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
    std::ostringstream body;
    size_t count = 0;
    for (const LayerDesc& layer : scene.layers) {
        if (layer.kind != LayerDesc::Kind::Ellipsoids)
            continue;
        if (!only.empty() && !only.count(layer.name))
            continue;
        body << "// layer " << layer.name << "\nmerge {\n";
        for (const EllipsoidDesc& e : layer.ellipsoids) {
            const Quadric& Q = e.ellipsoid.quadric();
            glm::dvec3 c     = e.ellipsoid.center();
            glm::dmat3 Sg    = -Q.eval(c) * glm::inverse(Q.A());
            double S[3][3], L[3][3];
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    S[i][j] = 0.5 * (Sg[j][i] + Sg[i][j]);
            if (!cholesky(S, L))
                fail(e.path + ": not an ellipsoid POV-Ray can hold");
            // POV-Ray's matrix maps row vectors: p' = [u 1]·M, so its
            // element (i, j) is L[j][i], and its last row the centre.
            char b[600];
            std::snprintf(b, sizeof b,
                          "  sphere { 0, 1 matrix <%.17g, %.17g, %.17g, "
                          "%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, "
                          "%.17g, %.17g> }\n",
                          L[0][0], L[1][0], L[2][0], L[0][1], L[1][1], L[2][1],
                          L[0][2], L[1][2], L[2][2], c.x, c.y, c.z);
            body << b;
            for (int k = 0; k < 3; ++k) {
                double reach = std::sqrt(S[k][k]);
                lo[k]        = std::min(lo[k], c[k] - reach);
                hi[k]        = std::max(hi[k], c[k] + reach);
            }
            ++count;
        }
        body << "  hollow\n  texture { pigment { rgbt 1 } }\n"
                "  interior { media {\n    method 3 intervals 1 samples "
             << samples << ", " << samples
             << "\n    aa_threshold 0.01 aa_level 4 jitter 0\n"
                "    scattering { 1, rgb "
             << sigma << " }\n  } }\n}\n";
    }
    if (count == 0)
        fail("the scene has no ellipsoid layer to export"
             + std::string(only.empty() ? "" : " among the named layers"));
    // A parallel light from the sun's direction, placed beyond every
    // ellipsoid (its shadow rays end at its location's plane).
    glm::dvec3 centre = 0.5 * (lo + hi),
               L      = glm::normalize(scene.sun.direction);
    double reach      = glm::length(hi - lo) * 10 + 1e5;
    pov << "light_source {\n  " << vec(centre + L * reach) << "\n  color rgb "
        << vec(scene.sun.color * scene.sun.intensity)
        << "\n  parallel point_at " << vec(centre)
        << "\n  media_interaction on media_attenuation on\n}\n";
    pov << body.str();
    std::ofstream f(out);
    f << pov.str();
    f.close();
    if (!f)
        fail("-o " + out + ": cannot write the file");
    return 0;
}
