# The names' parser (gardner_name.h), one static library for the plug-in,
# the unit tests and the fuzz target.  Position-independent, as the module
# links it; hidden, as the module exports only OpenImageIO's entry points.
add_library(gardner_name STATIC gardner_name.cpp)
target_include_directories(gardner_name PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gardner_name PUBLIC gardner
                      PRIVATE OpenImageIO::OpenImageIO_Util)
set_target_properties(gardner_name PROPERTIES
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)

# gardner.imageio.so: found by OpenImageIO through OIIO_LIBRARY_PATH.
add_library(gardner.imageio MODULE gardner_input.cpp)
set_target_properties(gardner.imageio PROPERTIES
    PREFIX ""
    OUTPUT_NAME "gardner.imageio"
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(gardner.imageio PRIVATE gardner_name gardner
                      OpenImageIO::OpenImageIO)
# The static libraries' symbols stay inside the module too, so a host that
# links another libgardner (or another plug-in's copy) binds to its own.
target_link_options(gardner.imageio PRIVATE "LINKER:--exclude-libs,ALL")

# Installed plug-ins: Debian's OpenImageIO 2.4 has no default plug-in folder
# (its plugin_searchpath is empty); it looks only in OIIO_LIBRARY_PATH and
# LD_LIBRARY_PATH.  So the install also writes the one line that points
# OIIO_LIBRARY_PATH at the plug-in, as a profile script that login shells
# read: /etc/profile.d/gardner.sh for the prefixes /usr and /usr/local,
# PREFIX/etc/profile.d/gardner.sh for any other (source it, or copy it).
set(GARDNER_PLUGIN_INSTALL_DIR lib/OpenImageIO-plugins)
install(TARGETS gardner.imageio
        LIBRARY DESTINATION ${GARDNER_PLUGIN_INSTALL_DIR})
option(GARDNER_INSTALL_PROFILE
       "Install the profile script that makes OpenImageIO find the plug-in" ON)
if(GARDNER_INSTALL_PROFILE)
    install(CODE "
        set(_prefix \"\${CMAKE_INSTALL_PREFIX}\")
        if(_prefix STREQUAL \"/usr\" OR _prefix STREQUAL \"/usr/local\")
            set(_profile_dir /etc/profile.d)
        else()
            set(_profile_dir \"\${_prefix}/etc/profile.d\")
        endif()
        set(_plugins \"\${_prefix}/${GARDNER_PLUGIN_INSTALL_DIR}\")
        set(_script \"\$ENV{DESTDIR}\${_profile_dir}/gardner.sh\")
        message(STATUS \"Installing: \${_script}\")
        file(WRITE \"\${_script}\"
\"# gardner: OpenImageIO's programs (oiiotool, iinfo, maketx, Python) find the
# gardner.imageio plug-in through OIIO_LIBRARY_PATH; Debian's OpenImageIO
# has no plug-in folder of its own.
case \\\":\\\${OIIO_LIBRARY_PATH-}:\\\" in
    *\\\":\${_plugins}:\\\"*) ;;
    *) export OIIO_LIBRARY_PATH=\\\"\${_plugins}\\\${OIIO_LIBRARY_PATH:+:\\\$OIIO_LIBRARY_PATH}\\\" ;;
esac
\")
    ")
endif()
