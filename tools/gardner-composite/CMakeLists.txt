# gardner-composite: the compositor (scene file -> multi-layer EXR and
# display-referred images, colour through OpenColorIO), a front end to the
# scene library (lib/gardner/scene).  Its own parts (command line, frames,
# plates, colour, outputs) are a static library, gardner_composite_tool,
# that main.cpp and the compositor's unit tests link; no other program
# does (tests/e2e/test_layering.py).

# Debian 12 installs OpenColorIOConfig.cmake directly in /usr/share/cmake,
# a folder CMake does not search by itself.
find_package(OpenColorIO CONFIG REQUIRED PATHS /usr/share/cmake)
# ... and its targets then compute their prefix as "/": point the include
# directory at the headers that are really there.
find_path(GARDNER_OCIO_INCLUDE_DIR OpenColorIO/OpenColorIO.h REQUIRED)
set_target_properties(OpenColorIO::OpenColorIO PROPERTIES
                      INTERFACE_INCLUDE_DIRECTORIES "${GARDNER_OCIO_INCLUDE_DIR}")
# The EXR is written with OpenEXR itself (see exr.h); OpenImageIO's config
# already requires it.
find_package(OpenEXR CONFIG REQUIRED)

# The shipped OCIO config is compiled in, so the program works from any
# folder (the default scene is the scene library's); both are also
# installed as files.
set(_ocio_config ${PROJECT_SOURCE_DIR}/tools/ocio/config.ocio)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_ocio_config})
file(READ ${_ocio_config} GARDNER_OCIO_CONFIG_TEXT)
configure_file(embedded.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp @ONLY)

add_library(gardner_composite_tool STATIC
    background.cpp
    color.cpp
    command_line.cpp
    exr.cpp
    frame.cpp
    output.cpp
    run.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp
)
target_include_directories(gardner_composite_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gardner_composite_tool PUBLIC gardner_scene gardner_tools
                      OpenImageIO::OpenImageIO
                      OpenColorIO::OpenColorIO OpenEXR::OpenEXR)

add_executable(gardner-composite main.cpp)
target_link_libraries(gardner-composite PRIVATE gardner_composite_tool)

install(TARGETS gardner-composite RUNTIME DESTINATION bin)
install(FILES ${_ocio_config} DESTINATION share/gardner/ocio)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/scenes/ DESTINATION share/gardner/scenes
        FILES_MATCHING PATTERN "*.json")
