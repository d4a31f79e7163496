# Sanitizer and fuzzing builds (issue 6), included from the top CMakeLists.txt before any target.
#
#   -DICETRAJ_SANITIZE=address,undefined   AddressSanitizer + UndefinedBehaviorSanitizer (gcc or clang)
#   -DICETRAJ_SANITIZE=thread              ThreadSanitizer (clang with libomp, see below)
#   -DICETRAJ_ENABLE_FUZZERS=ON            libFuzzer targets in tests/fuzz/ (clang only; combine with
#                                          ICETRAJ_SANITIZE=address,undefined)
#
# The flags apply to every target of the project (libraries, tests, tools), not to the system
# libraries they link (yaml-cpp, Embree, HDF5/CGNS, libgomp). UBSan is made fatal
# (-fno-sanitize-recover) so that a report fails the test that triggered it. Run the tests with
#   ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1
# so that a report ends the process with SIGABRT, which the program-level tests (tests/cli/,
# tests/bad_inputs/) count as a crash rather than as a refused input.
#
# ThreadSanitizer and OpenMP: GCC's libgomp is not built with TSan, so its barriers and task
# queues are invisible to TSan and every parallel region reports false races; a TSan build
# therefore needs clang, whose libomp (libomp-14-dev) is annotated for TSan
# (CC=clang-14 CXX=clang++-14 -DICETRAJ_SANITIZE=thread). Run with
#   TSAN_OPTIONS="ignore_noninstrumented_modules=1 suppressions=$PWD/tests/tsan.supp" OMP_NUM_THREADS=2
# (tests/tsan.supp: Embree's BVH build calls our bounds callback on TBB threads, which TSan cannot
# see synchronise). kernel_tests, mesh_tests, io_tests and a 2-thread icetraj-batch campaign pass
# with no report; .ci/run does not run this build (time), the README says how.
set(ICETRAJ_SANITIZE "" CACHE STRING "Sanitizers for every target: address,undefined | thread | empty (none)")
option(ICETRAJ_ENABLE_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang)" OFF)

if(ICETRAJ_SANITIZE)
  string(REPLACE "," ";" _icetraj_san "${ICETRAJ_SANITIZE}")
  foreach(s IN LISTS _icetraj_san)
    if(NOT s MATCHES "^(address|undefined|thread|leak)$")
      message(FATAL_ERROR "ICETRAJ_SANITIZE: unknown sanitizer '${s}' (address, undefined, thread, leak)")
    endif()
  endforeach()
  if("thread" IN_LIST _icetraj_san AND ("address" IN_LIST _icetraj_san OR "leak" IN_LIST _icetraj_san))
    message(FATAL_ERROR "ICETRAJ_SANITIZE: thread cannot be combined with address or leak")
  endif()
  if("thread" IN_LIST _icetraj_san AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(WARNING "ICETRAJ_SANITIZE=thread with GCC: libgomp is not instrumented, expect false reports in every "
                    "OpenMP region; configure with CXX=clang++-14 (libomp) instead")
  endif()
  set(_icetraj_san_flags -fsanitize=${ICETRAJ_SANITIZE} -fno-omit-frame-pointer -g)
  if("undefined" IN_LIST _icetraj_san)
    list(APPEND _icetraj_san_flags -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${_icetraj_san_flags})
  add_link_options(-fsanitize=${ICETRAJ_SANITIZE})
  message(STATUS "icetraj: sanitizers ${ICETRAJ_SANITIZE}")
endif()

if(ICETRAJ_ENABLE_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ICETRAJ_ENABLE_FUZZERS needs clang (libFuzzer): CXX=clang++-14 cmake ...")
  endif()
  # Coverage instrumentation for the libraries; the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The shared warning flags are GCC's (-Wshadow=local); clang (fuzz and TSan builds) does not know
# some of them and would say so for every file.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-Wno-unknown-warning-option)
endif()
