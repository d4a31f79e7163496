# MPI tests (ICETRAJ_ENABLE_MPI, label mpi): the same campaign as one process and as 2 and 3 MPI
# ranks must write byte-identical samples.csv, footprint.csv and trajectories (docs/case_files.md: "the
# same samples.csv, whatever the thread or process count"); also with monte_carlo.stop_when, and
# a run resumed under mpirun. Include from tests/CMakeLists.txt:  include(${CMAKE_CURRENT_LIST_DIR}/mpi.cmake)
if(NOT ICETRAJ_ENABLE_MPI)
  return()
endif()
if(NOT MPIEXEC_EXECUTABLE)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

get_filename_component(_icetraj_root ${CMAKE_CURRENT_LIST_DIR}/.. ABSOLUTE)
set(_mpi_out ${CMAKE_CURRENT_BINARY_DIR}/mpi)
file(MAKE_DIRECTORY ${_mpi_out})
# root in CI containers; more ranks than cores on small machines. One OpenMP thread per rank.
set(_mpirun ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe --bind-to none)
set(_square ${_icetraj_root}/cases/uniform_2d_square_mc.yaml)
set(_args --samples 3000 --threads 1 --quiet --no-plots)

# A case that stops early (monte_carlo.stop_when), written here so that the test owns it.
file(WRITE ${_mpi_out}/stop_case.yaml "schema: 1
name: MPI test, vacuum drop onto a strip, adaptive stop
units: si
model: 3dof
flowfield: {type: uniform, velocity: [0, 0, 0]}
gravity: [0, -9.80665, 0]
fragment: {shape: square_plate, length: 0.1, thickness: 0.01}
aero: {model: none}
release: {position: [0, 0, 0], velocity: [20, 0, 0]}
integration: {dt: 2e-3, t_max: 2}
stop: {plane: {axis: x, at: 10}}
targets:
  - name: strip
    circle: {center: [10, 0.3, 0], diameter: 0.6}
monte_carlo:
  samples: 40000
  seed: 3
  sampling: sobol
  stop_when: {target: strip, ci_halfwidth: 0.01}
  vary:
    release.position[1]: {uniform: [0, 2]}
    release.velocity[0]: {uniform: [19, 21]}
output: {trajectories: 3, footprint_bins: 0.1, plots: false}
")

# icetraj_mpi_run(NAME NP CASE FIXTURE ARGS...): NP 0 runs without mpirun.
function(icetraj_mpi_run name np case fixture)
  if(np EQUAL 0)
    set(cmd $<TARGET_FILE:icetraj-batch>)
  else()
    set(cmd ${_mpirun} -np ${np} $<TARGET_FILE:icetraj-batch>)
  endif()
  add_test(NAME mpi_run_${name} COMMAND ${CMAKE_COMMAND} -E rm -rf ${_mpi_out}/${name})
  add_test(NAME mpi_${name} COMMAND ${cmd} ${case} ${ARGN} --out ${_mpi_out}/${name})
  set_tests_properties(mpi_run_${name} PROPERTIES LABELS mpi FIXTURES_SETUP ${fixture}_clean_${name})
  set_tests_properties(mpi_${name} PROPERTIES LABELS mpi TIMEOUT 300 FIXTURES_SETUP ${fixture}
                       FIXTURES_REQUIRED ${fixture}_clean_${name} RUN_SERIAL TRUE)
endfunction()

function(icetraj_mpi_compare name a b fixture)
  foreach(f ${ARGN})
    string(MAKE_C_IDENTIFIER ${f} fid)
    add_test(NAME mpi_same_${name}_${fid} COMMAND ${CMAKE_COMMAND} -E compare_files ${_mpi_out}/${a}/${f} ${_mpi_out}/${b}/${f})
    set_tests_properties(mpi_same_${name}_${fid} PROPERTIES LABELS "mpi;determinism" FIXTURES_REQUIRED ${fixture})
  endforeach()
endfunction()

set(_files samples.csv footprint.csv checkpoint.json trajectories/sample_0.csv trajectories/trajectories.vtp)
icetraj_mpi_run(np1 0 ${_square} mpi_square ${_args})
icetraj_mpi_run(np2 2 ${_square} mpi_square ${_args})
icetraj_mpi_run(np3 3 ${_square} mpi_square ${_args} --batch-size 64)  # 3 ranks: an uneven share of 16 chunks
icetraj_mpi_compare(np1_np2 np1 np2 mpi_square ${_files})
icetraj_mpi_compare(np1_np3 np1 np3 mpi_square ${_files})

icetraj_mpi_run(stop_np1 0 ${_mpi_out}/stop_case.yaml mpi_stop --threads 2 --quiet --no-plots)
icetraj_mpi_run(stop_np2 2 ${_mpi_out}/stop_case.yaml mpi_stop --threads 1 --quiet --no-plots)
icetraj_mpi_compare(stop_np1_np2 stop_np1 stop_np2 mpi_stop samples.csv footprint.csv checkpoint.json)
add_test(NAME mpi_stop_np2_stopped_early COMMAND ${CMAKE_COMMAND} -E cat ${_mpi_out}/stop_np2/summary.json)
set_tests_properties(mpi_stop_np2_stopped_early PROPERTIES LABELS mpi FIXTURES_REQUIRED mpi_stop
                     PASS_REGULAR_EXPRESSION "\"stopped_early\": true")

# Damage criteria (targets[].criteria): the criterion columns, exceedance.csv and a stop on
# P(hit and criterion) as one process and as 2 ranks.
# (stop_case.yaml with criteria on the strip, the plate size and a wider speed range varied, and
# the stop on one criterion.)
file(READ ${_mpi_out}/stop_case.yaml _criteria_case)
string(REPLACE "adaptive stop" "damage criteria, stop on a criterion" _criteria_case "${_criteria_case}")
string(REPLACE "    circle: {center: [10, 0.3, 0], diameter: 0.6}\n"
               "    circle: {center: [10, 0.3, 0], diameter: 0.6}\n    criteria:\n      - {name: heavy, mass: \">= 150 g\"}\n      - {name: damaging, kinetic_energy: \">= 30 J\", mass: \"> 0.12 kg\"}\n"
               _criteria_case "${_criteria_case}")
string(REPLACE "stop_when: {target: strip, ci_halfwidth: 0.01}" "stop_when: {target: strip, criterion: damaging, ci_halfwidth: 0.006}"
               _criteria_case "${_criteria_case}")
string(REPLACE "    release.velocity[0]: {uniform: [19, 21]}\n"
               "    release.velocity[0]: {uniform: [14, 26]}\n    fragment.length: {uniform: [0.08, 0.16]}\n"
               _criteria_case "${_criteria_case}")
string(REPLACE "sampling: sobol" "sampling: random" _criteria_case "${_criteria_case}")
file(WRITE ${_mpi_out}/criteria_case.yaml "${_criteria_case}")
icetraj_mpi_run(criteria_np1 0 ${_mpi_out}/criteria_case.yaml mpi_criteria --threads 2 --quiet --no-plots)
icetraj_mpi_run(criteria_np2 2 ${_mpi_out}/criteria_case.yaml mpi_criteria --threads 1 --quiet --no-plots)
icetraj_mpi_compare(criteria_np1_np2 criteria_np1 criteria_np2 mpi_criteria samples.csv exceedance.csv footprint.csv checkpoint.json)
add_test(NAME mpi_criteria_np2_stopped_early COMMAND ${CMAKE_COMMAND} -E cat ${_mpi_out}/criteria_np2/summary.json)
set_tests_properties(mpi_criteria_np2_stopped_early PROPERTIES LABELS mpi FIXTURES_REQUIRED mpi_criteria
                     PASS_REGULAR_EXPRESSION "\"stopped_early\": true")

# Resume under mpirun: the single-process run's folder cut back to 1000 rows (mid-chunk), its
# summary and footprint removed, completed by 2 ranks: the outputs equal the uninterrupted run's.
# (The checkpoint's record of the synced rows goes too, its lines to their closing brace, as an
# icetraj before the record wrote it: that record says all 3000 rows were on the disk, and a
# resume refuses a file cut below it.)
add_test(NAME mpi_resume_np2
         COMMAND sh -c "rm -rf '${_mpi_out}/resume' && cp -r '${_mpi_out}/np1' '${_mpi_out}/resume' && head -n 1001 '${_mpi_out}/np1/samples.csv' > '${_mpi_out}/resume/samples.csv' && sed -i '/samples_csv_synced/,/}/d' '${_mpi_out}/resume/checkpoint.json' && rm '${_mpi_out}/resume/summary.json' '${_mpi_out}/resume/footprint.csv' && ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe --bind-to none -np 2 '$<TARGET_FILE:icetraj-batch>' '${_square}' --samples 3000 --threads 1 --no-plots --resume --out '${_mpi_out}/resume' && cmp '${_mpi_out}/np1/samples.csv' '${_mpi_out}/resume/samples.csv' && cmp '${_mpi_out}/np1/footprint.csv' '${_mpi_out}/resume/footprint.csv' && cmp '${_mpi_out}/np1/trajectories/trajectories.vtp' '${_mpi_out}/resume/trajectories/trajectories.vtp' && cmp '${_mpi_out}/np1/checkpoint.json' '${_mpi_out}/resume/checkpoint.json'")
# (A pass expression makes ctest ignore the exit code: cmp's complaints fail it.)
set_tests_properties(mpi_resume_np2 PROPERTIES LABELS mpi TIMEOUT 300 FIXTURES_REQUIRED mpi_square RUN_SERIAL TRUE
                     PASS_REGULAR_EXPRESSION "resumed: 1000 samples kept" FAIL_REGULAR_EXPRESSION "differ;EOF on;error")

# release.region under mpirun: the region's deviates are design dimensions like the varied keys',
# and its columns (x0, y0, z0) travel in the ranks' rows: 1 and 2 ranks write the same files.
file(WRITE ${_mpi_out}/region_case.yaml "schema: 1
name: MPI test, plates shed from a polyline in uniform flow
units: si
model: 3dof
flowfield: {type: uniform, velocity: [60, 0, 0]}
gravity: [0, -9.80665, 0]
fragment: {shape: square_plate, length: 0.1, thickness: 0.01}
aero: {model: flat_plate_empirical}
release:
  region: {polyline: [[0, 0, 0], [0.2, 0.1, 0], [0.3, 0.4, 0]], standoff: 0.02, orientation: surface}
integration: {dt: 1e-3, t_max: 1}
stop: {plane: {axis: x, at: 5}}
targets:
  - name: strip
    circle: {center: [5, 0.3, 0], diameter: 0.6}
monte_carlo:
  samples: 3000
  seed: 5
  sampling: lhs
  vary:
    release.orientation: {uniform: [-20 deg, 20 deg]}
output: {trajectories: 3, footprint_bins: 0.1, plots: false}
")
icetraj_mpi_run(region_np1 0 ${_mpi_out}/region_case.yaml mpi_region --threads 2 --quiet --no-plots)
icetraj_mpi_run(region_np2 2 ${_mpi_out}/region_case.yaml mpi_region --threads 1 --quiet --no-plots)
icetraj_mpi_compare(region_np1_np2 region_np1 region_np2 mpi_region samples.csv footprint.csv checkpoint.json)
# The analyses: a Sobol design (monte_carlo.sensitivity) and a subset simulation
# (monte_carlo.method: subset_simulation) write the same rows as one process and as 2 ranks.
set(_sobol ${_icetraj_root}/cases/uniform_2d_square_sobol.yaml)
icetraj_mpi_run(sobol_np1 0 ${_sobol} mpi_sobol --samples 512 --threads 2 --quiet --no-plots)
icetraj_mpi_run(sobol_np2 2 ${_sobol} mpi_sobol --samples 512 --threads 1 --quiet --no-plots)
icetraj_mpi_compare(sobol_np1_np2 sobol_np1 sobol_np2 mpi_sobol samples.csv footprint.csv checkpoint.json)
file(WRITE ${_mpi_out}/subset_case.yaml "schema: 1
name: MPI test, vacuum flight onto a far strip, subset simulation
units: si
model: 3dof
flowfield: {type: uniform, velocity: [0, 0, 0]}
gravity: [0, 0, 0]
fragment: {shape: square_plate, length: 0.1, thickness: 0.01}
aero: {model: none}
release: {position: [0, 0, 0], velocity: [20, 0, 0]}
integration: {dt: 2e-3, t_max: 2}
stop: {plane: {axis: x, at: 10}}
targets:
  - name: strip
    circle: {center: [10, 12.5, 0], diameter: 20}
monte_carlo:
  seed: 3
  method: subset_simulation
  subset: {target: strip, samples_per_level: 500}
  vary:
    release.position[1]: {normal: [0, 0.5]}
    release.velocity[1]: {normal: [0, 1]}
output: {trajectories: 0, plots: false}
")
# Every rank integrates its part of each batch (level 0, then each chain step); 3 ranks an uneven one.
icetraj_mpi_run(subset_np1 0 ${_mpi_out}/subset_case.yaml mpi_subset --threads 2 --quiet --no-plots)
icetraj_mpi_run(subset_np2 2 ${_mpi_out}/subset_case.yaml mpi_subset --threads 1 --quiet --no-plots)
icetraj_mpi_run(subset_np3 3 ${_mpi_out}/subset_case.yaml mpi_subset --threads 1 --quiet --no-plots --batch-size 7)
icetraj_mpi_compare(subset_np1_np2 subset_np1 subset_np2 mpi_subset samples.csv footprint.csv checkpoint.json)
icetraj_mpi_compare(subset_np1_np3 subset_np1 subset_np3 mpi_subset samples.csv footprint.csv checkpoint.json)
# The 1-process subset run cut to its first 732 rows (level 0's 500 and part of level 1's chain
# steps) and the synced record, summary and footprint removed, completed by 2 ranks with --resume
# (the kept rows replayed, the rest shared): the outputs equal the uninterrupted run's.
add_test(NAME mpi_subset_resume_np2
         COMMAND sh -c "rm -rf '${_mpi_out}/subset_resume' && cp -r '${_mpi_out}/subset_np1' '${_mpi_out}/subset_resume' && head -n 733 '${_mpi_out}/subset_np1/samples.csv' > '${_mpi_out}/subset_resume/samples.csv' && sed -i '/samples_csv_synced/,/}/d' '${_mpi_out}/subset_resume/checkpoint.json' && rm '${_mpi_out}/subset_resume/summary.json' '${_mpi_out}/subset_resume/footprint.csv' && ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe --bind-to none -np 2 '$<TARGET_FILE:icetraj-batch>' '${_mpi_out}/subset_case.yaml' --threads 1 --no-plots --resume --out '${_mpi_out}/subset_resume' && cmp '${_mpi_out}/subset_np1/samples.csv' '${_mpi_out}/subset_resume/samples.csv' && cmp '${_mpi_out}/subset_np1/footprint.csv' '${_mpi_out}/subset_resume/footprint.csv' && cmp '${_mpi_out}/subset_np1/checkpoint.json' '${_mpi_out}/subset_resume/checkpoint.json'")
set_tests_properties(mpi_subset_resume_np2 PROPERTIES LABELS mpi TIMEOUT 300 FIXTURES_REQUIRED mpi_subset RUN_SERIAL TRUE
                     PASS_REGULAR_EXPRESSION "resumed: 732 samples kept" FAIL_REGULAR_EXPRESSION "differ;EOF on;error")
