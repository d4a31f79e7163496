# icetraj::flowgen: the thesis' geometries (airfoils, glaze ice, swept wing), gmsh meshes of them
# and an incompressible potential-flow solver (CHOLMOD): the flowfields the cases run through
# when the user brings no CFD solution. Needs libgmsh-dev and libsuitesparse-dev (setup.sh).
find_path(GMSH_INCLUDE_DIR gmsh.h)
find_library(GMSH_LIBRARY NAMES gmsh)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY NAMES cholmod)
find_library(SUITESPARSECONFIG_LIBRARY NAMES suitesparseconfig)
if(NOT GMSH_INCLUDE_DIR OR NOT GMSH_LIBRARY)
  message(FATAL_ERROR "flowgen needs gmsh's C++ API: apt-get install libgmsh-dev (or -DICETRAJ_ENABLE_FLOWGEN=OFF)")
endif()
if(NOT CHOLMOD_INCLUDE_DIR OR NOT CHOLMOD_LIBRARY)
  message(FATAL_ERROR "flowgen needs CHOLMOD: apt-get install libsuitesparse-dev (or -DICETRAJ_ENABLE_FLOWGEN=OFF)")
endif()

file(GLOB ICETRAJ_FLOWGEN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Static: only icetraj-flowgen (and flowgen_tests) link it; it is not part of the installed package.
add_library(icetraj_flowgen STATIC ${ICETRAJ_FLOWGEN_SOURCES})
add_library(icetraj::flowgen ALIAS icetraj_flowgen)
target_include_directories(icetraj_flowgen PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(icetraj_flowgen SYSTEM PRIVATE ${GMSH_INCLUDE_DIR} ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(icetraj_flowgen
  PUBLIC icetraj::mesh icetraj::io
  PRIVATE ${GMSH_LIBRARY} ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} icetraj_io_json icetraj_warnings icetraj_opt)
