cmake_minimum_required(VERSION 3.25)
project(maglev VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Identify and control magnetic-levitation rigs from lab data")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MAGLEV_BUILD_TESTS "Build the gtest suites" ${PROJECT_IS_TOP_LEVEL})
option(MAGLEV_BUILD_BENCH "Build the benchmarks in bench/" ${PROJECT_IS_TOP_LEVEL})
option(MAGLEV_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Sanitized builds (scripts/test.sh --sanitize, build-sanitize/): every target, so that a report
# in the libraries' inline code (Eigen, toml++, Ceres templates) is caught too. Any UB report
# aborts (-fno-sanitize-recover); the frame pointer keeps the stack traces whole.
if(MAGLEV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Test time limits [s], scaled for a sanitized build (ASan and UBSan run the suite 3-5x slower).
if(MAGLEV_SANITIZE)
  set(MAGLEV_TEST_TIME_SCALE 5)
else()
  set(MAGLEV_TEST_TIME_SCALE 1)
endif()
option(MAGLEV_BUILD_FUZZERS "Build the reader fuzz harnesses of tests/fuzz (docs/fuzzing.md)" OFF)
if(MAGLEV_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link)  # libFuzzer's coverage of the readers
endif()

# All six named dependencies come from Debian 12 packages with CMake configs.
# BLAS and LAPACK through their Debian alternatives (libblas.so.3, liblapack.so.3), whichever
# implementation provides them. Debian's Ceres package (and FindBLAS, which its SuiteSparse search
# calls, when ATLAS is installed) names ATLAS's internal libraries libf77blas and libatlas too;
# linked, they would pin the Debian package's Depends to libatlas3-base.
set(BLA_VENDOR Generic)
find_package(Ceres 2.1 REQUIRED)
get_target_property(MAGLEV_CERES_LIBS Ceres::ceres INTERFACE_LINK_LIBRARIES)
list(FILTER MAGLEV_CERES_LIBS EXCLUDE REGEX "/lib(f77blas|atlas)\\.so$")
set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${MAGLEV_CERES_LIBS}")
find_package(NLopt REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
# MATLAB .mat traces (src/io/mat_file.cc): libmatio (v4, v5 and v7.3 through HDF5), by pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)

include(GNUInstallDirs)

# The Python module `maglev` (python/, docs/python.md): built whenever pybind11 is found,
# unless -DMAGLEV_PYTHON=OFF. Without pybind11 the rest builds as before.
option(MAGLEV_PYTHON "Build the Python module maglev (pybind11) if pybind11 is found" ON)
set(MAGLEV_PYTHON_BUILT OFF)
if(MAGLEV_PYTHON AND MAGLEV_SANITIZE)
  # /usr/bin/python3 is not built with AddressSanitizer, so it cannot load an instrumented module.
  message(STATUS "maglev: Python bindings skipped: a sanitized build (MAGLEV_SANITIZE)")
elseif(MAGLEV_PYTHON)
  # The module is for the Debian python3 with python3-numpy (setup.sh), not an interpreter that
  # happens to come first in PATH (pyenv); -DPython3_EXECUTABLE=... chooses another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND AND Python3_FOUND)
    set(MAGLEV_PYTHON_BUILT ON)
    message(STATUS "maglev: Python bindings: module maglev in ${PROJECT_BINARY_DIR}/python (Python ${Python3_VERSION})")
  else()
    message(STATUS "maglev: Python bindings skipped: pybind11 not found (Debian: pybind11-dev python3-pybind11)")
  endif()
else()
  message(STATUS "maglev: Python bindings skipped: MAGLEV_PYTHON is OFF")
endif()

# Warnings for the project's own targets only.
add_library(maglev_warnings INTERFACE)
target_compile_options(maglev_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)

add_subdirectory(src)
# The libraries built on maglev::core; each joins the build once it has sources.
foreach(lib identify design reports)
  file(GLOB lib_sources ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/*.cc)
  if(lib_sources)
    add_subdirectory(${lib})
  endif()
endforeach()
add_subdirectory(cli)
include(cmake/MaglevInstall.cmake)  # cmake --install: libraries, public headers, maglevConfig.cmake
include(cmake/MaglevPackage.cmake)  # cpack -G DEB

if(MAGLEV_PYTHON_BUILT)
  add_subdirectory(python)
endif()

if(MAGLEV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MAGLEV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
