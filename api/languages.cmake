# The languages of the C API's module, examples and tests (issue 17), included from the top
# CMakeLists.txt (enable_language must run there, where every directory sees it): C for
# examples/c and the C tests of tests/capi; Fortran, when a compiler is found (setup.sh installs
# gfortran), for api/fortran's module and examples/fortran. ICETRAJ_HAVE_FORTRAN says which.
enable_language(C)
include(CheckLanguage)
# Not in clang builds (the fuzzers, ThreadSanitizer): their flags for every target
# (-fsanitize=fuzzer-no-link, -Wno-unknown-warning-option) are clang's, which gfortran refuses.
set(ICETRAJ_HAVE_FORTRAN OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT ICETRAJ_ENABLE_FUZZERS)
  check_language(Fortran)
  if(CMAKE_Fortran_COMPILER)
    enable_language(Fortran)
    set(ICETRAJ_HAVE_FORTRAN ON)
  endif()
endif()
if(NOT ICETRAJ_HAVE_FORTRAN)
  message(STATUS "icetraj: no Fortran compiler (or a clang build): api/fortran and examples/fortran not built")
endif()
