# Man pages, made at build time from each program's --help by help2man
# (Debian's help2man): NAME, SYNOPSIS (the Usage: lines), DESCRIPTION, the
# options and EXAMPLES (the Examples: paragraph every --help ends with,
# its command lines unfilled by examples.cmake).
# One target per program, man-PROGRAM, part of ALL; installed to
# share/man/man1.  test_man_pages checks them.
include(GNUInstallDirs)
find_program(GARDNER_HELP2MAN help2man)
if(NOT GARDNER_HELP2MAN)
    message(WARNING "help2man not found: no man pages "
            "(apt-get install help2man; tools/quickstart.sh installs it)")
    return()
endif()

# A sanitizer build's programs answer --help here as under its tests: no
# leak report, no ODR check (Debian's OpenImageIO and OpenColorIO carry
# copies of the same globals; tests/CMakeLists.txt has the reasons).
set(_run)
if(GARDNER_SANITIZE)
    set(_run ${CMAKE_COMMAND} -E env
        "ASAN_OPTIONS=detect_leaks=0:detect_odr_violation=0:new_delete_type_mismatch=0")
endif()

# gardner_man_page(NAME WHAT PROGRAM [DEPENDS...]): NAME.1 from PROGRAM
# --help, WHAT its one-line description.
function(gardner_man_page name what program)
    set(_page ${CMAKE_CURRENT_BINARY_DIR}/${name}.1)
    add_custom_command(OUTPUT ${_page}
        COMMAND ${_run} ${GARDNER_HELP2MAN} --no-info --no-discard-stderr
                --section=1 --version-string=${PROJECT_VERSION}
                "--name=${what}" --output=${_page} ${program}
        COMMAND ${CMAKE_COMMAND} -DPAGE=${_page}
                -P ${CMAKE_CURRENT_SOURCE_DIR}/examples.cmake
        DEPENDS ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/examples.cmake
        COMMENT "Man page ${name}.1 from ${name} --help"
        VERBATIM)
    add_custom_target(man-${name} ALL DEPENDS ${_page})
    install(FILES ${_page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endfunction()

gardner_man_page(gardner-composite
    "render Gardner cloud scenes into OpenEXR and display images"
    $<TARGET_FILE:gardner-composite> gardner-composite)
gardner_man_page(gardner-aa
    "measure the antialiasing of the Gardner cloud texture"
    $<TARGET_FILE:gardner-aa> gardner-aa)
gardner_man_page(gardner-bench
    "time the Gardner plane view against the other paths and libnoise"
    $<TARGET_FILE:gardner-bench> gardner-bench)
gardner_man_page(gardner-povray
    "write a Gardner scene's ellipsoids as POV-Ray media"
    $<TARGET_FILE:gardner-povray> gardner-povray)
gardner_man_page(gardner-slurm
    "render a gardner-composite sequence on a Slurm cluster"
    ${PROJECT_SOURCE_DIR}/tools/gardner-slurm
    ${PROJECT_SOURCE_DIR}/tools/gardner-slurm)
