add_executable(icetraj-batch icetraj_batch.cpp)
target_include_directories(icetraj-batch PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(icetraj-batch PRIVATE icetraj::io icetraj_warnings icetraj_opt)
if(TARGET icetraj::flowgen)
  # Flowfields made on first use (flowfield.generate): icetraj-batch runs this program next to it.
  add_executable(icetraj-flowgen icetraj_flowgen.cpp)
  target_include_directories(icetraj-flowgen PRIVATE ${CLI11_INCLUDE_DIR})
  target_link_libraries(icetraj-flowgen PRIVATE icetraj::flowgen icetraj_warnings icetraj_opt)
  if(ICETRAJ_ENABLE_TESTS)
    enable_testing()  # this folder is added before the top level's enable_testing()
    # A folder the field cannot be written to is refused before the meshing, not after it (a case
    # of a read-only install prefix; /proc refuses a new folder even to root).
    add_test(NAME flowgen_unwritable_folder
             COMMAND icetraj-flowgen --geometry airfoil --speed 100 -o /proc/icetraj/data/field.vtu)
    set_tests_properties(flowgen_unwritable_folder PROPERTIES LABELS "cli;flowgen" TIMEOUT 60
      PASS_REGULAR_EXPRESSION "/proc/icetraj/data/field.vtu: cannot write: cannot create its folder /proc/icetraj/data: .*found before meshing"
      FAIL_REGULAR_EXPRESSION "meshed in")
  endif()
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/aero_tables.cmake)
# The plot script sits next to icetraj-batch, which runs it after a campaign (output.plots).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/icetraj-plot ${CMAKE_CURRENT_BINARY_DIR}/icetraj-plot COPYONLY)
include(${CMAKE_CURRENT_SOURCE_DIR}/probe.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/batch.cmake)
