# gardner-aa: measures the texture's antialiasing (issue 6) against a
# brute-force supersampled reference, a 4x4-supersampled render and
# OpenImageIO's TextureSystem on a maketx texture.  plot.py draws the plot
# and the side-by-side horizon picture from its output folder.

add_executable(gardner-aa
    cleanup.cpp
    fft.cpp
    main.cpp
    measure.cpp
    options.cpp
    report.cpp
    sampling.cpp
    scenes.cpp
    shaders.cpp
)
target_link_libraries(gardner-aa PRIVATE gardner OpenImageIO::OpenImageIO)
find_package(Threads REQUIRED)
target_link_libraries(gardner-aa PRIVATE Threads::Threads)

install(TARGETS gardner-aa RUNTIME DESTINATION bin)
install(PROGRAMS plot.py DESTINATION share/gardner/aa)
install(FILES aa_table.py DESTINATION share/gardner/aa)
