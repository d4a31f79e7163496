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
