# gardner-bench: the plane view's speed against libnoise, in the same run.
add_executable(gardner-bench main.cpp)
target_compile_definitions(gardner-bench PRIVATE
    GARDNER_BENCH_SCENE="${PROJECT_SOURCE_DIR}/tools/scenes/bench500.json")
# The compositor's render (its library) for the composite rows, and the
# tools' shared usage_error().
target_link_libraries(gardner-bench PRIVATE gardner_scene gardner_tools)
# OpenImageIO proper: the plug-in rows read through ImageInput.
target_link_libraries(gardner-bench PRIVATE gardner OpenImageIO::OpenImageIO
                      OpenImageIO::OpenImageIO_Util)
# libnoise (Debian's libnoise-dev) is the peer the benchmark measures
# against; without it the benchmark still runs its own cases.
find_path(LIBNOISE_INCLUDE_DIR libnoise/noise.h)
find_library(LIBNOISE_LIBRARY noise)
if(LIBNOISE_INCLUDE_DIR AND LIBNOISE_LIBRARY)
    target_compile_definitions(gardner-bench PRIVATE GARDNER_HAVE_LIBNOISE)
    target_include_directories(gardner-bench PRIVATE ${LIBNOISE_INCLUDE_DIR})
    target_link_libraries(gardner-bench PRIVATE ${LIBNOISE_LIBRARY})
endif()
install(TARGETS gardner-bench RUNTIME DESTINATION bin)
