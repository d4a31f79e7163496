# icetraj::io: case files (yaml-cpp), units, aero tables and surface files, output writers, campaigns.
file(GLOB ICETRAJ_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(icetraj_io ${ICETRAJ_IO_SOURCES})
add_library(icetraj::io ALIAS icetraj_io)
target_include_directories(icetraj_io PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(icetraj_io PRIVATE ${RANDOM123_INCLUDE_DIR})
target_link_libraries(icetraj_io PUBLIC icetraj::kernel icetraj::mesh PRIVATE yaml-cpp icetraj_warnings icetraj_opt)
include(${CMAKE_CURRENT_SOURCE_DIR}/cgns.cmake)
