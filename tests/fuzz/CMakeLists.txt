# Seeded mutation tests of every input kind (docs/fuzzing.md): the readers in-process, and the
# fast commands as a user runs them. The libFuzzer harness is built only with MAGLEV_BUILD_FUZZERS.
# The mutator and the checked readers, shared by the tests and the harnesses.
add_library(maglev_fuzz_support STATIC mutator.cc reader_checks.cc)
target_link_libraries(maglev_fuzz_support PUBLIC maglev::core maglev::reports PRIVATE maglev_warnings)
target_include_directories(maglev_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

maglev_add_test(test_fuzz reader_mutation_test.cc cli_mutation_test.cc LIBS maglev_fuzz_support)
add_dependencies(test_fuzz maglev)

# Fuzz harnesses of the TOML, CSV and JSON readers, run by hand (docs/fuzzing.md). With Clang,
# libFuzzer drives them (the libraries are instrumented by the top-level MAGLEV_BUILD_FUZZERS);
# otherwise the coverage-blind standalone driver.
if(MAGLEV_BUILD_FUZZERS)
  foreach(format toml csv json lvm mat)
    set(fuzzer maglev_fuzz_${format})
    add_executable(${fuzzer} reader_fuzzer.cc)
    target_link_libraries(${fuzzer} PRIVATE maglev_fuzz_support maglev_warnings)
    target_compile_definitions(${fuzzer} PRIVATE MAGLEV_FUZZ_FORMAT=${format})
    if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
    else()
      target_sources(${fuzzer} PRIVATE standalone_fuzz_driver.cc)
    endif()
  endforeach()
endif()
