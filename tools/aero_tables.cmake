# icetraj-make-aero-tables: regenerates the example aerodynamic tables in cases/aero/ from the
# empirical plate models of kernel/flat_plate.hpp (no wind-tunnel data needed), then reads them
# back through the io readers as a check. Included from tools/CMakeLists.txt.
#   build/tools/icetraj-make-aero-tables cases/aero
add_executable(icetraj-make-aero-tables ${CMAKE_CURRENT_LIST_DIR}/make_aero_tables.cpp)
target_link_libraries(icetraj-make-aero-tables PRIVATE icetraj::io icetraj_warnings icetraj_opt)
