// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

#pragma once

// What several unit tests share: a deterministic input stream and a
// texture built or the test stopped with the library's message.

#include "gardner/texture.h"

#include <catch2/catch.hpp>

#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace gardner_test {

/// A SplitMix64 stream for deterministic test inputs.
struct TestRng {
    uint64_t state;
    explicit TestRng(uint64_t s)
        : state(s)
    {
    }
    uint64_t next()
    {
        uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z          = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z          = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    double uniform(double lo, double hi)
    {
        return lo + (hi - lo) * (double(next() >> 11) / 9007199254740992.0);
    }
    glm::dvec3 unit_vector()
    {
        while (true) {
            glm::dvec3 v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
            double l = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
            if (l > 0.1 && l <= 1)
                return v / l;
        }
    }
};

/// The texture of `p`, or the test fails with Create()'s message.
inline gardner::GardnerTexture
make(const gardner::TextureParams& p)
{
    auto tex = gardner::GardnerTexture::Create(p);
    INFO(tex.status().message());
    REQUIRE(tex);
    return *tex;
}

/// The value of `e` as an optional, its message into `*error` (when
/// given): for tests that check a failure's words.
template<class T>
std::optional<T>
take(gardner::Expected<T>&& e, std::string* error = nullptr)
{
    if (error)
        *error = e.status().message();
    if (!e)
        return std::nullopt;
    return std::move(*e);
}

/// The same for a factory of unique_ptr: null on failure.
template<class T>
std::unique_ptr<T>
take(gardner::Expected<std::unique_ptr<T>>&& e, std::string* error = nullptr)
{
    if (error)
        *error = e.status().message();
    return e ? std::move(*e) : nullptr;
}

}  // namespace gardner_test
