// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// The sky view: the sky plane Z = A seen through a pinhole camera, with
// each pixel's footprint from its ray's analytic differentials.

#include "gardner/shading.h"
#include "gardner/sky_view.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

using namespace gardner;

namespace {

Camera
ground_camera(double heading, double pitch, double roll, int w, int h,
              double height = 1)
{
    glm::dvec3 f, u;
    Camera::orientation(heading, pitch, roll, f, u);
    return *Camera::pinhole({ 3.0, -2.0, height }, f, u, 55, w, h);
}

/// The exact intersection of the ray through (px, py) with Z = A, written
/// out here: o + s·d with s = (A - o.z)/d.z.
glm::dvec3
exact_hit(const Camera& c, double A, double px, double py)
{
    Ray r = c.generate_ray(px, py);
    return r.o + ((A - r.o.z) / r.d.z) * r.d;
}

}  // namespace



TEST_CASE("Sky view: hits lie on the plane, along the pixel's ray", "[skyview]")
{
    Camera cam = ground_camera(30, 25, 5, 64, 48);
    for (int j = 0; j < 48; j += 7)
        for (int i = 0; i < 64; i += 9) {
            auto hit = intersect_sky_plane(cam, 12, i + 0.5, j + 0.5);
            REQUIRE(hit);
            CHECK(hit->P.z == Approx(12).margin(1e-9));
            glm::dvec3 e = exact_hit(cam, 12, i + 0.5, j + 0.5);
            CHECK(glm::length(hit->P - e) < 1e-9);
            glm::dvec3 eye = cam.position();
            CHECK(hit->distance == Approx(glm::length(e - eye)));
            glm::dvec3 V = glm::normalize(eye - e);
            CHECK(glm::length(hit->V - V) < 1e-12);
        }
}



TEST_CASE("Sky view: footprints equal finite differences of real hits",
          "[skyview]")
{
    // The plane hit is smooth in the pixel position, so central differences
    // with a small step converge to the analytic derivative.
    Camera cam     = ground_camera(-40, 35, -8, 80, 60);  // all above
    const double h = 1e-4;
    for (int j = 0; j < 60; j += 11)
        for (int i = 0; i < 80; i += 13) {
            double px = i + 0.5, py = j + 0.5;
            auto hit = intersect_sky_plane(cam, 7, px, py);
            REQUIRE(hit);
            glm::dvec3 du = (exact_hit(cam, 7, px + h, py)
                             - exact_hit(cam, 7, px - h, py))
                            / (2 * h);
            glm::dvec3 dv = (exact_hit(cam, 7, px, py + h)
                             - exact_hit(cam, 7, px, py - h))
                            / (2 * h);
            double dx = std::max(std::fabs(du.x), std::fabs(dv.x));
            double dy = std::max(std::fabs(du.y), std::fabs(dv.y));
            CHECK(hit->footprint.dx == Approx(dx).epsilon(1e-6));
            CHECK(hit->footprint.dy == Approx(dy).epsilon(1e-6));
            CHECK(std::fabs(hit->footprint.dz) < 1e-9);  // on the plane
            // model.md §5.1: a = ∂p/∂u and b = ∂p/∂v themselves.
            for (int c = 0; c < 3; ++c) {
                CHECK(hit->footprint.a[c]
                      == Approx(du[c]).epsilon(1e-6).margin(1e-9 * dx));
                CHECK(hit->footprint.b[c]
                      == Approx(dv[c]).epsilon(1e-6).margin(1e-9 * dy));
            }
        }
}



