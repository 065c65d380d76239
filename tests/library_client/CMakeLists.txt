# A program outside the project that uses the installed libraries, as a
# renderer would: find_package(gardner), then gardner::scene (the scene
# library, shared, which brings gardner::gardner) or, with
# -DGARDNER_CLIENT_STATIC=ON, gardner::scene_static (and
# gardner::gardner_static).  Built by
# tests/e2e/test_library_install.py against an installed tree; docs/api.md
# quotes the marked region.
cmake_minimum_required(VERSION 3.20)
project(gardner_library_client LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
option(GARDNER_CLIENT_STATIC "Link gardner::gardner_static" OFF)
# [api.md cmake]
find_package(gardner 0.1 CONFIG REQUIRED)
add_executable(client client.cpp)
if(GARDNER_CLIENT_STATIC)
    target_link_libraries(client PRIVATE gardner::scene_static)
else()
    target_link_libraries(client PRIVATE gardner::scene)
endif()
# [api.md end]
