# icetraj-probe (tools/icetraj_probe.cpp) and its ctest checks; included from tools/CMakeLists.txt.
# Run as a script (cmake -DEXE=... -DFIELD=... -DPOINTS=... -DEXPECT=... [-DARGS=...]
# [-DFAIL_REGEX=...] -P probe.cmake), it is the check itself: the probe's stdout must equal EXPECT
# byte for byte, or, with FAIL_REGEX, the probe must fail with a message matching it.
if(CMAKE_SCRIPT_MODE_FILE)
  separate_arguments(_args UNIX_COMMAND "${ARGS}")
  execute_process(COMMAND ${EXE} ${FIELD} --points ${POINTS} ${_args}
                  OUTPUT_VARIABLE _out ERROR_VARIABLE _err RESULT_VARIABLE _rc)
  if(FAIL_REGEX)
    if(_rc EQUAL 0)
      message(FATAL_ERROR "icetraj-probe accepted what it should refuse; stdout:\n${_out}")
    endif()
    if(NOT _err MATCHES "${FAIL_REGEX}")
      message(FATAL_ERROR "icetraj-probe failed (${_rc}) without a message matching '${FAIL_REGEX}':\n${_err}")
    endif()
    return()
  endif()
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "icetraj-probe exited with ${_rc}:\n${_err}")
  endif()
  file(READ ${EXPECT} _expected)
  if(NOT _out STREQUAL _expected)
    message(FATAL_ERROR "icetraj-probe output differs from ${EXPECT}:\n${_out}")
  endif()
  return()
endif()

add_executable(icetraj-probe ${CMAKE_CURRENT_LIST_DIR}/icetraj_probe.cpp)
target_include_directories(icetraj-probe PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(icetraj-probe PRIVATE icetraj::io icetraj_warnings icetraj_opt)

if(ICETRAJ_ENABLE_TESTS)
  enable_testing()  # this folder is added before the top level's enable_testing()
  set(_meshes ${PROJECT_SOURCE_DIR}/tests/data/meshes)
  # icetraj_probe_test(NAME FIELD EXPECT [ARGS "..."] [FAIL_REGEX re]): points from probe_points.csv.
  function(icetraj_probe_test name field)
    cmake_parse_arguments(P "" "EXPECT;ARGS;FAIL_REGEX;POINTS" "" ${ARGN})
    if(NOT P_POINTS)
      set(P_POINTS ${_meshes}/probe_points.csv)
    endif()
    add_test(NAME probe_${name}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:icetraj-probe> -DFIELD=${_meshes}/${field} -DPOINTS=${P_POINTS}
                     -DEXPECT=${_meshes}/${P_EXPECT} "-DARGS=${P_ARGS}" "-DFAIL_REGEX=${P_FAIL_REGEX}"
                     -P ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/probe.cmake)
    set_tests_properties(probe_${name} PROPERTIES LABELS cli TIMEOUT 60)
  endfunction()
  # The same points through four readers give the same velocities (a linear field: exact). The cell
  # column is the file's cell number: gmsh's element tags, else the 0-based cell index.
  icetraj_probe_test(msh mixed.msh EXPECT probe_expected_msh.csv ARGS "--digits 12")
  icetraj_probe_test(vtu mixed_appended_zlib.vtu EXPECT probe_expected.csv ARGS "--digits 12")
  icetraj_probe_test(su2 mixed.su2 EXPECT probe_expected.csv ARGS "--digits 12")
  icetraj_probe_test(tecplot mixed_fluent.dat EXPECT probe_expected.csv ARGS "--digits 12 --velocity velocity")
  icetraj_probe_test(tecplot_scalars mixed_fepoint.dat EXPECT probe_expected.csv ARGS "--digits 12")  # finds U, V, W
  if(CGNS_INCLUDE_DIR AND CGNS_LIBRARY)  # io/cgns.cmake found libcgns; CGNS numbers cells by type
    icetraj_probe_test(cgns mixed.cgns EXPECT probe_expected_cgns.csv ARGS "--digits 12")
  endif()
  # Units: the file in mm, so the points are read in m; velocities in m/s.
  icetraj_probe_test(units mixed.msh EXPECT probe_expected_units.csv POINTS ${_meshes}/probe_points_m.csv
                     ARGS "--digits 12 --length-unit mm --velocity-unit km/h")
  icetraj_probe_test(no_such_field mixed.msh ARGS "--velocity nope" FAIL_REGEX "nope")
  icetraj_probe_test(bad_points mixed.msh POINTS ${_meshes}/mixed.geo FAIL_REGEX "mixed.geo:[0-9]+: expected a header")
  add_test(NAME probe_help COMMAND icetraj-probe --help)
  set_tests_properties(probe_help PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "--points.*--velocity.*--length-unit.*--velocity-unit")
endif()
