# Unit tests (Catch2, one file per topic in unit/) and end-to-end tests
# (Python scripts in e2e/ that run the real oiiotool, iinfo and idiff on the
# built plug-in).  Every test is registered with CTest.

find_package(Catch2 2.13 CONFIG REQUIRED)
include(Catch)

file(GLOB GARDNER_UNIT_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(gardner_tests ${GARDNER_UNIT_SOURCES}
               ${PROJECT_SOURCE_DIR}/plugin/gardner.imageio/gardnername.cpp)
target_include_directories(gardner_tests PRIVATE
                           ${PROJECT_SOURCE_DIR}/plugin/gardner.imageio)
target_link_libraries(gardner_tests PRIVATE gardner Catch2::Catch2
                      OpenImageIO::OpenImageIO)
catch_discover_tests(gardner_tests TEST_PREFIX "unit: ")

# End-to-end: each tests/e2e/test_*.py is one CTest test, run by Debian's
# Python (which has numpy and OpenImageIO's bindings) against this build.
set(GARDNER_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python with numpy and OpenImageIO bindings, for end-to-end tests")
file(GLOB GARDNER_E2E_TESTS CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_*.py)
foreach(_script ${GARDNER_E2E_TESTS})
    get_filename_component(_name ${_script} NAME_WE)
    add_test(NAME "e2e: ${_name}"
             COMMAND ${GARDNER_PYTHON} ${_script}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties("e2e: ${_name}" PROPERTIES
        ENVIRONMENT "OIIO_LIBRARY_PATH=${PROJECT_BINARY_DIR}/plugins;GARDNER_BUILD_DIR=${PROJECT_BINARY_DIR};GARDNER_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
        TIMEOUT 300)
endforeach()

# A C++ client of the plug-in through ImageCache and TextureSystem, from
# 8 threads.
add_executable(gardner_texture_client clients/texture_threads.cpp)
target_link_libraries(gardner_texture_client PRIVATE OpenImageIO::OpenImageIO)
add_test(NAME "client: texture_threads" COMMAND gardner_texture_client)
set_tests_properties("client: texture_threads" PROPERTIES
    ENVIRONMENT "OIIO_LIBRARY_PATH=${PROJECT_BINARY_DIR}/plugins"
    TIMEOUT 300)
# The compositor's sources (tools/gardner-composite) for its unit tests.
if(TARGET gardner_composite)
    target_link_libraries(gardner_tests PRIVATE gardner_composite)
endif()
