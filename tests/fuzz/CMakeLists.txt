# libFuzzer targets (clang only, GARDNER_FUZZ=ON; see CMakePresets.json's
# `fuzz` preset): the plug-in's name and preset parser, and the compositor's
# scene parser.  Each is also a CTest test that replays its seed corpus
# (corpus/<target>/, where every finding is kept as a regression input)
# without fuzzing; .ci/run fuzzes each for a bounded time.

foreach(_target gardner_name scene)
    add_executable(fuzz_${_target} fuzz_${_target}.cpp)
    target_link_options(fuzz_${_target} PRIVATE -fsanitize=fuzzer)
    add_test(NAME "fuzz: ${_target} corpus"
             COMMAND fuzz_${_target} -runs=0 -timeout=10 -rss_limit_mb=2048
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_target})
    set_tests_properties("fuzz: ${_target} corpus" PROPERTIES
        ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:halt_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"
        TIMEOUT 300)
endforeach()
target_link_libraries(fuzz_gardner_name PRIVATE gardner_name)
target_link_libraries(fuzz_scene PRIVATE gardner_scene)
