# gardner-aa: measures the texture's antialiasing against a brute-force
# supersampled reference, a 4x4-supersampled render and OpenImageIO's
# TextureSystem on a maketx texture.  plot.py draws the plot and the
# side-by-side horizon picture from its output folder.  The sources but
# main.cpp are a static library, gardner_aa_lib, for the unit tests.

add_library(gardner_aa_lib STATIC
    cleanup.cpp
    fft.cpp
    measure.cpp
    options.cpp
    report.cpp
    run.cpp
    sampling.cpp
    setups.cpp
    shaders.cpp
    suite.cpp
)
target_include_directories(gardner_aa_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gardner_aa_lib PUBLIC gardner_scene gardner_tools
                      OpenImageIO::OpenImageIO)

add_executable(gardner-aa main.cpp)
target_link_libraries(gardner-aa PRIVATE gardner_aa_lib)

install(TARGETS gardner-aa RUNTIME DESTINATION bin)
install(PROGRAMS plot.py DESTINATION share/gardner/aa)
install(FILES aa_table.py DESTINATION share/gardner/aa)
