# The model (docs/model.md): no knowledge of plug-ins, files or command lines.
#
# Built once, as position-independent objects, into two libraries:
#   gardner         static, which the plug-in and the programs link;
#   gardner_shared  libgardner.so.MAJOR, for other programs.
# Both are installed with the public headers, a CMake package
# (find_package(gardner) gives gardner::gardner, the shared library, and
# gardner::gardner_static) and a pkg-config file (gardner.pc).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GARDNER_LIB_SOURCES
    gardner/camera.cpp
    gardner/cluster.cpp
    gardner/keys.cpp
    gardner/keyvalues.cpp
    gardner/limb.cpp
    gardner/params.cpp
    gardner/planeview.cpp
    gardner/presets.cpp
    gardner/quadric.cpp
    gardner/shading.cpp
    gardner/skyview.cpp
    gardner/texture.cpp
    gardner/texture_packet.cpp
)
add_library(gardner_objects OBJECT ${GARDNER_LIB_SOURCES})
# The packet evaluator's and the plane view's AVX2 and AVX-512 builds may
# have FMA, which g++ would contract a*b + c into in C++ (any -std): they
# must round as the plain path does, which keeps every product too (with
# -march=native as well).  RayRows must round as Camera::generate_ray(),
# whose sums it splits, and the sky view's packets as render_plain().
set_source_files_properties(gardner/camera.cpp gardner/planeview.cpp
                            gardner/skyview.cpp gardner/texture.cpp
                            gardner/texture_packet.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(gardner_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gardner_objects PUBLIC glm::glm)

add_library(gardner STATIC $<TARGET_OBJECTS:gardner_objects>)
add_library(gardner_shared SHARED $<TARGET_OBJECTS:gardner_objects>)
set_target_properties(gardner PROPERTIES EXPORT_NAME gardner_static)
set_target_properties(gardner_shared PROPERTIES
    OUTPUT_NAME gardner
    EXPORT_NAME gardner
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR})
foreach(_lib gardner gardner_shared)
    target_include_directories(${_lib} PUBLIC
        $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${_lib} PUBLIC glm::glm)
endforeach()

install(TARGETS gardner gardner_shared EXPORT gardnerTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY gardner DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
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
")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gardner.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
