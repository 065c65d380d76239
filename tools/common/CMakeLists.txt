# gardner_tools: what the programs share (progress, fatal errors, the
# command-line kit), as a small static library.  Headers are included as
# "common/progress.h".

add_library(gardner_tools STATIC
    progress.cpp
    program.cpp
)
target_include_directories(gardner_tools PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(gardner_tools PUBLIC gardner_scene OpenImageIO::OpenImageIO_Util)
