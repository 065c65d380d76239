# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

cmake_minimum_required(VERSION 3.20)
project(gardner VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Gardner's procedural clouds for OpenImageIO pipelines")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # lib/ is linked into a plug-in
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O3 lets g++ vectorise the bulk evaluator for the baseline x86-64 ISA;
# nothing here needs -march=native.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra)

option(GARDNER_BUILD_TESTS "Build the Catch2 and end-to-end tests" ON)

# Sanitizers for every target built here (the library, the plug-in, the
# programs and the tests), e.g. -DGARDNER_SANITIZE=address,undefined or
# =thread; see CMakePresets.json.  UBSan findings abort (no recovery) so that
# a test cannot pass while printing one.
set(GARDNER_SANITIZE "" CACHE STRING
    "Sanitizers to build with (-fsanitize=...), e.g. address,undefined or thread")
if(GARDNER_SANITIZE)
    add_compile_options(-fsanitize=${GARDNER_SANITIZE} -fno-omit-frame-pointer -g)
    add_link_options(-fsanitize=${GARDNER_SANITIZE})
    if(GARDNER_SANITIZE MATCHES "undefined")
        add_compile_options(-fno-sanitize-recover=undefined)
    endif()
endif()
# libFuzzer targets (tests/fuzz), clang only; never part of the default build.
# The code under test gets libFuzzer's coverage instrumentation too.
option(GARDNER_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(GARDNER_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenImageIO 2.4 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)

# Debian 12's OpenImageIO exports /usr/include/opencv4 among its include
# directories although libopenimageio-dev does not depend on OpenCV; CMake
# refuses imported targets with missing paths, so keep only those that exist.
foreach(_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    set(_existing)
    foreach(_dir IN LISTS _dirs)
        if(EXISTS "${_dir}")
            list(APPEND _existing "${_dir}")
        endif()
    endforeach()
    set_target_properties(${_target} PROPERTIES
                          INTERFACE_INCLUDE_DIRECTORIES "${_existing}")
endforeach()

add_subdirectory(lib)
add_subdirectory(plugin)
add_subdirectory(tools)

# The documents with their pictures, and the example preset files (the
# example scenes are installed with the compositor, gardner-povray's with
# it).
include(GNUInstallDirs)
file(GLOB GARDNER_DOCS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${GARDNER_DOCS} DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/images DESTINATION ${CMAKE_INSTALL_DOCDIR})
file(GLOB GARDNER_PRESETS CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/tools/presets/*.gardner)
install(FILES ${GARDNER_PRESETS} DESTINATION share/gardner/presets)

if(GARDNER_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(GARDNER_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "GARDNER_FUZZ needs clang (libFuzzer), e.g. "
                "-DCMAKE_CXX_COMPILER=clang++-14; this is ${CMAKE_CXX_COMPILER_ID}")
    endif()
    enable_testing()
    add_subdirectory(tests/fuzz)
endif()
