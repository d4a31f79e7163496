cmake_minimum_required(VERSION 3.21)
project(icetraj VERSION 0.2.0 LANGUAGES CXX)
include(api/languages.cmake)  # C, and Fortran when found: the C API's module, examples and tests (issue 17)

option(ICETRAJ_ENABLE_TESTS "Build GoogleTest suites" ON)
option(ICETRAJ_ENABLE_BENCHMARKS "Build Google Benchmark binaries" ON)
# Measured on the 2-vCPU AVX-512 EPYC of development: -march=native alone prefers 256-bit vectors; 512-bit was worth 1.47x.
option(ICETRAJ_ENABLE_FLOWGEN "Build the geometry, gmsh meshing and potential-flow solver (libgmsh-dev, libsuitesparse-dev)" ON)
option(ICETRAJ_NATIVE_ARCH "Compile for this machine (-march=native -mprefer-vector-width=512)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(embree 3 REQUIRED)  # Debian: embree-3.13.5, imported target `embree`
find_package(CLI11 CONFIG QUIET)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# Shared warning and optimisation flags (cf. pbrt_warnings / pbrt_opt).
add_library(icetraj_warnings INTERFACE)
target_compile_options(icetraj_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local)
# -Wno-psabi: built without AVX (ICETRAJ_NATIVE_ARCH=OFF), GCC and clang note that functions taking
# or returning 4-wide vectors (mesh/detail/packed_test.hpp) pass them differently from an AVX build.
# Those are inline helpers inside one library, never called across its boundary.
target_compile_options(icetraj_warnings INTERFACE -Wno-psabi)
add_library(icetraj_opt INTERFACE)
# -fno-math-errno lets sqrt vectorise without fast-math; -fno-trapping-math lets
# the vectoriser if-convert guarded divisions (we never trap FP exceptions). Results stay IEEE.
target_compile_options(icetraj_opt INTERFACE -fno-math-errno -fno-trapping-math)
if(ICETRAJ_NATIVE_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native -mprefer-vector-width=512" ICETRAJ_HAS_NATIVE)
  if(ICETRAJ_HAS_NATIVE)
    target_compile_options(icetraj_opt INTERFACE -march=native -mprefer-vector-width=512)
  endif()
  # AMD tunings split unaligned 256-bit loads and stores in two; our columns are contiguous and
  # mostly aligned, so whole-vector accesses are faster.
  check_cxx_compiler_flag("-mno-avx256-split-unaligned-load -mno-avx256-split-unaligned-store" ICETRAJ_HAS_NOSPLIT)
  if(ICETRAJ_HAS_NOSPLIT)
    target_compile_options(icetraj_opt INTERFACE -mno-avx256-split-unaligned-load -mno-avx256-split-unaligned-store)
  endif()
endif()

include(cmake/package.cmake)  # shared, versioned libraries and their install paths (issue 17)
include(cmake/mpi.cmake)  # optional MPI build (ICETRAJ_ENABLE_MPI, off by default)
include(cmake/sanitizers.cmake)  # ICETRAJ_SANITIZE=address,undefined | thread; ICETRAJ_ENABLE_FUZZERS (issue 6)
add_subdirectory(kernel)
add_subdirectory(mesh)
add_subdirectory(io)
if(ICETRAJ_ENABLE_FLOWGEN)
  add_subdirectory(flowgen)
endif()
add_subdirectory(api)  # the C API (icetraj.h) and, with gfortran, its Fortran module
icetraj_package_library(icetraj_capi capi)  # installed as icetraj::capi (cmake/package.cmake)
if(TARGET icetraj_fortran)
  icetraj_package_library(icetraj_fortran fortran)  # and its Fortran module as icetraj::fortran
endif()
add_subdirectory(tools)
add_subdirectory(python)  # the Python module icetraj (ICETRAJ_ENABLE_PYTHON: on when pybind11 and /usr/bin/python3 with numpy are found)
if(ICETRAJ_ENABLE_FUZZERS)
  add_subdirectory(tests/fuzz)  # libFuzzer targets (clang; cmake/sanitizers.cmake)
endif()

if(ICETRAJ_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ICETRAJ_ENABLE_BENCHMARKS)
  add_subdirectory(bench)
endif()
include(cmake/install.cmake)  # cmake --install: libraries, headers, programs, cases, docs, CMake and pkg-config files
