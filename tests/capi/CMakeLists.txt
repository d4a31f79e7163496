# The C API (api/icetraj.h) and its Fortran module (label capi): GoogleTest suites that call the C
# functions as a host would (tests/capi/*_test.cpp), the header compiled as C99, and the C and
# Fortran examples (examples/c, examples/fortran), built and run. These are ordinary ctests, so the
# ASan+UBSan stage of .ci/run runs them too.
file(GLOB _capi_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(capi_tests ${_capi_tests})
target_link_libraries(capi_tests PRIVATE icetraj::capi GTest::gtest_main icetraj_warnings icetraj_opt)
target_compile_definitions(capi_tests PRIVATE ICETRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ICETRAJ_BINARY_DIR="${PROJECT_BINARY_DIR}" ICETRAJ_BATCH_EXE="$<TARGET_FILE:icetraj-batch>")
add_dependencies(capi_tests icetraj-batch)  # (RunGivesTheSamplesIcetrajBatchWrites runs it)
gtest_discover_tests(capi_tests PROPERTIES LABELS capi ENVIRONMENT OMP_NUM_THREADS=2 DISCOVERY_TIMEOUT 60)

# icetraj.h is C99 with nothing else: compiled with -std=c99 -pedantic, every warning an error.
add_executable(capi_c99_header ${CMAKE_CURRENT_SOURCE_DIR}/c99_header.c)
set_target_properties(capi_c99_header PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(capi_c99_header PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(capi_c99_header PRIVATE icetraj::capi)
add_test(NAME capi_c99_header COMMAND capi_c99_header)
set_tests_properties(capi_c99_header PROPERTIES LABELS capi PASS_REGULAR_EXPRESSION "^icetraj ${PROJECT_VERSION}\n$")

# The examples: a toy host solver that owns its mesh, changes its air every step and advances
# fragments with it, checked against the closed form of each step (they exit non-zero otherwise).
add_executable(example_c_host_solver ${PROJECT_SOURCE_DIR}/examples/c/host_solver.c)
set_target_properties(example_c_host_solver PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(example_c_host_solver PRIVATE -Wall -Wextra -pedantic)
target_link_libraries(example_c_host_solver PRIVATE icetraj::capi m)
add_test(NAME capi_example_c COMMAND example_c_host_solver)
set_tests_properties(capi_example_c PROPERTIES LABELS capi)
# The README's examples, verbatim (examples/c/quickstart.c, examples/fortran/quickstart.f90), run
# from the source folder (their case path is cases/...).
add_executable(example_c_quickstart ${PROJECT_SOURCE_DIR}/examples/c/quickstart.c)
set_target_properties(example_c_quickstart PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(example_c_quickstart PRIVATE -Wall -Wextra -pedantic)
target_link_libraries(example_c_quickstart PRIVATE icetraj::capi)
add_test(NAME capi_quickstart_c COMMAND example_c_quickstart WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(capi_quickstart_c PROPERTIES LABELS capi PASS_REGULAR_EXPRESSION "P\\(engine_inlet\\) = 0\\.[0-9]+")
if(ICETRAJ_HAVE_FORTRAN)
  add_executable(example_fortran_host_solver ${PROJECT_SOURCE_DIR}/examples/fortran/host_solver.f90)
  target_compile_options(example_fortran_host_solver PRIVATE -std=f2003 -Wall -Wextra -pedantic)
  target_link_libraries(example_fortran_host_solver PRIVATE icetraj::fortran)
  add_test(NAME capi_example_fortran COMMAND example_fortran_host_solver)
  set_tests_properties(capi_example_fortran PROPERTIES LABELS capi)
  add_executable(example_fortran_quickstart ${PROJECT_SOURCE_DIR}/examples/fortran/quickstart.f90)
  target_compile_options(example_fortran_quickstart PRIVATE -std=f2003 -Wall -Wextra -pedantic)
  target_link_libraries(example_fortran_quickstart PRIVATE icetraj::fortran)
  add_test(NAME capi_quickstart_fortran COMMAND example_fortran_quickstart WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(capi_quickstart_fortran PROPERTIES LABELS capi
                       PASS_REGULAR_EXPRESSION "P\\(engine_inlet\\) = 0\\.[0-9]+")
  if(ICETRAJ_SANITIZE MATCHES "address")
    # libgfortran copies a format string with strndup(format, its length): a Fortran string has no
    # NUL, and ASan's strict_string_checks (.ci/run's ASAN_OPTIONS) reads past it in the interceptor,
    # a report in libgfortran, not here. The example runs with every other check.
    set_tests_properties(capi_example_fortran capi_quickstart_fortran PROPERTIES ENVIRONMENT
                         "ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:strict_string_checks=0")
  endif()
endif()
