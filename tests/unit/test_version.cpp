// Copyright Contributors to the gardner project.
// SPDX-License-Identifier: Apache-2.0

// gardner::version() (lib/gardner/version.h) is CMake's project(VERSION),
// which the build passes here as GARDNER_TEST_PROJECT_VERSION.

#include "gardner/version.h"

#include <catch2/catch.hpp>

#include <string>

TEST_CASE("version() is CMake's project(VERSION)", "[version]")
{
    CHECK(std::string(gardner::version()) == GARDNER_TEST_PROJECT_VERSION);
    CHECK(std::to_string(gardner::version_major()) + "."
              + std::to_string(gardner::version_minor()) + "."
              + std::to_string(gardner::version_patch())
          == GARDNER_TEST_PROJECT_VERSION);
}
