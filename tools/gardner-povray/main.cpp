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

#include "gardner/scene/render.h"
#include "gardner/scene/scene.h"
#include "gardner/version.h"

#include "common/program.h"

#include <OpenImageIO/argparse.h>
#include <OpenImageIO/strutil.h>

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
using namespace gardner::scene;

namespace {

const char* kIntro
    = "gardner-povray -- write the ellipsoids of a scene's ellipsoid layers "
      "(or of the named layers) as POV-Ray 3.7 media: homogeneous, "
      "isotropic, single scattering, the reference of docs/look.md";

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
    using tools::fatal;
    using tools::usage_error;
    tools::set_program_name("gardner-povray");
    std::string scene_path, out;
    std::set<std::string> only;
    double sigma = 0.006;
    int samples = 640, width = 0, height = 0;
    bool default_scene = false;

    // Each action checks its value at once; the first refusal stops the
    // parse.
    std::string error;
    OIIO::ArgParse ap;
    auto refuse = [&](const std::string& why) {
        if (error.empty()) {
            error = why;
            ap.abort();
        }
    };
    ap.intro(kIntro)
        .usage("gardner-povray SCENE.json|--default-scene -o OUT.pov "
               "[options]")
        .epilog(
            "\nExamples:\n"
            "  The default scene's ellipsoids as POV-Ray media, and "
            "POV-Ray's\n"
            "  render of them (docs/look.md compares the two):\n"
            "    $ gardner-povray --default-scene --res 160x90 -o clouds.pov\n"
            "    $ povray +Iclouds.pov +Oclouds-povray.png +W160 +H90 -D\n"
            "  One layer of a scene file (here the default scene's), "
            "denser, with\n"
            "  more samples:\n"
            "    $ gardner-composite --print-default-scene > scene.json\n"
            "    $ gardner-povray scene.json --layer cumulus --sigma 0.01 "
            "--samples 20 -o cumulus.pov\n")
        .prog("gardner-povray")
        .add_version(gardner::version())
        .exit_on_error(false);
    ap.arg("filename").hidden().action([&](OIIO::cspan<const char*> a) {
        if (!scene_path.empty())
            refuse("more than one scene given");
        scene_path = a[0];
    });
    ap.arg("-o %s:OUT.pov")
        .help("the POV-Ray scene to write")
        .action([&](OIIO::cspan<const char*> a) { out = a[1]; });
    ap.arg("--default-scene")
        .help("the compositor's built-in default scene")
        .action([&](OIIO::cspan<const char*>) { default_scene = true; });
    ap.arg("--layer %s:NAME")
        .help("only this ellipsoid layer (repeatable; default: all)")
        .action([&](OIIO::cspan<const char*> a) { only.insert(a[1]); });
    ap.arg("--sigma %s:S")
        .help("the media's density per world unit (default 0.006)")
        .action([&](OIIO::cspan<const char*> a) {
            std::string v = a[1];
            double d      = OIIO::Strutil::stod(v);
            if (!OIIO::Strutil::string_is_float(v) || !(d > 0)
                || !std::isfinite(d))
                refuse("--sigma: '" + v
                       + "'; expected a density > 0 per world unit");
            else
                sigma = d;
        });
    ap.arg("--samples %s:N")
        .help("media samples per interval, 1..10000 (default 640)")
        .action([&](OIIO::cspan<const char*> a) {
            std::string v = a[1];
            int n         = OIIO::Strutil::stoi(v);
            if (!OIIO::Strutil::string_is_int(v) || n < 1 || n > 10000)
                refuse("--samples: '" + v
                       + "'; expected an integer in 1..10000");
            else
                samples = n;
        });
    ap.arg("--res %s:WxH")
        .help("the image size (default: the scene camera's)")
        .action([&](OIIO::cspan<const char*> a) {
            std::string v = a[1];
            char tail     = 0;
            if (std::sscanf(v.c_str(), "%dx%d%c", &width, &height, &tail) != 2
                || width < 1 || height < 1 || width > 65536 || height > 65536)
                refuse("--res: '" + v + "'; expected WxH");
        });
    ap.arg("-h")
        .help("the same as --help")
        .action([&ap](OIIO::cspan<const char*>) {
            ap.print_help();
            ap.abort();
        });
    if (ap.parse_args(argc, const_cast<const char**>(argv)) < 0)
        usage_error(gardner::tools::argparse_error(ap.geterror()));
    if (!error.empty())
        usage_error(error);
    if (ap.aborted())  // --help or --version, already answered
        return 0;
    if (scene_path.empty() == !default_scene)
        usage_error("expected one scene file or --default-scene");
    if (out.empty())
        usage_error("expected -o OUT.pov");

    Scene scene;
    std::string err = default_scene
                          ? parse_scene(default_scene_text(), "", scene)
                          : load_scene_file(scene_path, scene);
    if (!err.empty())
        fatal((default_scene ? std::string("default scene") : scene_path) + ": "
              + err);
    if (width > 0) {
        scene.camera.width  = width;
        scene.camera.height = height;
    }
    std::optional<Camera> camera = make_camera(scene.camera, &err);
    if (!camera)
        fatal("camera: " + err);
    for (const std::string& name : only) {
        bool found = false;
        for (const LayerDesc& l : scene.layers)
            found = found || l.name == name;
        if (!found)
            fatal("--layer " + name + ": the scene has no layer of that name");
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
            glm::dvec3 c  = e.ellipsoid.center();
            glm::dmat3 Sg = e.ellipsoid.shape();
            double S[3][3], L[3][3];
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    S[i][j] = 0.5 * (Sg[j][i] + Sg[i][j]);
            if (!cholesky(S, L))
                fatal(e.path + ": not an ellipsoid POV-Ray can hold");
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
        fatal("the scene has no ellipsoid layer to export"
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
        fatal("-o " + out + ": cannot write the file");
    return 0;
}