TEST_CASE("Sky view: no hit at and below the horizon", "[skyview]")
{
    // Pitch 0: the horizon is the middle of the image; the top half sees
    // the plane, the bottom half does not.
    Camera cam = ground_camera(0, 0, 0, 32, 32);
    for (int i = 0; i < 32; ++i) {
        CHECK(intersect_sky_plane(cam, 5, i + 0.5, 15.5));
        CHECK_FALSE(intersect_sky_plane(cam, 5, i + 0.5, 16.5));
        CHECK_FALSE(intersect_sky_plane(cam, 5, i + 0.5, 31.5));
    }
    // A camera above the plane sees it below the horizon instead.
    Camera above = ground_camera(0, 0, 0, 32, 32, 9);
    CHECK_FALSE(intersect_sky_plane(above, 5, 3.5, 15.5));
    CHECK(intersect_sky_plane(above, 5, 3.5, 16.5));
}



TEST_CASE("Sky view: render gives eval2d at each hit, and T=0, TR=1 "
          "elsewhere",
          "[skyview]")
{
    TextureParams tp;
    tp.seed  = 9;
    tp.terms = 0;  // auto: the footprint alone truncates the series
    auto tex = GardnerTexture::Create(tp);
    REQUIRE(tex);
    Camera cam = ground_camera(10, 8, 0, 40, 30);
    ShadingParams sp;
    glm::dvec3 sun = glm::normalize(glm::dvec3(0.2, 0.4, -1.0));
    SkyView view(*tex, 0.3, 0.2, cam, 6, sp, sun, 0,
                 AARamp::Widen);  // eq. 9 itself
    std::vector<float> T(40 * 30), TR(40 * 30), I(40 * 30);
    view.render(0, 40, 0, 30, T.data(), TR.data(), I.data(), 1, 40);
    int hits = 0, misses = 0;
    for (int j = 0; j < 30; ++j)
        for (int i = 0; i < 40; ++i) {
            size_t k = size_t(j) * 40 + i;
            auto hit = intersect_sky_plane(cam, 6, i + 0.5, j + 0.5);
            if (!hit) {
                ++misses;
                CHECK(T[k] == 0.0f);
                CHECK(TR[k] == 1.0f);
                CHECK(I[k] == 0.0f);
                continue;
            }
            ++hits;
            double t = tex->eval2d(hit->P.x, hit->P.y, hit->footprint);
            CHECK(T[k] == Approx(t).margin(1e-6));
            double tr = std::clamp(1 - (t - 0.3) / 0.2, 0.0, 1.0);
            CHECK(TR[k] == Approx(tr).margin(1e-6));
            // eq. 8 with N = (0,0,-1) from below, written out.
            glm::dvec3 N(0, 0, -1);
            double Id    = std::max(0.0, glm::dot(N, sun));
            glm::dvec3 R = 2 * glm::dot(N, sun) * N - sun;
            double Is    = std::pow(std::max(0.0, glm::dot(R, hit->V)), 8.0);
            double in = 0.5 * (0.6 * (0.75 * Id + 0.25 * Is) + 0.4 * t) + 0.5;
            CHECK(I[k] == Approx(in).margin(1e-6));
        }
    CHECK(hits > 100);
    CHECK(misses > 100);
}



TEST_CASE("Sky view: a far footprint truncates the series to its mean",
          "[skyview]")
{
    // Just above the horizon a pixel covers a huge area of the plane: every
    // term's rate passes Nyquist, and T is K·T0², the texture's mean level.
    TextureParams tp;
    auto tex = GardnerTexture::Create(tp);
    REQUIRE(tex);
    Camera cam = ground_camera(0, 0.5, 0, 64, 64);
    auto hit   = intersect_sky_plane(cam, 10, 20.5, 28.5);
    REQUIRE(hit);
    double t    = tex->eval2d(hit->P.x, hit->P.y, hit->footprint);
    double sumC = 0;
    for (auto& term : tex->terms())
        sumC += term.C;
    double mean = tex->K() * sumC * sumC;  // T0 = auto = ΣC
    CHECK(t == Approx(mean).margin(1e-12));
}



