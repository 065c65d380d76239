// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

/// \file
/// A client of the plug-in: OpenImageIO's ImageCache and TextureSystem read
/// one Gardner texture from 8 threads at once, at every MIP level, and get
/// exactly what a direct read of each level gives.  The cache is kept small
/// so that tiles are evicted and the file is reopened under load.
///
///   gardner_texture_client   (OIIO_LIBRARY_PATH must reach the plug-in)

#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

using namespace OIIO;

namespace {

int g_passed = 0, g_failed = 0;

void
check(bool ok, const std::string& what)
{
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
    (ok ? g_passed : g_failed)++;
}

/// Every level of `name` read directly through the plug-in.
std::vector<std::vector<float>>
read_levels(const std::string& name, std::vector<ImageSpec>& specs)
{
    std::vector<std::vector<float>> levels;
    auto in = ImageInput::open(name);
    if (!in)
        return levels;
    for (int m = 0; in->seek_subimage(0, m); ++m) {
        ImageSpec s = in->spec();
        std::vector<float> pixels(s.image_pixels() * s.nchannels);
        in->read_image(0, m, 0, s.nchannels, TypeFloat, pixels.data());
        levels.push_back(std::move(pixels));
        specs.push_back(s);
    }
    return levels;
}

/// A small deterministic generator, one per thread.
struct Lcg {
    uint64_t state;
    uint32_t next()
    {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return uint32_t(state >> 33);
    }
    float unit() { return (next() & 0xffffff) / float(0x1000000); }
};

}  // namespace



int
main()
{
    const std::string name = "gardner:res=512x256:tile=64x64:mip=1"
                             ":seed=3:channels=T,TR";
    std::vector<ImageSpec> specs;
    auto levels = read_levels(name, specs);
    check(levels.size() == 10, "the direct read sees 10 MIP levels (512x256 "
                               "to 1x1), got "
                                   + std::to_string(levels.size()));
    if (levels.empty()) {
        std::printf("%s\n", OIIO::geterror().c_str());
        std::printf("%d passed, %d failed\n", g_passed, g_failed + 1);
        return 1;
    }
    const int nlevels = int(levels.size());

    // ImageCache: 8 threads, random tiles of random levels.
    ImageCache* ic = ImageCache::create(false);
    ic->attribute("max_memory_MB", 1.0f);  // force eviction and reopening
    ic->attribute("max_open_files", 1);
    std::atomic<int> mismatches { 0 }, failures { 0 };
    {
        std::vector<std::thread> pool;
        for (int t = 0; t < 8; ++t)
            pool.emplace_back([&, t] {
                Lcg rng { uint64_t(t) * 7919 + 1 };
                for (int k = 0; k < 300; ++k) {
                    int m              = int(rng.next() % nlevels);
                    const ImageSpec& s = specs[m];
                    int x0             = int(rng.next() % s.width);
                    int y0             = int(rng.next() % s.height);
                    int x1 = std::min(s.width, x0 + 1 + int(rng.next() % 80));
                    int y1 = std::min(s.height, y0 + 1 + int(rng.next() % 80));
                    std::vector<float> got(size_t(x1 - x0) * (y1 - y0) * 2);
                    if (!ic->get_pixels(ustring(name), 0, m, x0, x1, y0, y1, 0,
                                        1, TypeFloat, got.data())) {
                        failures++;
                        continue;
                    }
                    for (int y = y0; y < y1; ++y)
                        for (int x = x0; x < x1; ++x)
                            for (int c = 0; c < 2; ++c) {
                                float want
                                    = levels[m]
                                            [(size_t(y) * s.width + x) * 2 + c];
                                float have
                                    = got[(size_t(y - y0) * (x1 - x0) + (x - x0))
                                              * 2
                                          + c];
                                if (std::memcmp(&want, &have, sizeof(float)))
                                    mismatches++;
                            }
                }
            });
        for (auto& th : pool)
            th.join();
    }
    check(failures == 0, "ImageCache::get_pixels from 8 threads never fails ("
                             + std::to_string(failures) + " failures; "
                             + ic->geterror() + ")");
    check(mismatches == 0,
          "ImageCache pixels from 8 threads equal the direct read of each "
          "level bit for bit ("
              + std::to_string(mismatches) + " mismatches)");
    ImageCache::destroy(ic);

    // TextureSystem: the same lookups from 1 thread and from 8 threads give
    // the same bits; closest-texel lookups without MIP-mapping return
    // level 0's texels.
    const int nlookups = 4000;
    auto lookups       = [&](TextureSystem* ts, int thread, int nthreads,
                       std::vector<float>& out) {
        Lcg rng { 12345 };
        TextureOpt opt;
        opt.swrap = opt.twrap = TextureOpt::WrapClamp;
        for (int k = 0; k < nlookups; ++k) {
            float s = rng.unit(), t = rng.unit();
            // Derivatives from one texel to the whole image: every level.
            float d = std::exp2(-9.0f * rng.unit());
            if (k % nthreads != thread)
                continue;
            float res[2] = { -1, -1 };
            if (!ts->texture(ustring(name), opt, s, t, d, 0, 0, d, 2, res))
                failures++;
            out[2 * k]     = res[0];
            out[2 * k + 1] = res[1];
        }
    };
    failures = 0;
    std::vector<float> serial(2 * nlookups), parallel(2 * nlookups);
    {
        TextureSystem* ts = TextureSystem::create(false);
        lookups(ts, 0, 1, serial);
        TextureSystem::destroy(ts);
    }
    {
        TextureSystem* ts = TextureSystem::create(false);
        ts->attribute("max_memory_MB", 1.0f);
        std::vector<std::thread> pool;
        for (int t = 0; t < 8; ++t)
            pool.emplace_back([&, t] { lookups(ts, t, 8, parallel); });
        for (auto& th : pool)
            th.join();
        TextureSystem::destroy(ts);
    }
    check(failures == 0, "TextureSystem lookups never fail ("
                             + std::to_string(failures) + " failures)");
    check(std::memcmp(serial.data(), parallel.data(),
                      serial.size() * sizeof(float))
              == 0,
          "TextureSystem lookups at every derivative scale: 8 threads give "
          "the bits of 1 thread");

    {
        TextureSystem* ts = TextureSystem::create(false);
        TextureOpt opt;
        opt.mipmode    = TextureOpt::MipModeNoMIP;
        opt.interpmode = TextureOpt::InterpClosest;
        int bad        = 0;
        for (int y = 3; y < 256; y += 37)
            for (int x = 5; x < 512; x += 41) {
                float res[2];
                float s = (x + 0.5f) / 512, t = (y + 0.5f) / 256;
                ts->texture(ustring(name), opt, s, t, 0, 0, 0, 0, 2, res);
                const float* want = &levels[0][(size_t(y) * 512 + x) * 2];
                if (res[0] != want[0] || res[1] != want[1])
                    ++bad;
            }
        check(bad == 0, "closest-texel lookups return the level-0 texels ("
                            + std::to_string(bad) + " differ)");
        TextureSystem::destroy(ts);
    }

    std::printf("%d passed, %d failed\n", g_passed, g_failed);
    return g_failed ? 1 : 0;
}
