# icetraj::capi: the C API (icetraj.h, C99) over the embedding layer (engine.hpp: the engine as C++
# classes that check their arguments, which the Python module binds too), for C and Fortran solvers.
# Every entry point catches what the engine throws and turns it into a status and a per-thread
# message (capi_errors.hpp).
file(GLOB ICETRAJ_CAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(icetraj_capi ${ICETRAJ_CAPI_SOURCES})
add_library(icetraj::capi ALIAS icetraj_capi)
# (installed as icetraj::capi: the top CMakeLists.txt calls icetraj_package_library on it)
# A C host includes "icetraj.h" (this folder); C++ hosts "api/engine.hpp" (the project's root).
target_include_directories(icetraj_capi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                               $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
if(DEFINED ICETRAJ_INSTALL_INCLUDEDIR)
  target_include_directories(icetraj_capi PUBLIC $<INSTALL_INTERFACE:${ICETRAJ_INSTALL_INCLUDEDIR}>)
endif()
target_link_libraries(icetraj_capi PUBLIC icetraj::io PRIVATE icetraj_io_json icetraj_warnings icetraj_opt)

# The Fortran 2003 module over the C API (iso_c_binding): `use icetraj` with this library linked.
if(ICETRAJ_HAVE_FORTRAN)
  add_library(icetraj_fortran ${CMAKE_CURRENT_SOURCE_DIR}/fortran/icetraj.f90)
  add_library(icetraj::fortran ALIAS icetraj_fortran)
  set_target_properties(icetraj_fortran PROPERTIES Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fortran)
  target_include_directories(icetraj_fortran PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/fortran>)
  target_compile_options(icetraj_fortran PRIVATE -std=f2003 -Wall -Wextra -pedantic)
  target_link_libraries(icetraj_fortran PUBLIC icetraj_capi)
endif()
