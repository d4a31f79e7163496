find_package(GTest REQUIRED)
include(GoogleTest)
# One GoogleTest executable per library; each folder's *_test.cpp are picked up.
set(_libs kernel mesh io)
if(ICETRAJ_ENABLE_FLOWGEN)
  list(APPEND _libs flowgen)
endif()
foreach(lib ${_libs})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/*_test.cpp)
  if(_srcs)
    add_executable(${lib}_tests ${_srcs})
    target_link_libraries(${lib}_tests PRIVATE icetraj::${lib} icetraj::io icetraj_io_json GTest::gtest_main icetraj_warnings icetraj_opt)
    target_compile_definitions(${lib}_tests PRIVATE
      ICETRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ICETRAJ_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${lib}_tests PROPERTIES ENVIRONMENT OMP_NUM_THREADS=2 DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# ============================================================================================
# Program-level tests (tests/cli/, cases/smoke/, docs/embedding_example.cpp): they run the real
# icetraj-batch. Labels: smoke (cases/smoke/*.yaml against their .expect files), determinism
# (byte-identical samples.csv across --threads and --batch-size), cli (--help, --version and
# refused inputs: tests/cli/bad/*.yaml), docs (the README's embedding example).
# ============================================================================================
add_executable(icetraj_smoke_check ${CMAKE_CURRENT_SOURCE_DIR}/cli/smoke_check.cpp)
target_compile_features(icetraj_smoke_check PRIVATE cxx_std_20)
# summary.json and samples.csv read with icetraj's own JSON and CSV readers (io/common).
target_link_libraries(icetraj_smoke_check PRIVATE icetraj::io_common icetraj_io_json icetraj_warnings)

set(ICETRAJ_SMOKE_DIR ${PROJECT_SOURCE_DIR}/cases/smoke)
set(ICETRAJ_SMOKE_OUT ${PROJECT_BINARY_DIR}/smoke)

# icetraj_smoke_test(NAME CASE [ARGS "..."] [FIXTURE f] [DIR d]): runs d/CASE.yaml (d: cases/smoke)
# with --quiet --no-plots --out <build>/smoke/NAME [ARGS], then checks d/CASE.expect.
function(icetraj_smoke_test name case)
  cmake_parse_arguments(S "" "ARGS;FIXTURE;DIR" "" ${ARGN})
  if(NOT S_DIR)
    set(S_DIR ${ICETRAJ_SMOKE_DIR})
  endif()
  add_test(NAME smoke_${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:icetraj-batch> -DCHECKER=$<TARGET_FILE:icetraj_smoke_check>
                   -DCASE=${S_DIR}/${case}.yaml -DEXPECT=${S_DIR}/${case}.expect
                   -DOUT=${ICETRAJ_SMOKE_OUT}/${name} "-DARGS=${S_ARGS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_smoke.cmake
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(smoke_${name} PROPERTIES LABELS smoke TIMEOUT 120)
  if(S_FIXTURE)
    set_tests_properties(smoke_${name} PROPERTIES FIXTURES_SETUP ${S_FIXTURE})
  endif()
endfunction()

file(GLOB _smoke_cases CONFIGURE_DEPENDS ${ICETRAJ_SMOKE_DIR}/*.yaml)
foreach(f ${_smoke_cases})
  get_filename_component(n ${f} NAME_WE)
  icetraj_smoke_test(${n} ${n})
endforeach()

# The same Monte Carlo with 1 and 2 threads, and with 64 and 1024 lanes per thread: samples.csv
# (and footprint.csv) must be byte-identical (docs/case_files.md: whatever the thread or process count).
# plate_2d_mc in uniform flow; mesh_6dof_mc in a mesh flowfield, whose lanes share the vectors
# of its lane cache (a lane's bits must not depend on the lanes beside it).
foreach(mc plate_2d_mc mesh_6dof_mc)
  icetraj_smoke_test(${mc}_threads1 ${mc} ARGS "--threads 1 --batch-size 16" FIXTURE ${mc}_threads)
  icetraj_smoke_test(${mc}_threads2 ${mc} ARGS "--threads 2 --batch-size 16" FIXTURE ${mc}_threads)
  icetraj_smoke_test(${mc}_batch64 ${mc} ARGS "--threads 2 --batch-size 64" FIXTURE ${mc}_batch_size)
  icetraj_smoke_test(${mc}_batch1024 ${mc} ARGS "--threads 2 --batch-size 1024" FIXTURE ${mc}_batch_size)
  foreach(pair "threads;threads1;threads2" "batch_size;batch64;batch1024")
    list(GET pair 0 what)
    list(GET pair 1 a)
    list(GET pair 2 b)
    foreach(file samples footprint)
      set(t determinism_${what}_${file}_csv)
      if(NOT mc STREQUAL plate_2d_mc)
        set(t determinism_${mc}_${what}_${file}_csv)
      endif()
      add_test(NAME ${t} COMMAND ${CMAKE_COMMAND} -E compare_files ${ICETRAJ_SMOKE_OUT}/${mc}_${a}/${file}.csv
                                 ${ICETRAJ_SMOKE_OUT}/${mc}_${b}/${file}.csv)
      set_tests_properties(${t} PROPERTIES LABELS "smoke;determinism" FIXTURES_REQUIRED ${mc}_${what})
    endforeach()
  endforeach()
endforeach()

# --help and --version.
add_test(NAME cli_help COMMAND icetraj-batch --help)
set_tests_properties(cli_help PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "Usage: .*icetraj-batch.*case.*--samples.*--threads.*--out.*--no-plots.*--batch-size")
add_test(NAME cli_version COMMAND icetraj-batch --version)
set_tests_properties(cli_version PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "^icetraj-batch ${PROJECT_VERSION}\n$")

# Broken case files: one test each (tests/cli/run_bad.cmake says what passes).
set(ICETRAJ_CLI_OUT ${PROJECT_BINARY_DIR}/cli)
function(icetraj_bad_test name)
  cmake_parse_arguments(B "STRICT" "CASE;ARGS;EXPECT" "" ${ARGN})
  set(defs -DEXE=$<TARGET_FILE:icetraj-batch> -DOUT=${ICETRAJ_CLI_OUT}/${name} "-DARGS=${B_ARGS}")
  if(B_CASE)
    list(APPEND defs -DCASE=${B_CASE})
  else()
    list(APPEND defs "-DEXPECT=${B_EXPECT}")
  endif()
  if(B_STRICT)
    list(APPEND defs -DSTRICT=ON)
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_bad.cmake
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT 150)
endfunction()

file(GLOB _bad_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad/*.yaml)
foreach(f ${_bad_cases})
  get_filename_component(n ${f} NAME_WE)
  icetraj_bad_test(cli_bad_${n} CASE ${f})
  # What docs/case_files.md asks of the message but the program does not print yet ("# expect-todo:"):
  # a disabled *_strict test per file (ctest lists it as not run); enable it once fixed.
  file(STRINGS ${f} _todo REGEX "^# expect-todo: ")
  if(_todo)
    icetraj_bad_test(cli_bad_${n}_strict CASE ${f} STRICT)
    set_tests_properties(cli_bad_${n}_strict PROPERTIES DISABLED TRUE)
  endif()
endforeach()

# Bad command lines (no case file problem): refused with a message, never a crash.
set(_ok_case ${ICETRAJ_SMOKE_DIR}/vacuum_3dof.yaml)
icetraj_bad_test(cli_no_arguments EXPECT "case is required")
icetraj_bad_test(cli_missing_case_file ARGS "${CMAKE_CURRENT_SOURCE_DIR}/cli/bad/no_such_case.yaml"
                 EXPECT "cannot open case file|no_such_case.yaml")
icetraj_bad_test(cli_case_is_a_folder ARGS "${CMAKE_CURRENT_SOURCE_DIR}/cli/bad" EXPECT "is a folder, not a case file")
icetraj_bad_test(cli_unknown_option ARGS "${_ok_case} --frobnicate" EXPECT "--frobnicate")
icetraj_bad_test(cli_two_case_files ARGS "${_ok_case} ${_ok_case}" EXPECT "not expected")
icetraj_bad_test(cli_threads_negative ARGS "${_ok_case} --threads -1" EXPECT "--threads")
icetraj_bad_test(cli_threads_not_a_number ARGS "${_ok_case} --threads abc" EXPECT "--threads")
icetraj_bad_test(cli_samples_zero ARGS "${_ok_case} --samples 0" EXPECT "--samples")
icetraj_bad_test(cli_batch_size_zero ARGS "${_ok_case} --batch-size 0" EXPECT "--batch-size")
icetraj_bad_test(cli_out_unwritable ARGS "${_ok_case} --quiet --no-plots --out /proc/forbidden" EXPECT "/proc/forbidden")
file(WRITE ${ICETRAJ_CLI_OUT}/not_a_folder.txt "a file where --out wants a folder\n")
icetraj_bad_test(cli_out_is_a_file ARGS "${_ok_case} --quiet --no-plots --out ${ICETRAJ_CLI_OUT}/not_a_folder.txt"
                 EXPECT "not_a_folder.txt")
# Refused command lines that once crashed or were accepted:
# --threads 100000 died with SIGSEGV inside libgomp's GOMP_parallel.
icetraj_bad_test(cli_threads_huge ARGS "${_ok_case} --quiet --no-plots --out ${ICETRAJ_CLI_OUT}/threads_huge_out --threads 100000"
                 EXPECT "--threads")
# --seed -5 was accepted (wrapped to 2^64 - 5) instead of refused.
icetraj_bad_test(cli_seed_negative ARGS "${_ok_case} --quiet --no-plots --out ${ICETRAJ_CLI_OUT}/seed_negative_out --seed -5"
                 EXPECT "--seed")

# The README's library example (docs/embedding_example.cpp) must compile and run.
add_executable(docs_embedding_example ${PROJECT_SOURCE_DIR}/docs/embedding_example.cpp)
target_link_libraries(docs_embedding_example PRIVATE icetraj::kernel icetraj_warnings)
add_test(NAME docs_embedding_example COMMAND docs_embedding_example)
set_tests_properties(docs_embedding_example PROPERTIES LABELS docs PASS_REGULAR_EXPRESSION "^crossed after [0-9]+ steps")
include(${CMAKE_CURRENT_LIST_DIR}/mpi.cmake)
add_subdirectory(bad_inputs)  # the bad-input corpus (label bad_inputs)
add_subdirectory(faults)      # kill and --resume (label faults)
add_subdirectory(capi)        # the C API, its Fortran module and their examples (label capi)

# Flowfields made on first use (flowfield.generate; flowgen): a coarse airfoil and a coarse iced
# wing are generated afresh (the data folder is emptied first), then flown through.
if(TARGET icetraj::flowgen)
  set(ICETRAJ_FLOWGEN_CASES ${PROJECT_BINARY_DIR}/flowgen_cases)
  set(ICETRAJ_FLOWGEN_DATA ${ICETRAJ_FLOWGEN_CASES}/data)
  foreach(n airfoil_coarse wing_coarse_mc)
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/flowgen_cases/${n}.yaml.in ${ICETRAJ_FLOWGEN_CASES}/${n}.yaml @ONLY)
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/flowgen_cases/${n}.expect ${ICETRAJ_FLOWGEN_CASES}/${n}.expect COPYONLY)
  endforeach()
  add_test(NAME flowgen_clean_data COMMAND ${CMAKE_COMMAND} -E rm -rf ${ICETRAJ_FLOWGEN_DATA})
  set_tests_properties(flowgen_clean_data PROPERTIES FIXTURES_SETUP flowgen_data LABELS "smoke;flowgen")
  foreach(n airfoil_coarse wing_coarse_mc)
    icetraj_smoke_test(generated_${n} ${n} DIR ${ICETRAJ_FLOWGEN_CASES})
    set_tests_properties(smoke_generated_${n} PROPERTIES FIXTURES_REQUIRED flowgen_data LABELS "smoke;flowgen" TIMEOUT 300)
  endforeach()
endif()

# The installed package as its consumers meet it (label install): cmake --install into a temporary
# prefix, then tests/downstream/ built against it with find_package(icetraj) and with pkg-config,
# and the installed programs run (tests/downstream/run_downstream.cmake).
if(NOT CMAKE_C_COMPILER)
  find_program(ICETRAJ_DOWNSTREAM_CC NAMES cc gcc clang REQUIRED)
else()
  set(ICETRAJ_DOWNSTREAM_CC ${CMAKE_C_COMPILER})
endif()
add_test(NAME install_downstream
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${PROJECT_BINARY_DIR}/downstream
                 -DVERSION=${PROJECT_VERSION} -DCXX=${CMAKE_CXX_COMPILER} -DCC=${ICETRAJ_DOWNSTREAM_CC}
                 "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}" "-DSANITIZE=${ICETRAJ_SANITIZE}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run_downstream.cmake)
set_tests_properties(install_downstream PROPERTIES LABELS install TIMEOUT 300)
