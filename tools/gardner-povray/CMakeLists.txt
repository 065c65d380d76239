# gardner-povray: a scene's ellipsoids as a POV-Ray scene of scattering
# media, the physically based reference of docs/look.md.  Built on the
# compositor's scene reader, so that it exports exactly what is rendered.
add_executable(gardner-povray main.cpp)
target_link_libraries(gardner-povray PRIVATE gardner_scene gardner_tools
                      OpenImageIO::OpenImageIO)
install(TARGETS gardner-povray RUNTIME DESTINATION bin)
install(DIRECTORY scenes/ DESTINATION share/gardner/povray/scenes
        FILES_MATCHING PATTERN "*.json")
