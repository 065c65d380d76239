# gardner-composite: the compositor (scene file -> multi-layer EXR and
# display-referred images, colour through OpenColorIO).  The sources are a
# static library, gardner_composite, so that the unit tests can link them.

# Debian 12 installs OpenColorIOConfig.cmake directly in /usr/share/cmake,
# a folder CMake does not search by itself.
find_package(OpenColorIO CONFIG REQUIRED PATHS /usr/share/cmake)
# ... and its targets then compute their prefix as "/": point the include
# directory at the headers that are really there.
find_path(GARDNER_OCIO_INCLUDE_DIR OpenColorIO/OpenColorIO.h REQUIRED)
set_target_properties(OpenColorIO::OpenColorIO PROPERTIES
                      INTERFACE_INCLUDE_DIRECTORIES "${GARDNER_OCIO_INCLUDE_DIR}")
find_package(nlohmann_json CONFIG REQUIRED)
# The EXR is written with OpenEXR itself (see exr.h); OpenImageIO's config
# already requires it.
find_package(OpenEXR CONFIG REQUIRED)

# The shipped OCIO config and the default scene are compiled in, so the
# program works from any folder; they are also installed as files.
set(_ocio_config ${PROJECT_SOURCE_DIR}/tools/ocio/config.ocio)
set(_default_scene ${PROJECT_SOURCE_DIR}/tools/scenes/default.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${_ocio_config} ${_default_scene})
file(READ ${_ocio_config} GARDNER_OCIO_CONFIG_TEXT)
file(READ ${_default_scene} GARDNER_DEFAULT_SCENE_TEXT)
configure_file(embedded.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp @ONLY)

add_library(gardner_composite STATIC
    animation.cpp
    background.cpp
    cloud_layers.cpp
    color.cpp
    command_line.cpp
    exr.cpp
    frame.cpp
    json_reader.cpp
    output.cpp
    parts.cpp
    render.cpp
    run.cpp
    scene.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp
)
target_include_directories(gardner_composite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gardner_composite PUBLIC gardner gardner_tools
                      OpenImageIO::OpenImageIO
                      OpenColorIO::OpenColorIO OpenEXR::OpenEXR
                      nlohmann_json::nlohmann_json)

add_executable(gardner-composite main.cpp)
target_link_libraries(gardner-composite PRIVATE gardner_composite)

install(TARGETS gardner-composite RUNTIME DESTINATION bin)
install(FILES ${_ocio_config} DESTINATION share/gardner/ocio)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/scenes/ DESTINATION share/gardner/scenes
        FILES_MATCHING PATTERN "*.json")
