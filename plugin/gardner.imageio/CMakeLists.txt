# gardner.imageio.so: found by OpenImageIO through OIIO_LIBRARY_PATH.
add_library(gardner.imageio MODULE gardnerinput.cpp gardnername.cpp)
set_target_properties(gardner.imageio PROPERTIES
    PREFIX ""
    OUTPUT_NAME "gardner.imageio"
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(gardner.imageio PRIVATE
    GARDNER_VERSION="${PROJECT_VERSION}")
target_link_libraries(gardner.imageio PRIVATE gardner OpenImageIO::OpenImageIO)
install(TARGETS gardner.imageio LIBRARY DESTINATION lib/OpenImageIO-plugins)
