# icetraj::capi: the C API (icetraj.h, C99) over the engine, for C and Fortran solvers (and the
# Python module). Every entry point catches what the engine throws and turns it into a status and
# a per-thread message (api/capi_errors.hpp).
file(GLOB ICETRAJ_CAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(icetraj_capi ${ICETRAJ_CAPI_SOURCES})
add_library(icetraj::capi ALIAS icetraj_capi)
# The C header's folder: a C host includes "icetraj.h".
target_include_directories(icetraj_capi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icetraj_capi PRIVATE icetraj::io icetraj_io_json icetraj_warnings icetraj_opt)
