# gardner-povray: a scene's ellipsoids as a POV-Ray scene of scattering
# media, the physically based reference of docs/look.md.  Built on the
# scene library's reader, so that it exports exactly what is rendered.
# Its command line and writer are a static library, gardner_povray_tool,
# that main.cpp and the unit tests link; no other program does.
add_library(gardner_povray_tool STATIC command_line.cpp run.cpp)
target_link_libraries(gardner_povray_tool PUBLIC gardner_scene gardner_tools
                      OpenImageIO::OpenImageIO)
add_executable(gardner-povray main.cpp)
target_link_libraries(gardner-povray PRIVATE gardner_povray_tool)
install(TARGETS gardner-povray RUNTIME DESTINATION bin)
install(DIRECTORY scenes/ DESTINATION share/gardner/povray/scenes
        FILES_MATCHING PATTERN "*.json")
