add_executable(icetraj-batch icetraj_batch.cpp)
target_include_directories(icetraj-batch PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(icetraj-batch PRIVATE icetraj::io icetraj_warnings icetraj_opt)
include(${CMAKE_CURRENT_SOURCE_DIR}/aero_tables.cmake)
