# Two libraries, each built once as position-independent objects into a
# static and a shared library:
#   the model (docs/model.md, gardner/*.h): no knowledge of plug-ins, files
#     or command lines;
#     gardner         static, which the plug-in and the programs link;
#     gardner_shared  libgardner.so.MAJOR, for other programs;
#   the scene (gardner/scene/*.h): the JSON scene, its cloud layers and
#     keyframes, the renderer and the planning of a frame's parts, on the
#     model and OpenImageIO (parallel_for, Filesystem);
#     gardner_scene         static, which the programs link;
#     gardner_scene_shared  libgardner_scene.so.MAJOR.
# All are installed with the public headers, a CMake package
# (find_package(gardner) gives gardner::gardner and gardner::scene, the
# shared libraries, and gardner::gardner_static and gardner::scene_static)
# and a pkg-config file (gardner.pc, gardner-scene.pc).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# gardner_library(STATIC SHARED OBJECTS OUTPUT_NAME STATIC_EXPORT
#                 SHARED_EXPORT STATIC_LINK <libs> SHARED_LINK <libs>):
# the static and the shared library of one set of position-independent
# objects, the shared one libOUTPUT_NAME.so.MAJOR, both exported under
# their EXPORT names and finding the headers in the build and installed.
function(gardner_library static shared objects output static_export
         shared_export)
    cmake_parse_arguments(ARG "" "" "STATIC_LINK;SHARED_LINK" ${ARGN})
    add_library(${static} STATIC $<TARGET_OBJECTS:${objects}>)
    add_library(${shared} SHARED $<TARGET_OBJECTS:${objects}>)
    set_target_properties(${static} PROPERTIES EXPORT_NAME ${static_export})
    set_target_properties(${shared} PROPERTIES
        OUTPUT_NAME ${output}
        EXPORT_NAME ${shared_export}
        VERSION ${PROJECT_VERSION}
        SOVERSION ${PROJECT_VERSION_MAJOR})
    foreach(_lib ${static} ${shared})
        target_include_directories(${_lib} PUBLIC
            $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    endforeach()
    target_link_libraries(${static} PUBLIC ${ARG_STATIC_LINK})
    target_link_libraries(${shared} PUBLIC ${ARG_SHARED_LINK})
endfunction()

set(GARDNER_LIB_SOURCES
    gardner/camera.cpp
    gardner/cluster.cpp
    gardner/keys.cpp
    gardner/key_values.cpp
    gardner/limb.cpp
    gardner/params.cpp
    gardner/plane_view.cpp
    gardner/presets.cpp
    gardner/quadric.cpp
    gardner/shading.cpp
    gardner/sky_view.cpp
    gardner/texture.cpp
    gardner/texture_packet.cpp
    gardner/texture_sidebands.cpp
)
# gardner::version() (version.h): CMake's project(VERSION), the one place
# the version is written.
configure_file(gardner/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
               @ONLY)
list(APPEND GARDNER_LIB_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(gardner_objects OBJECT ${GARDNER_LIB_SOURCES})
# The packet evaluator's and the plane view's AVX2 and AVX-512 builds may
# have FMA, which g++ would contract a*b + c into in C++ (any -std): they
# must round as the plain path does, which keeps every product too (with
# -march=native as well).  RayRows must round as Camera::generate_ray(),
# whose sums it splits, and the sky view's packets as render_plain().
set_source_files_properties(gardner/camera.cpp gardner/plane_view.cpp
                            gardner/sky_view.cpp gardner/texture.cpp
                            gardner/texture_packet.cpp
                            gardner/texture_sidebands.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(gardner_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gardner_objects PUBLIC glm::glm)

gardner_library(gardner gardner_shared gardner_objects gardner gardner_static
                gardner STATIC_LINK glm::glm SHARED_LINK glm::glm)

# The scene library.  nlohmann's JSON is its private business: no public
# header includes it (json_reader.h, keyframes.h and cloud_layers.h are
# not installed).
find_package(nlohmann_json CONFIG REQUIRED)
set(_default_scene ${PROJECT_SOURCE_DIR}/tools/scenes/default.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_default_scene})
file(READ ${_default_scene} GARDNER_DEFAULT_SCENE_TEXT)
configure_file(gardner/scene/default_scene.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp @ONLY)
add_library(gardner_scene_objects OBJECT
    gardner/scene/cloud_layers.cpp
    gardner/scene/geometry.cpp
    gardner/scene/json_reader.cpp
    gardner/scene/keyframes.cpp
    gardner/scene/parts.cpp
    gardner/scene/render.cpp
    gardner/scene/render_rows.cpp
    gardner/scene/scene.cpp
    gardner/scene/scene_keys.cpp
    gardner/scene/sequence.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp
)
target_link_libraries(gardner_scene_objects PUBLIC gardner_objects
                      OpenImageIO::OpenImageIO PRIVATE nlohmann_json::nlohmann_json)
set(GARDNER_SCENE_HEADERS
    gardner/scene/geometry.h
    gardner/scene/parts.h
    gardner/scene/render.h
    gardner/scene/scene.h
    gardner/scene/sequence.h
)
gardner_library(gardner_scene gardner_scene_shared gardner_scene_objects
                gardner_scene scene_static scene
                STATIC_LINK gardner OpenImageIO::OpenImageIO
                SHARED_LINK gardner_shared OpenImageIO::OpenImageIO)
add_library(gardner::scene ALIAS gardner_scene)

install(TARGETS gardner gardner_shared gardner_scene gardner_scene_shared
        EXPORT gardnerTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY gardner DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" PATTERN scene EXCLUDE)
install(FILES ${GARDNER_SCENE_HEADERS}
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gardner/scene)
set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/gardner)
install(EXPORT gardnerTargets NAMESPACE gardner:: DESTINATION ${_cmake_dir})
configure_package_config_file(gardnerConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/gardnerConfig.cmake
    INSTALL_DESTINATION ${_cmake_dir})
write_basic_package_version_file(
    ${CMAKE_CURRENT_BINARY_DIR}/gardnerConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gardnerConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/gardnerConfigVersion.cmake
        DESTINATION ${_cmake_dir})
# pkg-config: written at install time, when the prefix of
# `cmake --install --prefix` is known.
install(CODE "
    set(_prefix \"\${CMAKE_INSTALL_PREFIX}\")
    set(CMAKE_INSTALL_LIBDIR \"${CMAKE_INSTALL_LIBDIR}\")
    set(CMAKE_INSTALL_INCLUDEDIR \"${CMAKE_INSTALL_INCLUDEDIR}\")
    set(PROJECT_DESCRIPTION \"${PROJECT_DESCRIPTION}\")
    set(PROJECT_VERSION \"${PROJECT_VERSION}\")
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/gardner.pc.in
                   ${CMAKE_CURRENT_BINARY_DIR}/gardner.pc @ONLY)
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/gardner-scene.pc.in
                   ${CMAKE_CURRENT_BINARY_DIR}/gardner-scene.pc @ONLY)
")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gardner.pc
              ${CMAKE_CURRENT_BINARY_DIR}/gardner-scene.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
