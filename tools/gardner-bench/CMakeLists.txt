# gardner-bench: the plane view's speed against libnoise, in the same run.
# Its command line and cases are a static library, gardner_bench_tool,
# that main.cpp and the unit tests link; no other program does.
add_library(gardner_bench_tool STATIC command_line.cpp run.cpp)
target_compile_definitions(gardner_bench_tool PRIVATE
    GARDNER_BENCH_SCENE="${PROJECT_SOURCE_DIR}/tools/scenes/bench500.json")
# The scene library for the composite and scene_read rows, and the tools'
# command-line kit.
target_link_libraries(gardner_bench_tool PUBLIC gardner_scene gardner_tools)
# OpenImageIO proper: the plug-in rows read through ImageInput.
target_link_libraries(gardner_bench_tool PUBLIC gardner OpenImageIO::OpenImageIO
                      OpenImageIO::OpenImageIO_Util)
# libnoise (Debian's libnoise-dev) is the peer the benchmark measures
# against; without it the benchmark still runs its own cases.
find_path(LIBNOISE_INCLUDE_DIR libnoise/noise.h)
find_library(LIBNOISE_LIBRARY noise)
if(LIBNOISE_INCLUDE_DIR AND LIBNOISE_LIBRARY)
    target_compile_definitions(gardner_bench_tool PRIVATE GARDNER_HAVE_LIBNOISE)
    target_include_directories(gardner_bench_tool PRIVATE ${LIBNOISE_INCLUDE_DIR})
    target_link_libraries(gardner_bench_tool PUBLIC ${LIBNOISE_LIBRARY})
endif()

add_executable(gardner-bench main.cpp)
target_link_libraries(gardner-bench PRIVATE gardner_bench_tool)
install(TARGETS gardner-bench RUNTIME DESTINATION bin)
