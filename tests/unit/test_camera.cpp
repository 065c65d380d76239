// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// Cameras and ray differentials (model.md §5.1, §8).  Expected angles come from
// the field of view by trigonometry, derivatives from finite differences of
// real rays and real ray/surface intersections computed here.

#include "gardner/camera.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

using Catch::Matchers::Contains;
using gardner::Camera;
using gardner::Ray;
using gardner::RayRows;
using glm::dvec3;

namespace {

constexpr double kPi = 3.14159265358979323846;

double
deg(double rad)
{
    return rad * 180 / kPi;
}

/// The angle between two vectors, accurate near 0 and π.
double
angle_deg(const dvec3& a, const dvec3& b)
{
    return deg(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

double
rel_err(const dvec3& got, const dvec3& want)
{
    return glm::length(got - want) / glm::length(want);
}

/// The test's own camera frame: unit forward, right = forward × up, and up
/// completed so that (right, up, -forward) is right-handed.
struct Frame {
    dvec3 f, r, u;
    Frame(const dvec3& forward, const dvec3& up_hint)
    {
        f = glm::normalize(forward);
        r = glm::normalize(glm::cross(f, up_hint));
        u = glm::cross(r, f);
    }
};

Camera
pinhole(const dvec3& pos, const dvec3& fwd, const dvec3& up, double vfov, int w,
        int h)
{
    std::string err;
    auto cam = gardner_test::take(Camera::pinhole(pos, fwd, up, vfov, w, h),
                                  &err);
    INFO(err);
    REQUIRE(cam);
    return *cam;
}

Camera
ortho(const dvec3& pos, const dvec3& fwd, const dvec3& up, double vh, int w,
      int h)
{
    std::string err;
    auto cam = gardner_test::take(Camera::orthographic(pos, fwd, up, vh, w, h),
                                  &err);
    INFO(err);
    REQUIRE(cam);
    return *cam;
}

/// A rotated ellipsoid of the test's own: Q = |D⁻¹Rᵀ(p-c)|² - 1.
struct TestEllipsoid {
    dvec3 c, r;
    dvec3 R[3];  // rows of the rotation
    TestEllipsoid(const dvec3& c_, const dvec3& r_, double yaw_deg,
                  double tilt_deg)
        : c(c_)
        , r(r_)
    {
        // Rz(yaw)·Rx(tilt), by hand.
        double a = yaw_deg * kPi / 180, b = tilt_deg * kPi / 180;
        double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b),
               sb = std::sin(b);
        R[0]      = { ca, -sa * cb, sa * sb };
        R[1]      = { sa, ca * cb, -ca * sb };
        R[2]      = { 0, sb, cb };
    }
    dvec3 to_local(const dvec3& v) const  // Rᵀv / r
    {
        dvec3 col0(R[0].x, R[1].x, R[2].x), col1(R[0].y, R[1].y, R[2].y),
            col2(R[0].z, R[1].z, R[2].z);
        return dvec3(glm::dot(col0, v), glm::dot(col1, v), glm::dot(col2, v))
               / r;
    }
    /// Smallest s > 0 with Q(o + s d) = 0, or -1; `impact` is 1 - b² for a
    /// line at distance b from the centre in the unit-sphere coordinates
    /// (1 through the centre, 0 on the limb).
    double hit(const dvec3& o, const dvec3& d, double* impact = nullptr) const
    {
        dvec3 a = to_local(o - c), b = to_local(d);
        double A = glm::dot(b, b), B = glm::dot(a, b), C = glm::dot(a, a) - 1;
        double disc = B * B - A * C;
        if (impact)
            *impact = disc / A;
        if (disc <= 0)
            return -1;
        double s = (-B - std::sqrt(disc)) / A;
        return s > 0 ? s : -1;
    }
    /// ∇Q = 2 R D⁻¹ (D⁻¹Rᵀ(p - c)).
    dvec3 gradient(const dvec3& p) const
    {
        dvec3 w = to_local(p - c) / r;
        return 2.0
               * dvec3(glm::dot(R[0], w), glm::dot(R[1], w), glm::dot(R[2], w));
    }
};

}  // namespace



TEST_CASE("Pinhole: the centre pixel's ray is along forward", "[camera]")
{
    const dvec3 pos(1, 2, 3), fwd(1, 2, 0.5);
    Camera cam = pinhole(pos, fwd, { 0, 0, 1 }, 60, 64, 48);
    Ray ray    = cam.generate_ray(32, 24);
    CHECK(angle_deg(ray.d, fwd) < 1e-10);
    CHECK(ray.o == pos);
    // model.md §7.1: d is the point of the focal plane at distance 1.
    CHECK(glm::dot(ray.d, glm::normalize(fwd)) == Approx(1).epsilon(1e-14));
}

TEST_CASE("Pinhole: the ray through the top edge's middle is vfov/2 above "
          "forward",
          "[camera]")
{
    const dvec3 fwd(1, 2, 0.5), up(0, 0, 1);
    const Frame F(fwd, up);
    for (double vfov : { 5.0, 30.0, 60.0, 90.0, 120.0, 175.0 }) {
        Camera cam = pinhole({ 0, 0, 0 }, fwd, up, vfov, 64, 48);
        Ray top = cam.generate_ray(32, 0), bottom = cam.generate_ray(32, 48);
        INFO("vfov " << vfov);
        CHECK(angle_deg(top.d, F.f) == Approx(vfov / 2).epsilon(1e-12));
        CHECK(angle_deg(bottom.d, F.f) == Approx(vfov / 2).epsilon(1e-12));
        // Row 0 is at the top: on the +up side, and purely vertical.
        CHECK(glm::dot(top.d, F.u) > 0);
        CHECK(glm::dot(bottom.d, F.u) < 0);
        CHECK(std::fabs(glm::dot(top.d, F.r)) < 1e-12);
    }
}

TEST_CASE("Pinhole: the horizontal field follows the aspect ratio", "[camera]")
{
    const dvec3 fwd(-3, 1, -0.5), up(0, 0, 1);
    const Frame F(fwd, up);
    const double vfov = 50;
    for (auto wh : { std::pair<int, int>(64, 48), { 48, 64 }, { 300, 100 } }) {
        const int W = wh.first, H = wh.second;
        Camera cam  = pinhole({ 5, 5, 5 }, fwd, up, vfov, W, H);
        double want = deg(std::atan(std::tan(vfov * kPi / 360) * W / H));
        Ray left    = cam.generate_ray(0, H / 2.0),
            right   = cam.generate_ray(W, H / 2.0);
        INFO(W << "x" << H);
        CHECK(angle_deg(left.d, F.f) == Approx(want).epsilon(1e-12));
        CHECK(angle_deg(right.d, F.f) == Approx(want).epsilon(1e-12));
        // Column 0 is on the left: the image is not mirrored.
        CHECK(glm::dot(left.d, F.r) < 0);
        CHECK(glm::dot(right.d, F.r) > 0);
        CHECK(std::fabs(glm::dot(left.d, F.u)) < 1e-12);
        // Square pixels.
        Ray c = cam.generate_ray(W / 2.0, H / 2.0);
        CHECK(glm::length(c.dddu)
              == Approx(glm::length(c.dddv)).epsilon(1e-14));
    }
}

TEST_CASE("Pinhole: the top-left corner ray", "[camera]")
{
    const dvec3 fwd(0.2, 1, 0.3), up(0, 0, 1);
    const Frame F(fwd, up);
    const int W = 640, H = 360;
    const double vfov = 70, t = std::tan(vfov * kPi / 360);
    Camera cam    = pinhole({ 0, 0, 2 }, fwd, up, vfov, W, H);
    Ray ray       = cam.generate_ray(0, 0);
    double aspect = double(W) / H;
    CHECK(angle_deg(ray.d, F.f)
          == Approx(deg(std::atan(t * std::sqrt(1 + aspect * aspect))))
                 .epsilon(1e-12));
    // Up and to the left, in exactly the corner's proportions.
    CHECK(glm::dot(ray.d, F.u) / glm::dot(ray.d, F.f) == Approx(t));
    CHECK(glm::dot(ray.d, F.r) / glm::dot(ray.d, F.f) == Approx(-t * aspect));
    // Pixel (i, j)'s centre is (i + 0.5, j + 0.5): the first pixel's centre
    // is half a pixel in from the corner.
    Ray c00 = cam.generate_ray(0.5, 0.5);
    CHECK(glm::dot(c00.d, F.u) == Approx(t * (1 - 1.0 / H)));
    CHECK(glm::dot(c00.d, F.r) == Approx(-t * aspect * (1 - 1.0 / W)));
}

TEST_CASE("Pinhole looking north, Z up: image x runs east and row 0 is up",
          "[camera]")
{
    Camera cam = pinhole({ 0, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, 60, 100, 100);
    CHECK(cam.right() == dvec3(1, 0, 0));
    CHECK(cam.up() == dvec3(0, 0, 1));
    CHECK(cam.generate_ray(100, 50).d.x > 0.5);
    CHECK(cam.generate_ray(0, 50).d.x < -0.5);
    CHECK(cam.generate_ray(50, 0).d.z > 0.5);
    CHECK(cam.generate_ray(50, 100).d.z < -0.5);
}

TEST_CASE("Camera basis is orthonormal and right-handed; up need not be "
          "orthogonal",
          "[camera]")
{
    const dvec3 fwd(1, 2, 0.5), up_hint(0.3, -0.2, 1);
    Camera cam = pinhole({ 0, 0, 0 }, fwd, up_hint, 45, 10, 10);
    dvec3 f = cam.forward(), r = cam.right(), u = cam.up();
    CHECK(glm::length(f) == Approx(1).epsilon(1e-14));
    CHECK(glm::length(r) == Approx(1).epsilon(1e-14));
    CHECK(glm::length(u) == Approx(1).epsilon(1e-14));
    CHECK(std::fabs(glm::dot(f, r)) < 1e-14);
    CHECK(std::fabs(glm::dot(f, u)) < 1e-14);
    CHECK(std::fabs(glm::dot(r, u)) < 1e-14);
    CHECK(glm::length(glm::cross(f, u) - r) < 1e-14);
    CHECK(angle_deg(f, fwd) < 1e-12);
    // up lies in the plane of forward and the hint, on the hint's side.
    CHECK(std::fabs(glm::dot(u, glm::cross(fwd, up_hint))) < 1e-12);
    CHECK(glm::dot(u, up_hint) > 0);
}

TEST_CASE("Pinhole ray differentials match finite differences of "
          "generate_ray",
          "[camera]")
{
    Camera cam = pinhole({ 1, -2, 3 }, { 0.3, 1, -0.2 }, { 0, 0, 1 }, 55, 320,
                         200);
    const double h = 1e-3;
    for (double px : { 0.5, 17.25, 160.0, 319.5 })
        for (double py : { 0.5, 99.0, 199.5 }) {
            Ray r     = cam.generate_ray(px, py);
            dvec3 fdu = (cam.generate_ray(px + h, py).d
                         - cam.generate_ray(px - h, py).d)
                        / (2 * h);
            dvec3 fdv = (cam.generate_ray(px, py + h).d
                         - cam.generate_ray(px, py - h).d)
                        / (2 * h);
            CHECK(rel_err(r.dddu, fdu) < 1e-9);
            CHECK(rel_err(r.dddv, fdv) < 1e-9);
            // The origin does not move.
            CHECK(r.dodu == dvec3(0.0));
            CHECK(r.dodv == dvec3(0.0));
            CHECK(cam.generate_ray(px + h, py).o == r.o);
        }
}

TEST_CASE("RayRows gives generate_ray()'s rays bit for bit", "[camera]")
{
    // Rolled, odd-sized, pinhole and orthographic, whole rows and a window
    // of columns.
    const Camera cams[] = {
        pinhole({ 1, -2, 3 }, { 0.3, 1, -0.2 }, { 0.1, 0, 1 }, 55, 321, 203),
        pinhole({ -7, 5, 0.25 }, { -1, 0.2, 0.9 }, { 0, 1, 0.3 }, 150, 97, 31),
        ortho({ 4, 3, 2 }, { 0.2, -0.3, 1 }, { 1, 0.5, 0 }, 17.5, 127, 64),
    };
    for (const Camera& cam : cams)
        for (auto cols : { std::pair<int, int>(0, cam.width()),
                           std::pair<int, int>(13, 58) }) {
            RayRows rows(cam, cols.first, cols.second);
            int differ = 0;
            for (int j = 0; j < cam.height(); ++j) {
                rows.set_row(j);
                for (int i = cols.first; i < cols.second; ++i) {
                    Ray a = rows.ray(i - cols.first);
                    Ray b = cam.generate_ray(i + 0.5, j + 0.5);
                    differ += std::memcmp(&a, &b, sizeof(Ray)) != 0;
                }
            }
            CAPTURE(cam.is_orthographic(), cols.first, cols.second);
            CHECK(differ == 0);
        }
}



TEST_CASE("Orthographic rays are parallel and the image is view_height high",
          "[camera]")
{
    const dvec3 pos(4, -1, 2), fwd(1, 1, -1), up(0, 0, 1);
    const Frame F(fwd, up);
    const double vh = 7;
    const int W = 40, H = 30;
    Camera cam = ortho(pos, fwd, up, vh, W, H);
    CHECK(cam.is_orthographic());
    for (double px : { 0.0, 13.5, 40.0 })
        for (double py : { 0.0, 29.5 })
            CHECK(angle_deg(cam.generate_ray(px, py).d, F.f) < 1e-12);
    CHECK(glm::length(cam.generate_ray(20, 15).o - pos) < 1e-14);
    dvec3 vert = cam.generate_ray(20, 0).o - cam.generate_ray(20, 30).o;
    CHECK(rel_err(vert, vh * F.u) < 1e-13);  // row 0 at the top
    dvec3 horz = cam.generate_ray(40, 15).o - cam.generate_ray(0, 15).o;
    CHECK(rel_err(horz, vh * W / H * F.r) < 1e-13);
}

TEST_CASE("Orthographic ray differentials match finite differences of "
          "generate_ray",
          "[camera]")
{
    Camera cam = ortho({ 0, 0, 10 }, { 0.2, 0.1, -1 }, { 0, 1, 0 }, 3.5, 128,
                       96);
    const double h = 1e-3;
    for (double px : { 0.5, 64.0, 127.5 })
        for (double py : { 0.5, 47.0, 95.5 }) {
            Ray r     = cam.generate_ray(px, py);
            dvec3 fdu = (cam.generate_ray(px + h, py).o
                         - cam.generate_ray(px - h, py).o)
                        / (2 * h);
            dvec3 fdv = (cam.generate_ray(px, py + h).o
                         - cam.generate_ray(px, py - h).o)
                        / (2 * h);
            CHECK(rel_err(r.dodu, fdu) < 1e-9);
            CHECK(rel_err(r.dodv, fdv) < 1e-9);
            CHECK(glm::length(r.dodu) == Approx(3.5 / 96).epsilon(1e-13));
            CHECK(r.dddu == dvec3(0.0));
            CHECK(r.dddv == dvec3(0.0));
        }
}

TEST_CASE("hit_differentials on the sky plane match neighbouring pixels' hits "
          "(pinhole)",
          "[camera]")
{
    // A ground camera looking up at the sky plane Z = A (eq. 1).
    dvec3 fwd, up;
    Camera::orientation(30, 35, 10, fwd, up);
    Camera cam     = pinhole({ 10, -5, 1.5 }, fwd, up, 50, 320, 240);
    const double A = 2000, h = 1e-3;
    auto P = [&](double px, double py) {
        Ray r = cam.generate_ray(px, py);
        return r.o + ((A - r.o.z) / r.d.z) * r.d;
    };
    int tested = 0;
    for (double px : { 0.5, 80.5, 160.0, 250.25, 319.5 })
        for (double py : { 0.5, 60.5, 120.0, 239.5 }) {
            Ray r = cam.generate_ray(px, py);
            REQUIRE(r.d.z > 0);
            double s  = (A - r.o.z) / r.d.z;
            dvec3 fdu = (P(px + h, py) - P(px - h, py)) / (2 * h);
            dvec3 fdv = (P(px, py + h) - P(px, py - h)) / (2 * h);
            for (dvec3 N : { dvec3(0, 0, -1), dvec3(0, 0, 1) }) {
                dvec3 dPdu, dPdv;
                gardner::hit_differentials(r, s, N, dPdu, dPdv);
                CHECK(rel_err(dPdu, fdu) < 1e-9);
                CHECK(rel_err(dPdv, fdv) < 1e-9);
                CHECK(std::fabs(dPdu.z) < 1e-9 * glm::length(dPdu));
                CHECK(std::fabs(dPdv.z) < 1e-9 * glm::length(dPdv));
            }
            ++tested;
        }
    CHECK(tested == 20);
}

TEST_CASE("hit_differentials on the sky plane match neighbouring pixels' hits "
          "(orthographic)",
          "[camera]")
{
    dvec3 fwd, up;
    Camera::orientation(-40, 25, 0, fwd, up);
    Camera cam     = ortho({ 0, 0, 0 }, fwd, up, 50, 64, 48);
    const double A = 300, h = 1e-2;
    auto P = [&](double px, double py) {
        Ray r = cam.generate_ray(px, py);
        return r.o + ((A - r.o.z) / r.d.z) * r.d;
    };
    for (double px : { 0.5, 31.0, 63.5 })
        for (double py : { 0.5, 24.0, 47.5 }) {
            Ray r    = cam.generate_ray(px, py);
            double s = (A - r.o.z) / r.d.z;
            dvec3 dPdu, dPdv;
            gardner::hit_differentials(r, s, { 0, 0, -1 }, dPdu, dPdv);
            CHECK(rel_err(dPdu, (P(px + h, py) - P(px - h, py)) / (2 * h))
                  < 1e-9);
            CHECK(rel_err(dPdv, (P(px, py + h) - P(px, py - h)) / (2 * h))
                  < 1e-9);
        }
}

TEST_CASE("hit_differentials on an ellipsoid match neighbouring pixels' hits "
          "to first order",
          "[camera]")
{
    const TestEllipsoid e({ 0, 50, 20 }, { 15, 8, 10 }, 35, 20);
    const double h    = 1e-3;
    auto check_camera = [&](const Camera& cam) {
        auto P = [&](double px, double py) {
            Ray r    = cam.generate_ray(px, py);
            double s = e.hit(r.o, r.d);
            REQUIRE(s > 0);
            return r.o + s * r.d;
        };
        int tested = 0;
        for (int j = 0; j < 12; ++j)
            for (int i = 0; i < 16; ++i) {
                double px = (i + 0.5) * cam.width() / 16.0;
                double py = (j + 0.5) * cam.height() / 12.0;
                Ray r     = cam.generate_ray(px, py);
                double impact;
                double s = e.hit(r.o, r.d, &impact);
                if (s <= 0 || impact < 0.1)
                    continue;  // a miss, or too close to the limb
                dvec3 N = glm::normalize(e.gradient(r.o + s * r.d));
                dvec3 dPdu, dPdv;
                gardner::hit_differentials(r, s, N, dPdu, dPdv);
                dvec3 fdu = (P(px + h, py) - P(px - h, py)) / (2 * h);
                dvec3 fdv = (P(px, py + h) - P(px, py - h)) / (2 * h);
                INFO("pixel " << px << "," << py);
                CHECK(rel_err(dPdu, fdu) < 1e-5);
                CHECK(rel_err(dPdv, fdv) < 1e-5);
                // Both lie in the tangent plane.
                CHECK(std::fabs(glm::dot(N, dPdu)) < 1e-12 * glm::length(dPdu));
                ++tested;
            }
        CHECK(tested >= 20);
    };
    check_camera(pinhole({ 3, 0, 2 }, dvec3(0, 50, 20) - dvec3(3, 0, 2),
                         { 0, 0, 1 }, 40, 160, 120));
    check_camera(
        ortho({ -20, 0, 15 }, { 0.4, 1, 0.1 }, { 0, 0, 1 }, 30, 160, 120));
}

TEST_CASE("orientation(): heading 0 looks north (+Y) with up +Z", "[camera]")
{
    dvec3 f, u;
    Camera::orientation(0, 0, 0, f, u);
    CHECK(glm::length(f - dvec3(0, 1, 0)) < 1e-15);
    CHECK(glm::length(u - dvec3(0, 0, 1)) < 1e-15);
}

TEST_CASE("orientation(): heading is a compass bearing", "[camera]")
{
    dvec3 f, u;
    Camera::orientation(90, 0, 0, f, u);
    CHECK(glm::length(f - dvec3(1, 0, 0)) < 1e-15);
    CHECK(glm::length(u - dvec3(0, 0, 1)) < 1e-15);
    Camera::orientation(180, 0, 0, f, u);
    CHECK(glm::length(f - dvec3(0, -1, 0)) < 1e-15);
    Camera::orientation(270, 0, 0, f, u);
    CHECK(glm::length(f - dvec3(-1, 0, 0)) < 1e-15);
    Camera::orientation(45, 0, 0, f, u);
    CHECK(glm::length(f - dvec3(std::sqrt(0.5), std::sqrt(0.5), 0)) < 1e-15);
}

TEST_CASE("orientation(): pitch > 0 looks up, pitch 90 looks at +Z", "[camera]")
{
    dvec3 f, u;
    Camera::orientation(0, 90, 0, f, u);
    CHECK(glm::length(f - dvec3(0, 0, 1)) < 1e-15);
    Camera::orientation(90, 30, 0, f, u);
    CHECK(glm::length(f - dvec3(std::cos(kPi / 6), 0, 0.5)) < 1e-15);
    // Up, with no roll, is +Z made orthogonal to forward: it leans back.
    CHECK(glm::length(u - dvec3(-0.5, 0, std::cos(kPi / 6))) < 1e-15);
    Camera::orientation(0, -20, 0, f, u);
    CHECK(f.z == Approx(-std::sin(20 * kPi / 180)));
}

TEST_CASE("orientation(): roll 90 turns up into the unrolled camera's right",
          "[camera]")
{
    dvec3 f, u;
    Camera::orientation(0, 0, 90, f, u);
    CHECK(glm::length(f - dvec3(0, 1, 0)) < 1e-15);
    CHECK(glm::length(u - dvec3(1, 0, 0)) < 1e-15);  // east
    // Roll 30: up tilts 30° from +Z towards the right (+X).
    Camera::orientation(0, 0, 30, f, u);
    CHECK(glm::length(u - dvec3(0.5, 0, std::cos(kPi / 6))) < 1e-15);
    // In general, against the right of a camera built with roll 0.
    for (double h : { -75.0, 10.0, 200.0 })
        for (double p : { -40.0, 0.0, 65.0 }) {
            dvec3 f0, u0, f90, u90;
            Camera::orientation(h, p, 0, f0, u0);
            Camera::orientation(h, p, 90, f90, u90);
            Camera cam = pinhole({ 0, 0, 0 }, f0, u0, 60, 4, 4);
            CHECK(glm::length(f90 - f0) < 1e-14);
            CHECK(glm::length(u90 - cam.right()) < 1e-14);
        }
}

TEST_CASE("orientation() returns an orthonormal pair", "[camera]")
{
    for (double h = -180; h <= 360; h += 37)
        for (double p = -89; p <= 89; p += 23)
            for (double r = -180; r <= 180; r += 41) {
                dvec3 f, u;
                Camera::orientation(h, p, r, f, u);
                CHECK(glm::length(f) == Approx(1).epsilon(1e-14));
                CHECK(glm::length(u) == Approx(1).epsilon(1e-14));
                CHECK(std::fabs(glm::dot(f, u)) < 1e-14);
                // A camera built from it keeps it exactly.
                Camera cam = pinhole({ 0, 0, 0 }, f, u, 60, 4, 4);
                CHECK(glm::length(cam.up() - u) < 1e-13);
            }
}

TEST_CASE("Camera refuses a field of view outside (0, 180)", "[camera]")
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (double vfov : { 0.0, 180.0, -10.0, 200.0, nan }) {
        std::string err;
        INFO("vfov " << vfov);
        CHECK_FALSE(
            gardner_test::take(Camera::pinhole({ 0, 0, 0 }, { 0, 1, 0 },
                                               { 0, 0, 1 }, vfov, 10, 10),
                               &err));
        CHECK_THAT(err, Contains("field of view", Catch::CaseSensitive::No));
        CHECK_FALSE(Camera::pinhole({ 0, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, vfov,
                                    10, 10));
    }
}

TEST_CASE("Camera refuses a zero or non-finite view direction", "[camera]")
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (dvec3 fwd : { dvec3(0, 0, 0), dvec3(nan, 1, 0), dvec3(inf, 0, 0) }) {
        std::string err;
        CHECK_FALSE(gardner_test::take(Camera::pinhole({ 0, 0, 0 }, fwd,
                                                       { 0, 0, 1 }, 60, 10, 10),
                                       &err));
        CHECK_THAT(err, Contains("view direction", Catch::CaseSensitive::No));
        err.clear();
        CHECK_FALSE(
            gardner_test::take(Camera::orthographic({ 0, 0, 0 }, fwd,
                                                    { 0, 0, 1 }, 1, 10, 10),
                               &err));
        CHECK_THAT(err, Contains("view direction", Catch::CaseSensitive::No));
    }
}

TEST_CASE("Camera refuses an up vector parallel to forward or zero", "[camera]")
{
    for (dvec3 up : { dvec3(0, 2, 0), dvec3(0, -1, 0), dvec3(0, 0, 0) }) {
        std::string err;
        CHECK_FALSE(gardner_test::take(Camera::pinhole({ 0, 0, 0 }, { 0, 1, 0 },
                                                       up, 60, 10, 10),
                                       &err));
        CHECK_THAT(err, Contains("up", Catch::CaseSensitive::No));
        CHECK_THAT(err, Contains("parallel", Catch::CaseSensitive::No));
        err.clear();
        CHECK_FALSE(
            gardner_test::take(Camera::orthographic({ 0, 0, 0 }, { 0, 1, 0 },
                                                    up, 1, 10, 10),
                               &err));
        CHECK_THAT(err, Contains("up", Catch::CaseSensitive::No));
    }
    // Straight up with the default up: refused, not a NaN camera.
    CHECK_FALSE(
        Camera::pinhole({ 0, 0, 0 }, { 0, 0, 1 }, { 0, 0, 1 }, 60, 10, 10));
}

TEST_CASE("Camera refuses a resolution below 1x1", "[camera]")
{
    for (auto wh :
         { std::pair<int, int>(0, 10), { 10, 0 }, { -1, 10 }, { 0, 0 } }) {
        std::string err;
        CHECK_FALSE(gardner_test::take(Camera::pinhole({ 0, 0, 0 }, { 0, 1, 0 },
                                                       { 0, 0, 1 }, 60,
                                                       wh.first, wh.second),
                                       &err));
        CHECK_THAT(err, Contains("resolution", Catch::CaseSensitive::No));
        err.clear();
        CHECK_FALSE(
            gardner_test::take(Camera::orthographic({ 0, 0, 0 }, { 0, 1, 0 },
                                                    { 0, 0, 1 }, 1, wh.first,
                                                    wh.second),
                               &err));
        CHECK_THAT(err, Contains("resolution", Catch::CaseSensitive::No));
    }
    CHECK(Camera::pinhole({ 0, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, 60, 1, 1));
}

TEST_CASE("Orthographic camera refuses a view height <= 0 or non-finite",
          "[camera]")
{
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (double vh : { 0.0, -1.0, inf, nan }) {
        std::string err;
        CHECK_FALSE(
            gardner_test::take(Camera::orthographic({ 0, 0, 0 }, { 0, 1, 0 },
                                                    { 0, 0, 1 }, vh, 10, 10),
                               &err));
        CHECK_THAT(err, Contains("view height", Catch::CaseSensitive::No));
    }
}
