# io/: everything between a case file and the files a campaign leaves, one room (folder) per
# concern, each depending only on the rooms above it in this list:
#   common/    icetraj::io_common  CSV lines, number text, JSON, atomic file writes, child programs
#   case/      icetraj::case       the case model, the case-file parser (yaml-cpp), units, its JSON echo
#   readers/   icetraj::readers    CFD mesh readers (VTU, VTK, Gmsh, SU2, Tecplot, CGNS), aero tables, surfaces
#   flowfield/ icetraj::flowfield  the case's flowfield (uniform, analytic, mesh), made on first use
#   results/   icetraj::results    per-sample results and their tallies: footprints, targets, wall impacts
#   outputs/   icetraj::outputs    the writers: samples.csv, footprint.csv, summary.json, trajectories, .vtu
#   analysis/  icetraj::io_analysis  estimators on a campaign's outputs: Sobol indices, subset simulation
#   campaign/  icetraj::campaign   the Monte Carlo driver: sampling, lanes, checkpoint and resume, MPI
# The rooms are compiled into one shared library, libicetraj_io.so (icetraj::io): each room is an
# OBJECT library (target icetraj_NAME: its sources and the libraries they use), and in this tree
# icetraj::NAME is another name for icetraj::io, so that a program linking two rooms holds one
# copy of each (two copies of a room's statics, one in the program and one in the library, would
# disagree).
add_library(icetraj_io SHARED)
add_library(icetraj::io ALIAS icetraj_io)
icetraj_package_library(icetraj_io io)  # cmake/package.cmake: SONAME, installed name, flags
target_include_directories(icetraj_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                             $<INSTALL_INTERFACE:${ICETRAJ_INSTALL_INCLUDEDIR}>)
target_link_libraries(icetraj_io PUBLIC icetraj::mesh icetraj::kernel)

# icetraj_io_room(NAME TARGET T [PUBLIC deps...] [PRIVATE deps...]): io/NAME/*.cpp as the object
# library icetraj_T inside icetraj_io, with the project's warnings and optimisation flags. Its
# dependencies on other rooms name their object libraries (icetraj_case): what they give is the
# headers' usage requirements; the objects are icetraj_io's.
function(icetraj_io_room name)
  cmake_parse_arguments(R "" "TARGET" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  set(_t icetraj_${R_TARGET})
  add_library(${_t} OBJECT ${_srcs})
  set_target_properties(${_t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${_t} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${_t} PUBLIC ${R_PUBLIC} PRIVATE ${R_PRIVATE} icetraj_warnings icetraj_opt)
  target_link_libraries(icetraj_io PRIVATE ${_t})
  add_library(icetraj::${R_TARGET} ALIAS icetraj_io)
endfunction()

find_package(nlohmann_json 3 REQUIRED)  # Debian nlohmann-json3-dev (header only)
set(_json nlohmann_json::nlohmann_json)  # io/common/detail/json.hpp, for the rooms' .cpp files

icetraj_io_room(common TARGET io_common PUBLIC icetraj::kernel PRIVATE ${_json})
icetraj_io_room(case TARGET case PUBLIC icetraj::kernel PRIVATE icetraj_io_common ${_json} yaml-cpp)
icetraj_io_room(readers TARGET readers PUBLIC icetraj::kernel icetraj::mesh PRIVATE icetraj_io_common)
icetraj_io_room(flowfield TARGET flowfield PUBLIC icetraj_case icetraj::kernel
                PRIVATE icetraj_readers icetraj::mesh icetraj_io_common ${_json})
icetraj_io_room(results TARGET results PUBLIC icetraj_case icetraj::kernel PRIVATE icetraj::mesh)
icetraj_io_room(outputs TARGET outputs PUBLIC icetraj_results icetraj_case icetraj_io_common icetraj::mesh
                PRIVATE ${_json})
icetraj_io_room(analysis TARGET io_analysis PUBLIC icetraj::kernel)
target_include_directories(icetraj_io_analysis PRIVATE ${RANDOM123_INCLUDE_DIR})
icetraj_io_room(campaign TARGET campaign PUBLIC icetraj_case icetraj_results icetraj::kernel
                PRIVATE icetraj_io_analysis icetraj_outputs icetraj_flowfield icetraj_readers icetraj::mesh icetraj_io_common ${_json} yaml-cpp)
target_include_directories(icetraj_campaign PRIVATE ${RANDOM123_INCLUDE_DIR})
include(${CMAKE_CURRENT_SOURCE_DIR}/readers/optional_libraries.cmake)  # CGNS, zlib, LZ4, LZMA: readers, VTU writer

# The JSON header (io/common/detail/json.hpp) for this tree's other .cpp files (flowgen, the C API,
# tests): nlohmann reaches them through this target, never through a public header.
add_library(icetraj_io_json INTERFACE)
target_link_libraries(icetraj_io_json INTERFACE icetraj::io ${_json})
