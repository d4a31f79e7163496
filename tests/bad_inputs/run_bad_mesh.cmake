# Runs icetraj-probe on one broken mesh file and checks that it is refused properly (ctest, cmake -P):
#   cmake -DEXE=icetraj-probe -DFIELD=meshes/x.vtk -DPOINTS=points.csv "-DEXPECT=frag|frag" -P run_bad_mesh.cmake
# Passes when the program exits with a status from 1 to 127 (an error, not a signal or a timeout),
# prints no CSV rows, no sanitizer report, and its stderr contains every fragment of EXPECT (plain
# text, '|'-separated).
include(${CMAKE_CURRENT_LIST_DIR}/../cli/refusal_checks.cmake)
foreach(v EXE FIELD POINTS EXPECT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_bad_mesh.cmake: -D${v}=... is required")
  endif()
endforeach()
execute_process(COMMAND ${EXE} ${FIELD} --points ${POINTS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 60)
message(STATUS "icetraj-probe ${FIELD}: exit status ${rc}\n${err}")
set(problems "")
string(REPLACE "|" ";" expects "${EXPECT}")
list(TRANSFORM expects STRIP)
icetraj_check_refusal("${rc}" "${err}" expects problems)
if(out MATCHES "[0-9]")
  list(APPEND problems "printed results:\n${out}")
endif()
if(err MATCHES "Sanitizer|runtime error:")
  list(APPEND problems "a sanitizer report")
endif()
icetraj_report_problems("${problems}" "bad mesh file")
