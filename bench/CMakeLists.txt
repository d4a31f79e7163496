find_package(benchmark REQUIRED)
function(icetraj_add_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE icetraj::io benchmark::benchmark icetraj_warnings icetraj_opt)
  target_compile_definitions(${name} PRIVATE ICETRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Built and smoke-run by ctest (label bench) so CI notices a broken benchmark.
  add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.01)
  set_tests_properties(${name}_smoke PROPERTIES LABELS bench)
endfunction()
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
# vtk_locator_bench (the vtkStaticCellLocator comparison) needs VTK, an optional benchmark-only
# dependency (Debian: libvtk9-dev); vtkStaticCellLocator is in CommonDataModel.
list(REMOVE_ITEM _benches ${CMAKE_CURRENT_SOURCE_DIR}/vtk_locator_bench.cpp)
foreach(b ${_benches})
  get_filename_component(n ${b} NAME_WE)
  icetraj_add_benchmark(${n})
endforeach()
target_link_libraries(capi_bench PRIVATE icetraj::capi)  # the C API against the C++ batch (issue 17)

find_package(VTK COMPONENTS CommonCore CommonDataModel QUIET)
if(VTK_FOUND)
  message(STATUS "VTK ${VTK_VERSION} found: building bench/vtk_locator_bench")
  icetraj_add_benchmark(vtk_locator_bench)
  target_link_libraries(vtk_locator_bench PRIVATE VTK::CommonCore VTK::CommonDataModel)
  # The smoke run on a small mesh (the default n = 60 mesh takes a while to build).
  set_tests_properties(vtk_locator_bench_smoke PROPERTIES ENVIRONMENT ICETRAJ_MESH_BENCH_N=10)
else()
  message(STATUS "VTK (CommonCore, CommonDataModel) not found: bench/vtk_locator_bench not built")
endif()
