# icetraj::kernel: SoA batch, RK4, 3/4/6-DOF right-hand sides, aerodynamics, mass properties.
# Depends on Eigen and OpenMP only: no files, no YAML, no Embree here.
file(GLOB ICETRAJ_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(icetraj_kernel SHARED ${ICETRAJ_KERNEL_SOURCES})
add_library(icetraj::kernel ALIAS icetraj_kernel)
icetraj_package_library(icetraj_kernel kernel)  # cmake/package.cmake: SONAME, installed name, flags
target_include_directories(icetraj_kernel PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:${ICETRAJ_INSTALL_INCLUDEDIR}>)
target_compile_features(icetraj_kernel PUBLIC cxx_std_20)
# No public header includes Eigen or omp.h (tests/downstream checks the installed ones), so an
# installed consumer compiles with neither; in this tree the other libraries, tests and
# benchmarks still get both from here (their .cpp files use OpenMP, flowgen uses Eigen).
target_link_libraries(icetraj_kernel PUBLIC $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:OpenMP::OpenMP_CXX>
                                     PRIVATE icetraj_warnings icetraj_opt)
target_compile_definitions(icetraj_kernel PUBLIC ICETRAJ_VERSION="${PROJECT_VERSION}")
