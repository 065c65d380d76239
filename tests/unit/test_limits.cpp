// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// Limits: numbers at the edges of a double that each key accepts
/// one at a time but that break what is built from them, and the fuzzers'
/// findings kept as regression cases.

#include "gardner/params.h"
#include "gardner_name.h"
#include "test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace gardner;
using Catch::Matchers::Contains;

TEST_CASE("Limits: underflow is 'too small', overflow 'too large'",
          "[limits][params]")
{
    double v = 7;
    CHECK(parse_number("1e-400", v).message()
          == "is too small (below the smallest double)");
    CHECK(parse_number("-1e-400", v).message()
          == "is too small (below the smallest double)");
    CHECK(parse_number("1e400", v).message() == "is too large");
    CHECK(parse_number("-1e400", v).message() == "is too large");
    CHECK(v == 7);
    ModelParams p;
    CHECK_THAT(set_param(p, "fx", "1e-400").message(),
               Contains("key 'fx': '1e-400' is too small"));
}

TEST_CASE("Limits: a window whose side overflows is refused",
          "[limits][gardnername]")
{
    for (const char* bad : { "-1e308,0,1e308,1", "0,-1.7e308,1,1.7e308" }) {
        CAPTURE(bad);
        ImageRequest r;
        std::string error
            = parse_gardner_name(std::string("gardner:window=") + bad, r)
                  .message();
        CHECK_THAT(error, Contains("key 'window': '"));
        CHECK_THAT(error, Contains("is too large"));
        CHECK_THAT(error, Contains("finite sides"));
    }
    // Sides of 2e306 are finite, and so is every texture coordinate times
    // the highest frequency fx·lacunarity^(n-1) = 32: accepted.
    ImageRequest r;
    CHECK(parse_gardner_name("gardner:window=-1e306,0,1e306,1", r).message()
          == "");
    // Sides of 2e307 are finite too, but 1e307 · 32 is not: eq. 4's sines
    // would be of inf, so the window is refused (finish_request().message()).
    ImageRequest far;
    CHECK(parse_gardner_name("gardner:window=-1e307,0,1e307,1", far).message()
          == "key 'window': the texture coordinates (window, offset and "
             "wind·time, up to 1e+307) times the highest frequency "
             "fx·lacunarity^(n-1) (32) are not finite; expected a product "
             "below 1.8e308");
}

TEST_CASE("Limits: a sky plane at an infinite distance is refused",
          "[limits][gardnername]")
{
    ImageRequest r;
    std::string error
        = parse_gardner_name(
              "gardner:view=sky:altitude=1.5e308:camera_height=-1.5e308", r)
              .message();
    CHECK_THAT(error, Contains("key 'camera_height'"));
    CHECK_THAT(error, Contains("is not finite"));
    ImageRequest ok;
    CHECK(parse_gardner_name("gardner:view=sky:altitude=1e300", ok).message()
          == "");
}

TEST_CASE("Limits: tileable over a window too small to tile is refused",
          "[limits][gardnername]")
{
    ImageRequest r;
    std::string error
        = parse_gardner_name(
              "gardner:tileable=1:window=1e-308,1e-308,2e-308,2e-308", r)
              .message();
    CHECK_THAT(error, Contains("key 'tileable'"));
    CHECK_THAT(error, Contains("too small to tile"));
    ImageRequest ok;
    CHECK(parse_gardner_name("gardner:tileable=1:window=0,0,1e-6,1e-6", ok)
              .message()
          == "");
    CHECK(std::isfinite(ok.model.texture.fx));
}

TEST_CASE("Limits: res is range-checked before any byte count is formed",
          "[limits][gardnername]")
{
    // The largest image: 2^20 x 2^20 pixels x 7 channels x 4 bytes = 2^45
    // bytes, far inside 64 bits; one more pixel a side is refused.
    ImageRequest r;
    CHECK(parse_gardner_name(
              "gardner:res=1048576x1048576:channels=T,TR,A,I,R,G,B", r)
              .message()
          == "");
    for (const char* bad : { "1048577x1", "1x1048577", "0x1", "-1x1",
                             "4294967297x1", "99999999999999999999x1" }) {
        CAPTURE(bad);
        ImageRequest b;
        CHECK_THAT(
            parse_gardner_name(std::string("gardner:res=") + bad, b).message(),
            Contains("key 'res'"));
    }
    for (const char* bad : { "4097x64", "0x0", "64x-64" }) {
        CAPTURE(bad);
        ImageRequest b;
        CHECK_THAT(
            parse_gardner_name(std::string("gardner:tile=") + bad, b).message(),
            Contains("key 'tile'"));
    }
}



TEST_CASE("Limits: products of in-range values that overflow are refused",
          "[limits]")
{
    // fx and lacunarity are each in range, but term 16's frequency
    // fx·lacunarity^15 is not a finite double.
    gardner::TextureParams p;
    p.fx         = 1e300;
    p.lacunarity = 1e10;
    p.terms      = 16;
    std::string err;
    CHECK_FALSE(gardner_test::take(gardner::GardnerTexture::Create(p), &err));
    CHECK(err.find("key 'lacunarity'") != std::string::npos);
    CHECK(err.find("term 2's frequency") != std::string::npos);
    // The amplitudes' sum overflowing leaves no finite K.
    gardner::TextureParams q;
    q.c1 = 1e308;
    q.t0 = 1e308;
    CHECK_FALSE(gardner_test::take(gardner::GardnerTexture::Create(q), &err));
    CHECK(err.find("key 'c1'") != std::string::npos);
    // The largest products that stay finite are accepted.
    gardner::TextureParams r;
    r.fx         = 1e200;
    r.lacunarity = 1e6;
    r.terms      = 16;  // 1e200·1e90 = 1e290
    CHECK(gardner_test::take(gardner::GardnerTexture::Create(r), &err));
}
