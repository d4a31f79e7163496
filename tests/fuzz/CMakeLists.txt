# libFuzzer targets, one per parser (issue 6); added by the top CMakeLists.txt when
# ICETRAJ_ENABLE_FUZZERS is ON (clang; cmake/sanitizers.cmake). Build them all with
#   cmake --build <dir> --target icetraj_fuzzers
# and run one with its seeds:  <dir>/tests/fuzz/fuzz_vtk -max_total_time=30 <copy of tests/fuzz/corpus/vtk>
# (tests/fuzz/run_fuzzers.sh does that for all of them, as .ci/run does).
set(ICETRAJ_FUZZ_TARGETS case units aero1d aero6 stl obj vtk vtu gmsh su2 cgns tecplot field_arrays)
add_custom_target(icetraj_fuzzers)
foreach(t ${ICETRAJ_FUZZ_TARGETS})
  add_executable(fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE icetraj::io)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  add_dependencies(icetraj_fuzzers fuzz_${t})
endforeach()
# field_arrays: a flowfield from a host's arrays through the C API (issue 17).
target_link_libraries(fuzz_field_arrays PRIVATE icetraj::capi)
