# Fault test (issue 6), label faults: the thesis Monte Carlo (cases/uniform_2d_square_mc.yaml)
# killed with SIGKILL at five random moments, resumed with --resume each time, must give the
# outputs of an uninterrupted run byte for byte (kill_resume.sh). CI runs it with 4,000 samples
# instead of 60,000 so that it takes well under two minutes on two cores; kill_resume_full.sh
# runs the full campaign by hand.
set(ICETRAJ_FAULT_SAMPLES 4000 CACHE STRING "Samples of the ctest fault campaign (the thesis case has 60000)")
add_test(NAME faults_kill_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh $<TARGET_FILE:icetraj-batch>
                 ${PROJECT_SOURCE_DIR}/cases/uniform_2d_square_mc.yaml ${PROJECT_BINARY_DIR}/faults/kill_resume
                 ${ICETRAJ_FAULT_SAMPLES} 5)
set_tests_properties(faults_kill_resume PROPERTIES LABELS faults TIMEOUT 300 PASS_REGULAR_EXPRESSION "kill_resume: PASSED")

# Outputs under faults (issue 21), label faults: a file-size limit that cuts samples.csv, one
# that stops trajectories.vtp after every sample is done, a full tmpfs and a read-only output
# folder: each run ends with an exit status from 1 to 127 naming the file, leaves a valid
# checkpoint that does not say complete and no summary.json, and --resume then completes it with
# the uninterrupted run's outputs (output_faults.sh). The tmpfs and read-only modes need mount
# (root): where a container refuses it they are skipped (exit 77).
foreach(mode size_limit_rows size_limit_late full_disk read_only)
  add_test(NAME faults_output_${mode}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_faults.sh ${mode} $<TARGET_FILE:icetraj-batch>
                   ${PROJECT_SOURCE_DIR}/cases/uniform_2d_square_mc.yaml ${PROJECT_BINARY_DIR}/faults/output_${mode} 4000)
  set_tests_properties(faults_output_${mode} PROPERTIES LABELS faults TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()

# Subset simulation (monte_carlo.method: subset_simulation) killed at five random moments and
# resumed: samples.csv grows by each level and chain step, and --resume replays the algorithm,
# taking the kept rows' trajectories, to the uninterrupted run's outputs byte for byte.
add_test(NAME faults_kill_resume_subset
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh $<TARGET_FILE:icetraj-batch>
                 ${CMAKE_CURRENT_SOURCE_DIR}/subset_rare.yaml ${PROJECT_BINARY_DIR}/faults/kill_resume_subset 0 5)
set_tests_properties(faults_kill_resume_subset PROPERTIES LABELS faults TIMEOUT 300 PASS_REGULAR_EXPRESSION "kill_resume: PASSED")