TEST_CASE("Sky view: render's packets give render_plain's pixels, in any "
          "window",
          "[skyview]")
{
    // render() evaluates each row's hits in packets: T is eval2d()'s within
    // kPacketTolerance (aa=box), so as floats within one rounding; and a
    // pixel's value is the same whichever window or tile renders it.
    TextureParams tp;
    tp.seed  = 21;
    tp.terms = 0;
    auto tex = GardnerTexture::Create(tp);
    REQUIRE(tex);
    Camera cam     = ground_camera(-20, 6, 3, 53, 37);
    glm::dvec3 sun = glm::normalize(glm::dvec3(0.3, -0.2, -1.0));
    for (double widen : { 0.0, 12.0 }) {
        SkyView view(*tex, 0.3, 0.2, cam, 6, ShadingParams(), sun, widen,
                     AARamp::Widen);
        const size_t npx = 53 * 37;
        std::vector<float> T(npx), TR(npx), I(npx), pT(npx), pTR(npx), pI(npx);
        view.render(0, 53, 0, 37, T.data(), TR.data(), I.data(), 1, 53);
        view.render_plain(0, 53, 0, 37, pT.data(), pTR.data(), pI.data(), 1,
                          53);
        int misses = 0;
        for (size_t k = 0; k < npx; ++k) {
            CAPTURE(widen, k);
            misses += pTR[k] == 1.0f && pT[k] == 0.0f;
            CHECK(std::fabs(T[k] - pT[k]) <= 6e-8f);  // one float ulp
            CHECK(std::fabs(TR[k] - pTR[k]) <= 1.2e-7f);
            CHECK(std::fabs(I[k] - pI[k]) <= 1.2e-7f);
        }
        CHECK(misses > 100);  // the horizon crosses the image
        // Tiles of odd sizes, rendered into the full image's layout.
        std::vector<float> tT(npx, -1.0f), tTR(npx, -1.0f), tI(npx, -1.0f);
        for (int y0 = 0; y0 < 37; y0 += 10)
            for (int x0 = 0; x0 < 53; x0 += 7) {
                size_t k0 = size_t(y0) * 53 + x0;
                view.render(x0, std::min(x0 + 7, 53), y0, std::min(y0 + 10, 37),
                            tT.data() + k0, tTR.data() + k0, tI.data() + k0, 1,
                            53);
            }
        CHECK(std::memcmp(tT.data(), T.data(), npx * sizeof(float)) == 0);
        CHECK(std::memcmp(tTR.data(), TR.data(), npx * sizeof(float)) == 0);
        CHECK(std::memcmp(tI.data(), I.data(), npx * sizeof(float)) == 0);
    }
}



TEST_CASE("Sky view: with aa=fade render is render_plain bit for bit",
          "[skyview]")
{
    // Every weight but box's sinc is the plain path's arithmetic, so the
    // packets change no bit of T, TR or I there.
    TextureParams tp;
    tp.seed  = 3;
    tp.aa    = AAMode::Fade;
    auto tex = GardnerTexture::Create(tp);
    REQUIRE(tex);
    Camera cam     = ground_camera(35, 10, -4, 41, 29);
    glm::dvec3 sun = glm::normalize(glm::dvec3(-0.4, 0.1, -1.0));
    SkyView view(*tex, 0.3, 0.2, cam, 6, ShadingParams(), sun, 12,
                 AARamp::Widen);
    const size_t npx = 41 * 29;
    std::vector<float> T(npx), TR(npx), I(npx), pT(npx), pTR(npx), pI(npx);
    view.render(0, 41, 0, 29, T.data(), TR.data(), I.data(), 1, 41);
    view.render_plain(0, 41, 0, 29, pT.data(), pTR.data(), pI.data(), 1, 41);
    CHECK(std::memcmp(T.data(), pT.data(), npx * sizeof(float)) == 0);
    CHECK(std::memcmp(TR.data(), pTR.data(), npx * sizeof(float)) == 0);
    CHECK(std::memcmp(I.data(), pI.data(), npx * sizeof(float)) == 0);
}
