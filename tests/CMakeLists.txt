# Unit tests (Catch2, one file per topic in unit/) and end-to-end tests
# (Python scripts in e2e/ that run the real oiiotool, iinfo and idiff on the
# built plug-in).  Every test is registered with CTest.

find_package(Catch2 2.13 CONFIG REQUIRED)
include(Catch)

file(GLOB GARDNER_UNIT_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(gardner_tests ${GARDNER_UNIT_SOURCES})
target_link_libraries(gardner_tests PRIVATE gardner_name gardner Catch2::Catch2
                      OpenImageIO::OpenImageIO)
# test_version.cpp compares gardner::version() with CMake's own.
target_compile_definitions(gardner_tests PRIVATE
    GARDNER_TEST_PROJECT_VERSION="${PROJECT_VERSION}")
catch_discover_tests(gardner_tests TEST_PREFIX "unit: "
                     PROPERTIES ENVIRONMENT "${GARDNER_OWN_SANITIZER_ENV}")

# Under GARDNER_SANITIZE the end-to-end tests run uninstrumented programs
# (python3, oiiotool, iinfo, idiff, maketx) that dlopen our instrumented
# plug-in: the ASan runtime must then be the first library loaded, so it is
# preloaded, and their own leaks (Python's, OpenImageIO's) are not ours to
# report.  Our own programs keep leak detection on: the unit tests and the
# texture client run directly, and composite_e2e.py gives gardner-composite
# GARDNER_OWN_ASAN_OPTIONS.  TSan is preloaded the same way.
set(GARDNER_E2E_SANITIZER_ENV)
set(GARDNER_OWN_SANITIZER_ENV)
if(GARDNER_SANITIZE)
    set(_lsan_supp ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/lsan.supp)
    set(_tsan_supp ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/tsan.supp)
    # new_delete_type_mismatch=0: OpenImageIO 2.4's TextureSystem::destroy()
    # (inside libOpenImageIO) deletes its 184-byte implementation through
    # the 1-byte interface type; ASan cannot suppress a report by library,
    # and every TextureSystem user (the client, gardner-aa) would abort.
    # detect_odr_violation=0: Debian's OpenImageIO and OpenColorIO both
    # carry copies of the same third-party globals (yaml-cpp, pystring).
    set(_asan_common "halt_on_error=1:detect_odr_violation=0:new_delete_type_mismatch=0")
    set(_own_asan "detect_leaks=1:${_asan_common}")
    set(_ubsan "print_stacktrace=1:halt_on_error=1")
    if(GARDNER_SANITIZE MATCHES "address")
        execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                        OUTPUT_VARIABLE _runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
        # libstdc++ too: python3 is a C program, and ASan's __cxa_throw
        # interceptor needs libstdc++ loaded when the runtime starts, or
        # the first C++ exception (in OpenImageIO's Python module) aborts.
        execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                        OUTPUT_VARIABLE _stdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
        list(APPEND GARDNER_E2E_SANITIZER_ENV
             "LD_PRELOAD=${_runtime}:${_stdcxx}"
             "ASAN_OPTIONS=detect_leaks=0:${_asan_common}"
             "GARDNER_OWN_ASAN_OPTIONS=${_own_asan}"
             "LSAN_OPTIONS=suppressions=${_lsan_supp}:print_suppressions=0"
             "UBSAN_OPTIONS=${_ubsan}")
        list(APPEND GARDNER_OWN_SANITIZER_ENV
             "ASAN_OPTIONS=${_own_asan}"
             "LSAN_OPTIONS=suppressions=${_lsan_supp}:print_suppressions=0"
             "UBSAN_OPTIONS=${_ubsan}")
    elseif(GARDNER_SANITIZE MATCHES "thread")
        execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libtsan.so
                        OUTPUT_VARIABLE _runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
        set(_tsan "halt_on_error=1:history_size=7:second_deadlock_stack=1:suppressions=${_tsan_supp}")
        list(APPEND GARDNER_E2E_SANITIZER_ENV "LD_PRELOAD=${_runtime}"
             "TSAN_OPTIONS=${_tsan}")
        list(APPEND GARDNER_OWN_SANITIZER_ENV "TSAN_OPTIONS=${_tsan}")
    endif()
endif()

# End-to-end: each tests/e2e/test_*.py is one CTest test, run by Debian's
# Python (which has numpy and OpenImageIO's bindings) against this build.
set(GARDNER_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python with numpy and OpenImageIO bindings, for end-to-end tests")
file(GLOB GARDNER_E2E_TESTS CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_*.py)
foreach(_script ${GARDNER_E2E_TESTS})
    get_filename_component(_name ${_script} NAME_WE)
    add_test(NAME "e2e: ${_name}"
             COMMAND ${GARDNER_PYTHON} ${_script}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set(_env "OIIO_LIBRARY_PATH=${PROJECT_BINARY_DIR}/plugins"
             "GARDNER_BUILD_DIR=${PROJECT_BINARY_DIR}"
             "GARDNER_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
             ${GARDNER_E2E_SANITIZER_ENV})
    # Exit 77: the test cannot run here (test_slurm_farm needs root to
    # start its private cluster), reported as skipped, not passed.
    set_tests_properties("e2e: ${_name}" PROPERTIES ENVIRONMENT "${_env}"
                         TIMEOUT 900 SKIP_RETURN_CODE 77)
endforeach()

# A C++ client of the plug-in through ImageCache and TextureSystem, from
# 8 threads.
add_executable(gardner_texture_client clients/texture_threads.cpp)
target_link_libraries(gardner_texture_client PRIVATE OpenImageIO::OpenImageIO)
add_test(NAME "client: texture_threads" COMMAND gardner_texture_client)
set(_env "OIIO_LIBRARY_PATH=${PROJECT_BINARY_DIR}/plugins"
         ${GARDNER_OWN_SANITIZER_ENV})
set_tests_properties("client: texture_threads" PROPERTIES ENVIRONMENT "${_env}"
                     TIMEOUT 900)
# The scene library, and the compositor's own parts
# (tools/gardner-composite) for its unit tests.
# The library's own unit tests read its internal JSON helpers too.
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(gardner_tests PRIVATE gardner_scene
                      nlohmann_json::nlohmann_json)
if(TARGET gardner_composite_tool)
    target_link_libraries(gardner_tests PRIVATE gardner_composite_tool)
endif()
# gardner-bench's and gardner-povray's command lines for their unit tests.
foreach(_tool gardner_bench_tool gardner_povray_tool)
    if(TARGET ${_tool})
        target_link_libraries(gardner_tests PRIVATE ${_tool})
    endif()
endforeach()
# gardner-aa's sources (tools/gardner-aa) for its unit tests.
if(TARGET gardner_aa_lib)
    target_link_libraries(gardner_tests PRIVATE gardner_aa_lib)
endif()

# The plug-in's read errors through ImageInput's native read calls.
add_executable(gardner_read_errors clients/read_errors.cpp)
target_link_libraries(gardner_read_errors PRIVATE OpenImageIO::OpenImageIO)
add_test(NAME "client: read_errors" COMMAND gardner_read_errors)
set_tests_properties("client: read_errors" PROPERTIES ENVIRONMENT "${_env}"
                     TIMEOUT 120)

# docs/keys.md's generator (test_keys_doc).
add_subdirectory(keys_doc)
